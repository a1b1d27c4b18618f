#!/usr/bin/env bash
# make demo: fetches the CC0 HDRIs the renders are lit by (scripts/fetch-hdri.sh, into OUT/hdri);
# builds the default scene, rusts it headless through Corrode's batch command line, renders the
# six tendency distributions and puts them side by side in OUT/corrode_demo.png; then grows rust
# on a real-size chain with the seawater model (69 iterations, two currents swinging as in seed 000
# Table 1), bakes its maps into OUT/maps/ (layers EXR, PBR set as EXR and 16-bit PNG, glTF
# packing), renders it with the Corrode Rust material on those maps into OUT/seawater.png (mid
# shot) and OUT/seawater_close.png (close-up), and as a time-lapse strip (the material's Time from
# 0 to the end) into OUT/seawater_timelapse.png, and writes the run's history plot to
# OUT/seawater_history.png; then leaves a bolt, a pipe and a thin sheet in air with the
# atmospheric model (run_atmospheric.sh) and renders them into OUT/atmospheric.png and
# OUT/atmospheric_close.png.
#   demo/run_demo.sh BLENDER ADDON_DIR OUT
set -euo pipefail
BLENDER=$1 ADDON_DIR=$(readlink -f "$2") OUT=$3
here=$(dirname "$(readlink -f "$0")")
mkdir -p "$OUT/user/addons"
OUT=$(readlink -f "$OUT")
ln -sfn "$ADDON_DIR" "$OUT/user/addons/corrode"   # the built add-on, without touching ~/.config
export BLENDER_USER_SCRIPTS="$OUT/user"
"$here/../scripts/fetch-hdri.sh" "$OUT/hdri" city studio

"$BLENDER" -b --factory-startup --python-exit-code 1 -P "$here/make_scene.py" -- "$OUT/scene.blend"
"$BLENDER" -b "$OUT/scene.blend" --addons corrode --python-exit-code 1 -P "$ADDON_DIR/batch.py" -- \
  --objects Chain --fields --seed 1 \
  --current 1 0.3 0 1.0 15 --current -0.4 1 0 0.8 15 \
  --preview rust_tendency_hematite --save "$OUT/scene_rusted.blend"
"$BLENDER" -b "$OUT/scene_rusted.blend" --addons corrode --python-exit-code 1 -P "$here/render.py" -- "$OUT"
montage "$OUT"/tendency_{magnetite,hematite,blister,deposit,pit,crack}.png -tile 3x2 -geometry +4+4 \
  -background '#202020' "$OUT/corrode_demo.png"
echo "demo: wrote $OUT/corrode_demo.png"

"$BLENDER" -b --factory-startup --python-exit-code 1 -P "$here/make_seawater_scene.py" -- \
  "$OUT/seawater_scene.blend" | grep '^make_seawater_scene'
"$BLENDER" -b "$OUT/seawater_scene.blend" --addons corrode --python-exit-code 1 -P "$ADDON_DIR/batch.py" -- \
  --objects Chain --simulate seawater --iterations 69 --frequency 1 --seed 1 \
  --current 1 0.3 0 1.0 15 --current -0.4 1 0 0.8 15 --plot "$OUT/seawater_history.png" \
  --bake "$OUT/maps" --bake-resolution 2048 --bake-formats exr,png --bake-preset gltf \
  --save "$OUT/scene_seawater.blend"
"$BLENDER" -b "$OUT/scene_seawater.blend" --addons corrode --python-exit-code 1 \
  -P "$here/render_seawater.py" -- "$OUT"
"$BLENDER" -b "$OUT/scene_seawater.blend" --addons corrode --python-exit-code 1 \
  -P "$here/render_timelapse.py" -- "$OUT"
montage "$OUT"/timelapse_*.png -tile 5x1 -geometry +2+2 -background '#202020' "$OUT/seawater_timelapse.png"
echo "demo: wrote $OUT/seawater.png, $OUT/seawater_close.png, $OUT/seawater_timelapse.png, $OUT/seawater_history.png and $OUT/maps/"

"$here/run_atmospheric.sh" "$BLENDER" "$ADDON_DIR" "$OUT"
