// Runs the Khronos glTF-Validator over every file named on the command line and prints one JSON
// line per file: {"file", "errors": count, "codes": [error codes], "first": "pointer: message"}.
// External resources are read from the file's own folder only (a URI leaving it is an I/O
// error, as Halogen refuses it). Called by tests/render/gltf_oracle.py.
import { readFile } from "node:fs/promises";
import path from "node:path";
import validator from "gltf-validator";

for (const file of process.argv.slice(2)) {
  const dir = path.resolve(path.dirname(file));
  let line;
  try {
    const data = new Uint8Array(await readFile(file));
    const report = await validator.validateBytes(data, {
      uri: path.basename(file),
      maxIssues: 0,
      externalResourceFunction: async (uri) => {
        const full = path.resolve(dir, decodeURIComponent(uri));
        if (!full.startsWith(dir + path.sep)) throw new Error("outside the folder");
        return new Uint8Array(await readFile(full));
      },
    });
    const errors = report.issues.messages.filter((m) => m.severity === 0);
    line = {
      file,
      errors: report.issues.numErrors,
      codes: [...new Set(errors.map((m) => m.code))],
      first: errors.length ? `${errors[0].pointer ?? ""}: ${errors[0].message}` : "",
    };
  } catch (e) {
    line = { file, errors: 1, codes: ["VALIDATOR_EXCEPTION"], first: String(e) };
  }
  console.log(JSON.stringify(line));
}
