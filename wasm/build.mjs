// Builds the kinematics crate for wasm32 and places the module where src/kinematics/ imports it.
// Run by `npm start`, `npm test` and `npm run bench`, so nobody builds it by hand.
//   node wasm/build.mjs           pkg/atlas_kinematics.wasm (the app's module)
//   node wasm/build.mjs --bench   pkg/atlas_kinematics_bench.wasm (adds the synthetic bodies of the benchmarks)
import { execFileSync } from 'node:child_process';
import { copyFileSync, mkdirSync, statSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const crate = dirname(fileURLToPath(import.meta.url));
const bench = process.argv.includes('--bench');
// A separate target directory keeps the two feature sets from rebuilding each other.
const targetDir = join(crate, 'target', bench ? 'bench' : '.');
const features = bench ? ['--features', 'synthetic'] : [];
try {
  execFileSync(
    'cargo',
    ['build', '--release', '--target', 'wasm32-unknown-unknown', '--target-dir', targetDir, ...features],
    {
      cwd: crate,
      stdio: ['ignore', 'inherit', 'inherit'],
    },
  );
} catch (error) {
  const missing = error && error.code === 'ENOENT';
  console.error(
    missing
      ? 'cargo not found: install Rust from https://rustup.rs, then run this command again.'
      : 'The wasm build failed (see above). If the target is missing: rustup target add wasm32-unknown-unknown',
  );
  process.exit(1);
}
const built = join(targetDir, 'wasm32-unknown-unknown', 'release', 'atlas_kinematics.wasm');
const out = join(crate, 'pkg', bench ? 'atlas_kinematics_bench.wasm' : 'atlas_kinematics.wasm');
mkdirSync(dirname(out), { recursive: true });
copyFileSync(built, out);
console.log(`wasm: ${out} (${(statSync(out).size / 1024).toFixed(1)} KiB)`);
