// actionlint (rhysd/actionlint 1.6.22 compiled to WebAssembly: the npm package "actionlint" 2.0.6) on the
// workflow files named on the command line. Prints "file:line:col: message [kind]" per error; exit 1 on
// any error, 2 when the linter is not installed. The package is looked up in $ACTIONLINT_NODE_MODULES,
// else .ci-tools/node_modules (`npm install --prefix .ci-tools actionlint@2.0.6`, as .ci/steps/20-python.sh does).
//
//   node tools/actionlint.mjs .github/workflows/replicate.yml
import { readFileSync, existsSync } from "node:fs";
import { join, resolve, dirname } from "node:path";
import { fileURLToPath, pathToFileURL } from "node:url";

const repo = resolve(dirname(fileURLToPath(import.meta.url)), "..");
const modules = process.env.ACTIONLINT_NODE_MODULES || join(repo, ".ci-tools", "node_modules");
const entry = join(modules, "actionlint", "node.mjs");
if (!existsSync(entry)) {
  console.error(`actionlint: not installed: expected ${entry} (npm install --prefix .ci-tools actionlint@2.0.6)`);
  process.exit(2);
}
const { createLinter } = await import(pathToFileURL(entry).href);
const lint = await createLinter();
let errors = 0;
for (const file of process.argv.slice(2)) {
  for (const e of lint(readFileSync(file, "utf8"), file)) {
    console.log(`${e.file}:${e.line}:${e.column}: ${e.message} [${e.kind}]`);
    errors += 1;
  }
}
process.exit(errors ? 1 : 0);
