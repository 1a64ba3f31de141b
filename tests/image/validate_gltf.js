// Validates glTF files with the Khronos glTF-Validator (npm package gltf-validator):
// prints every message and exits 1 when a file has errors, 77 (skip) when the package is
// not installed (npm install gltf-validator somewhere, and put its node_modules on
// NODE_PATH). Usage: node validate_gltf.js file.gltf ...
'use strict';
const fs = require('fs');
const path = require('path');

let validator;
try {
  validator = require('gltf-validator');
} catch (e) {
  console.log('gltf-validator is not installed (npm install gltf-validator; set NODE_PATH)');
  process.exit(77);
}

(async () => {
  let failed = false;
  for (const file of process.argv.slice(2)) {
    const report = await validator.validateBytes(new Uint8Array(fs.readFileSync(file)), {
      uri: path.basename(file),
      externalResourceFunction: (uri) => new Promise((resolve, reject) => {
        fs.readFile(path.join(path.dirname(file), decodeURIComponent(uri)),
                    (err, data) => err ? reject(err.toString()) : resolve(new Uint8Array(data)));
      }),
    });
    const i = report.issues;
    console.log(`${file}: ${i.numErrors} errors, ${i.numWarnings} warnings, ${i.numInfos} infos`);
    for (const m of i.messages) console.log(`  [${m.severity}] ${m.code} ${m.pointer || ''} ${m.message}`);
    if (i.numErrors > 0) failed = true;
  }
  process.exit(failed ? 1 : 0);
})().catch((e) => { console.log(String(e)); process.exit(1); });
