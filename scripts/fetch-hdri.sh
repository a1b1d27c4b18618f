#!/usr/bin/env bash
# Fetches Poly Haven's CC0 HDRIs (512x256 equirectangular EXRs) for the demo renders from the npm
# package @pmndrs/assets, which ships them base64-encoded as ES modules (hdri/<name>.exr.js,
# `export default 'data:application/exr;base64,...'`), and decodes them into real .exr files.
#
#   scripts/fetch-hdri.sh DEST_DIR [NAME...]    all HDRIs, or only the NAMEs given (e.g. park studio)
#
# Environment:
#   CORRODE_NPM_CACHE   where the package is installed (default /var/cache/corrode/npm); the
#                       install is skipped when the pinned version is already there
#
# Writes DEST_DIR/<name>.exr and DEST_DIR/README (source, version, licence), and checks each
# file's EXR magic number and, when exrheader is installed, its header.
set -euo pipefail

PKG=@pmndrs/assets
VERSION=1.7.0   # pinned: 18 HDRIs, DWAB-compressed half-float RGB, which Blender 3.4 reads
CACHE=${CORRODE_NPM_CACHE:-/var/cache/corrode/npm}

[ $# -ge 1 ] || { echo "usage: $0 DEST_DIR [NAME...]" >&2; exit 2; }
DEST=$1; shift
if ! command -v node >/dev/null || ! command -v npm >/dev/null; then
  echo "fetch-hdri: node and npm are needed (apt-get install nodejs npm)" >&2; exit 1
fi

PKG_DIR=$CACHE/node_modules/$PKG
installed=$(node -p 'require(process.argv[1]).version' "$PKG_DIR/package.json" 2>/dev/null || true)
if [ "$installed" != "$VERSION" ]; then
  mkdir -p "$CACHE"
  # --prefix keeps it out of any project; --ignore-scripts: the package is data, nothing to run.
  npm install --prefix "$CACHE" --no-save --no-audit --no-fund --ignore-scripts --loglevel=error \
    "$PKG@$VERSION" >&2
fi

mkdir -p "$DEST"
# Importing the module (rather than cutting the text with a regex) reads the string exactly as a
# bundler would, whatever quoting or line breaks a later version uses.
node --input-type=module - "$PKG_DIR/hdri" "$DEST" "$@" <<'EOF'
import fs from "node:fs";
import path from "node:path";
import { pathToFileURL } from "node:url";

const [src, dest, ...wanted] = process.argv.slice(2);
const all = fs.readdirSync(src).filter((f) => f.endsWith(".exr.js")).map((f) => f.slice(0, -7)).sort();
const unknown = wanted.filter((n) => !all.includes(n));
if (unknown.length) {
  console.error(`fetch-hdri: no HDRI named ${unknown.join(", ")}; there are: ${all.join(" ")}`);
  process.exit(1);
}
for (const name of wanted.length ? wanted : all) {
  const { default: url } = await import(pathToFileURL(path.join(src, `${name}.exr.js`)).href);
  const m = /^data:[^,]*;base64,/.exec(url);
  if (!m) throw new Error(`${name}: not a base64 data URL`);
  const exr = Buffer.from(url.slice(m[0].length), "base64");
  if (exr.readUInt32LE(0) !== 20000630) throw new Error(`${name}: decoded data is not an EXR`);
  fs.writeFileSync(path.join(dest, `${name}.exr`), exr);
  console.log(`fetch-hdri: ${path.join(dest, name)}.exr (${exr.length} bytes)`);
}
EOF

if command -v exrheader >/dev/null; then
  for f in "$DEST"/*.exr; do
    exrheader "$f" >/dev/null || { echo "fetch-hdri: exrheader rejects $f" >&2; exit 1; }
  done
fi

cat >"$DEST/README" <<EOF
HDRIs from Poly Haven (https://polyhaven.com/hdris), as resized to 512x256 and DWAB-compressed
by the npm package $PKG@$VERSION (hdri/*.exr.js, decoded by scripts/fetch-hdri.sh).
License: CC0-1.0 (public domain), for the images and the package alike.
EOF
echo "fetch-hdri: $PKG@$VERSION, licence CC0-1.0 -> $DEST"
