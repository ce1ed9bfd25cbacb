// Runs the Khronos glTF-Validator (npm gltf-validator, found through NODE_PATH) on each
// .glb named on the command line; prints {path: report} as JSON (the report as the
// validator writes it: issues.numErrors, issues.messages[].code, info.totalVertexCount, ...).
const fs = require("fs");
const validator = require("gltf-validator");

(async () => {
  const reports = {};
  for (const path of process.argv.slice(2)) {
    reports[path] = await validator.validateBytes(new Uint8Array(fs.readFileSync(path)),
                                                  {uri: path, maxIssues: 100});
  }
  process.stdout.write(JSON.stringify(reports));
})().catch((e) => {
  console.error(e);
  process.exit(1);
});
