#!/usr/bin/env bash
# glTF check: Blender rusts and bakes a torus, exports it with its own glTF exporter, and the
# Khronos glTF-Validator (npm package gltf-validator, pinned in package-lock.json) must report
# no errors and find the baked base colour, metallic-roughness and normal textures.
#
#   tests/gltf/run.sh BLENDER ZIP OUTDIR
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
BLENDER=$1
ZIP=$(readlink -f "$2")
OUTDIR=$(mkdir -p "$3" && cd "$3" && pwd)
if [ ! -d "$here/node_modules/gltf-validator" ]; then
  (cd "$here" && npm ci --no-audit --no-fund --loglevel=error)
fi
# shellcheck source=../blender/install_addon.sh
. "$here/../blender/install_addon.sh"
USERDIR=$(mktemp -d "${TMPDIR:-/tmp}/corrode-gltf-user.XXXXXX")
trap 'rm -rf "$USERDIR"' EXIT
corrode_user_env "$USERDIR"
corrode_install "$BLENDER" "$ZIP" "$OUTDIR/install.log" || { echo "gltf: install failed (see $OUTDIR/install.log)"; exit 1; }
if ! "$BLENDER" -b --python-exit-code 1 -P "$here/export_baked.py" -- --outdir "$OUTDIR" > "$OUTDIR/export.log" 2>&1; then
  echo "gltf: export failed"; tail -n 30 "$OUTDIR/export.log"; exit 1
fi
node "$here/validate.mjs" "$OUTDIR/rusted_torus.glb"
