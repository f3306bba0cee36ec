// First step of `npm start`, `npm test` and `npm run bench`: installs the npm packages from the
// lockfile when they are missing or stale, installs the Rust toolchain and wasm target that
// wasm/rust-toolchain.toml pins when they are missing, then builds the wasm module. Uses only Node built-ins,
// so it runs on a fresh clone.
import { spawnSync } from 'node:child_process';
import { createHash } from 'node:crypto';
import { existsSync, readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { ensureRustToolchain } from './rustToolchain.mjs';

const root = new URL('..', import.meta.url).pathname;
const lock = join(root, 'package-lock.json');
const stamp = join(root, 'node_modules', '.atlas-lock.sha256');
const want = createHash('sha256').update(readFileSync(lock)).digest('hex');

function run(command, args) {
  const r = spawnSync(command, args, { cwd: root, stdio: 'inherit' });
  if (r.error?.code === 'ENOENT') {
    console.error(`${command} not found: see README.md, "Prerequisites".`);
    process.exit(1);
  }
  if (r.status !== 0) process.exit(r.status ?? 1);
}

if (!existsSync(stamp) || readFileSync(stamp, 'utf8') !== want) {
  console.log('Installing npm packages from package-lock.json (npm ci)…');
  run('npm', ['ci', '--no-audit', '--no-fund']);
  writeFileSync(stamp, want);
}
const rust = ensureRustToolchain({ wasmDir: join(root, 'wasm') });
if (!rust.ok) {
  console.error(rust.message);
  process.exit(1);
}
run('node', [join(root, 'wasm', 'build.mjs')]);
