#!/usr/bin/env bash
# The atmospheric part of make demo (seed 001): builds steel parts at real size in air
# (make_atmospheric_scene.py), rusts each headless through Corrode's batch command line, bakes its
# maps into OUT/maps/, and renders them, lit by a real sky (OUT/hdri), with the Corrode Rust
# material on those maps: a mid shot and a close-up of each into OUT/atmospheric.png and
# OUT/atmospheric_close.png:
#   an M20 bolt and nut on a stainless plate, 10 years in C4 (galvanic couple);
#   a pipe through a concrete wall, 10 years in C4 (differential aeration by the wall);
#   a 0.5 mm sheet, 10 years at seed 001 Table 3's "high", pitting, rusted through along its wet lower edge.
#   demo/run_atmospheric.sh BLENDER ADDON_DIR OUT
# Expects OUT/user/addons/corrode to be the built add-on and BLENDER_USER_SCRIPTS=OUT/user, as
# run_demo.sh sets them up, and OUT/hdri from scripts/fetch-hdri.sh; run alone, it does the same.
set -euo pipefail
BLENDER=$1 ADDON_DIR=$(readlink -f "$2") OUT=$3
here=$(dirname "$(readlink -f "$0")")
mkdir -p "$OUT/user/addons"
OUT=$(readlink -f "$OUT")
ln -sfn "$ADDON_DIR" "$OUT/user/addons/corrode"
export BLENDER_USER_SCRIPTS="$OUT/user"
[ -f "$OUT/hdri/city.exr" ] || "$here/../scripts/fetch-hdri.sh" "$OUT/hdri" city studio
scene="$OUT/atmospheric_scene.blend" rusted="$OUT/atmospheric_rusted.blend"
batch() {  # batch FILE ARGS...: one atmospheric run through the add-on's batch command line
  local file=$1; shift
  "$BLENDER" -b "$file" --addons corrode --python-exit-code 1 -P "$ADDON_DIR/batch.py" -- \
    --simulate atmospheric --bake "$OUT/maps" --bake-formats exr,png "$@" | grep '^corrode batch'
}

"$BLENDER" -b --factory-startup --addons corrode --python-exit-code 1 \
  -P "$here/make_atmospheric_scene.py" -- "$scene" | grep '^make_atmospheric_scene'
# The plate's metal (stainless steel), the parts' galvanic clamp, the pipe's aeration distance and
# the sheet's wetness and scratch masks are set on the objects by make_atmospheric_scene.py.
batch "$scene" --objects Bolt --partners Plate --years 10 --corrosivity C4 --thickness 0.02 \
  --resolution 2048 --bake-resolution 2048 --seed 1 --save "$rusted"
batch "$rusted" --objects Nut --partners Plate --years 10 --corrosivity C4 --thickness 0.01 \
  --resolution 1024 --bake-resolution 1024 --seed 4
batch "$rusted" --objects Pipe --years 10 --corrosivity C4 --thickness 0.0039 \
  --resolution 2048 --bake-resolution 2048 --seed 2
batch "$rusted" --objects Sheet --years 10 --corrosivity high --thickness 0.0005 --mode pitting \
  --resolution 2048 --bake-resolution 2048 --seed 3
"$BLENDER" -b "$rusted" --addons corrode --python-exit-code 1 -P "$here/render_atmospheric.py" -- \
  "$OUT" | grep -E '^atmospheric|^Saved'
montage "$OUT"/atmospheric_{bolt,pipe,sheet}.png -tile 3x1 -geometry +4+4 -background '#202020' \
  "$OUT/atmospheric.png"
montage "$OUT"/atmospheric_{bolt,pipe,sheet}_close.png -tile 3x1 -geometry +4+4 -background '#202020' \
  "$OUT/atmospheric_close.png"
echo "demo: wrote $OUT/atmospheric.png and $OUT/atmospheric_close.png"
