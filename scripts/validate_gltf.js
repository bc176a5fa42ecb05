// Validates glTF/GLB files with the Khronos glTF validator (npm package `gltf-validator`).
// Usage: IMSEG_GLTF_VALIDATOR=/path/to/node_modules/gltf-validator node scripts/validate_gltf.js FILE...
// Prints one JSON line per file with the issue counts; exits 1 when any file has an error.
const validator = require(process.env.IMSEG_GLTF_VALIDATOR || 'gltf-validator');
const fs = require('fs');

(async () => {
  let failed = false;
  for (const file of process.argv.slice(2)) {
    const report = await validator.validateBytes(new Uint8Array(fs.readFileSync(file)));
    const issues = report.issues;
    console.log(JSON.stringify({
      file,
      errors: issues.numErrors,
      warnings: issues.numWarnings,
      messages: issues.messages.slice(0, 10),
    }));
    failed = failed || issues.numErrors > 0;
  }
  process.exit(failed ? 1 : 0);
})().catch((e) => { console.error(e); process.exit(2); });
