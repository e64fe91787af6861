// Validates one .glb or .gltf file with the Khronos glTF-Validator. Prints a summary line and every issue;
// exits 0 when there are no errors and no warnings, 1 when there are, 2 when the file cannot be read.
// Usage: node scripts/npm/validate.js <file.glb|file.gltf>
const fs = require('fs');
const path = require('path');
const validator = require('gltf-validator');

const file = process.argv[2];
if (!file) {
    console.error('usage: node validate.js <file.glb|file.gltf>');
    process.exit(2);
}
let bytes;
try {
    bytes = new Uint8Array(fs.readFileSync(file));
} catch (e) {
    console.error(`${file}: cannot read: ${e.message}`);
    process.exit(2);
}
const external = (uri) => new Promise((resolve, reject) => {
    fs.readFile(path.resolve(path.dirname(file), decodeURIComponent(uri)),
        (err, data) => err ? reject(err.toString()) : resolve(new Uint8Array(data)));
});
validator.validateBytes(bytes, { uri: path.basename(file), maxIssues: 100, externalResourceFunction: external })
    .then((report) => {
        const i = report.issues;
        console.log(`errors=${i.numErrors} warnings=${i.numWarnings} infos=${i.numInfos} hints=${i.numHints}`);
        for (const m of i.messages)
            console.log(`  [${['error', 'warning', 'info', 'hint'][m.severity]}] ${m.code} ${m.pointer || ''}: ${m.message}`);
        process.exit(i.numErrors + i.numWarnings > 0 ? 1 : 0);
    })
    .catch((e) => {
        console.error(`${file}: validator failed: ${e}`);
        process.exit(2);
    });
