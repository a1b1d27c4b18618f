// Validates glTF / GLB files with the Khronos glTF-Validator and fails on any error.
//   node validate.mjs FILE.glb [FILE.gltf ...]
// Prints each file's issue counts and its messages of severity error or warning; exit 1 when a
// file has errors or lacks the PBR textures a baked Corrode material gives it.
import { readFile } from 'node:fs/promises';
import path from 'node:path';
import validator from 'gltf-validator';

const REQUIRED_TEXTURES = ['baseColorTexture', 'metallicRoughnessTexture', 'normalTexture'];

function gltfJson(bytes, file) {
  if (file.endsWith('.gltf')) return JSON.parse(new TextDecoder().decode(bytes));
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const jsonLength = view.getUint32(12, true);  // first chunk of a GLB is the JSON
  return JSON.parse(new TextDecoder().decode(bytes.subarray(20, 20 + jsonLength)));
}

let failed = false;
for (const file of process.argv.slice(2)) {
  const bytes = new Uint8Array(await readFile(file));
  const report = await validator.validateBytes(bytes, {
    uri: path.basename(file),
    maxIssues: 200,
    externalResourceFunction: (uri) =>
      readFile(path.resolve(path.dirname(file), decodeURIComponent(uri))).then((b) => new Uint8Array(b)),
  });
  const { numErrors, numWarnings, numInfos, numHints } = report.issues;
  console.log(`${file}: ${numErrors} errors, ${numWarnings} warnings, ${numInfos} infos, ${numHints} hints`);
  for (const m of report.issues.messages) {
    if (m.severity <= 1) console.log(`  ${m.severity === 0 ? 'error' : 'warning'} ${m.code} ${m.pointer ?? ''}: ${m.message}`);
  }
  const json = gltfJson(bytes, file);
  const materials = json.materials ?? [];
  const textured = materials.filter((mat) => {
    const pbr = mat.pbrMetallicRoughness ?? {};
    return REQUIRED_TEXTURES.every((t) => (pbr[t] ?? mat[t]) !== undefined);
  });
  console.log(`  ${materials.length} materials, ${textured.length} with base colour, metallic-roughness and normal textures`);
  if (numErrors > 0 || textured.length === 0) failed = true;
}
process.exit(failed ? 1 : 0);
