// Validate glTF/GLB files with the Khronos glTF-Validator (npm gltf-validator 2.0.0-dev.3.10).
// Usage: node gltf_validate.mjs FILE...   Prints one JSON line per file: {file, errors, warnings,
// infos, hints, messages}; exits 1 when a file has an error, 3 when gltf-validator is missing.
import { readFile } from "node:fs/promises";
import { createRequire } from "node:module";
import path from "node:path";

const require = createRequire(import.meta.url);
let validator;
try {
  validator = require("gltf-validator");
} catch (e) {
  console.error("gltf-validator is not installed (npm install gltf-validator@2.0.0-dev.3.10)");
  process.exit(3);
}
let failed = false;
for (const file of process.argv.slice(2)) {
  const data = new Uint8Array(await readFile(file));
  const report = await validator.validateBytes(data, {
    uri: path.basename(file),
    externalResourceFunction: (uri) =>
      readFile(path.resolve(path.dirname(file), decodeURIComponent(uri))).then((b) => new Uint8Array(b)),
  });
  const s = report.issues;
  console.log(JSON.stringify({ file, errors: s.numErrors, warnings: s.numWarnings, infos: s.numInfos,
    hints: s.numHints, messages: s.messages }));
  if (s.numErrors > 0) failed = true;
}
process.exit(failed ? 1 : 0);
