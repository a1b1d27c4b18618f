#!/usr/bin/env bash
# The atmospheric part of make demo (seed 001): builds three steel objects in air, rusts each
# headless through Corrode's batch command line, bakes each one's maps into OUT/maps/, renders
# them with the Corrode Rust material on those maps and puts the three side by side in
# OUT/atmospheric.png:
#   a bolt on a stainless plate, 10 years in C4 (galvanic couple);
#   a pipe through a concrete wall, 10 years in C4 (differential aeration by the wall);
#   a 0.5 mm sheet, 12 years at seed 001 Table 3's "high", pitting, rusted through.
#   demo/run_atmospheric.sh BLENDER ADDON_DIR OUT
# Expects OUT/user/addons/corrode to be the built add-on and BLENDER_USER_SCRIPTS=OUT/user, as
# run_demo.sh sets them up; run alone, it does the same.
set -euo pipefail
BLENDER=$1 ADDON_DIR=$(readlink -f "$2") OUT=$3
here=$(dirname "$(readlink -f "$0")")
mkdir -p "$OUT/user/addons"
OUT=$(readlink -f "$OUT")
ln -sfn "$ADDON_DIR" "$OUT/user/addons/corrode"
export BLENDER_USER_SCRIPTS="$OUT/user"
scene="$OUT/atmospheric_scene.blend" rusted="$OUT/atmospheric_rusted.blend"
batch() {  # batch FILE ARGS...: one atmospheric run through the add-on's batch command line
  local file=$1; shift
  "$BLENDER" -b "$file" --addons corrode --python-exit-code 1 -P "$ADDON_DIR/batch.py" -- \
    --simulate atmospheric --bake "$OUT/maps" --bake-resolution 1024 --bake-formats exr,png "$@" \
    | grep '^corrode batch'
}

"$BLENDER" -b --factory-startup --addons corrode --python-exit-code 1 \
  -P "$here/make_atmospheric_scene.py" -- "$scene" | grep '^make_atmospheric_scene'
# The plate's metal (stainless steel), the bolt's galvanic clamp and the pipe's aeration
# distance are set on the objects by make_atmospheric_scene.py.
batch "$scene" --objects Bolt --partners Plate --years 10 --corrosivity C4 --thickness 0.008 \
  --seed 1 --save "$rusted"
batch "$rusted" --objects Pipe --years 10 --corrosivity C4 --thickness 0.004 --seed 2
batch "$rusted" --objects Sheet --years 12 --corrosivity high --thickness 0.0005 --mode pitting \
  --resolution 128 --seed 3
"$BLENDER" -b "$rusted" --addons corrode --python-exit-code 1 -P "$here/render_atmospheric.py" -- \
  "$OUT" | grep -E '^atmospheric|^Saved'
montage "$OUT"/atmospheric_{bolt,pipe,sheet}.png -tile 3x1 -geometry +4+4 -background '#202020' \
  "$OUT/atmospheric.png"
echo "demo: wrote $OUT/atmospheric.png"
