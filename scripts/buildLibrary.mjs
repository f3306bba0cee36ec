#!/usr/bin/env node
// Builds the npm package of <atlas-body> (issue 15; docs/embedding.md, "From npm"): the ES module (vite
// library mode, three.js left to the host as a peer dependency), its .d.ts types (tsc), the files it finds
// beside itself at run time (the default model, the skin masks, the motion clips, the wasm module), a package.json, and
// the tarball `npm pack` makes of it.
//
//   node scripts/buildLibrary.mjs        → dist-lib/package/ and dist-lib/atlas-body-<version>.tgz
//
// Its own folder, not under the app's dist/: `npm run build` (vite build) empties dist/ each time.
import { execFileSync } from 'node:child_process';
import { cpSync, mkdirSync, readdirSync, readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';

const root = join(import.meta.dirname, '..');
const outRoot = join(root, 'dist-lib');
const out = join(outRoot, 'package');
const bin = (name) => join(root, 'node_modules', '.bin', name);
const run = (command, args) => execFileSync(command, args, { cwd: root, stdio: 'inherit' });

run(bin('vite'), ['build', '-c', 'vite.lib.config.ts', '--logLevel', 'warn']);
run(bin('tsc'), ['-p', 'tsconfig.lib.json']);

cpSync(join(root, 'wasm', 'pkg', 'atlas_kinematics.wasm'), join(out, 'atlas_kinematics.wasm'));
mkdirSync(join(out, 'models', 'default'), { recursive: true });
for (const name of readdirSync(join(root, 'public', 'models', 'default'))) {
  // The widget runs the correctives' MLP in wasm: the ONNX graphs stay out of the package.
  if (!name.endsWith('.onnx'))
    cpSync(join(root, 'public', 'models', 'default', name), join(out, 'models', 'default', name));
}
cpSync(join(root, 'public', 'assets', 'skin'), join(out, 'assets', 'skin'), { recursive: true });
cpSync(join(root, 'public', 'clips'), join(out, 'clips'), { recursive: true });

const app = JSON.parse(readFileSync(join(root, 'package.json'), 'utf8'));
const pkg = {
  name: 'atlas-body',
  version: app.version,
  description: 'The ATLAS Web body viewer as a custom element, <atlas-body>, for any page',
  type: 'module',
  module: './atlas-body.js',
  types: './types/widget/library.d.ts',
  exports: { '.': { types: './types/widget/library.d.ts', import: './atlas-body.js' } },
  files: ['*.js', '*.wasm', 'types', 'models', 'assets', 'clips', 'LICENSE.md'],
  sideEffects: true,
  peerDependencies: { three: `^${app.dependencies.three}` },
  license: 'SEE LICENSE IN LICENSE.md',
};
writeFileSync(join(out, 'package.json'), `${JSON.stringify(pkg, null, 2)}\n`);
cpSync(join(root, 'public', 'models', 'default', 'LICENSE.md'), join(out, 'LICENSE.md'));
run('npm', ['pack', '--silent', '--pack-destination', outRoot, out]);
console.log(`atlas-body ${pkg.version}: dist-lib/package/ and dist-lib/atlas-body-${pkg.version}.tgz`);
