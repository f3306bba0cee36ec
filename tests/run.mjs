// `npm test`: the whole test suite, in the order that fails fastest. scripts/setup.mjs has installed
// the npm packages and built the wasm module; this builds the Python environment of tools/ itself.
//   node tests/run.mjs            everything
//   node tests/run.mjs --checks   only lint, format and type checks
import { spawnSync } from 'node:child_process';
import { createHash } from 'node:crypto';
import { existsSync, readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { chromeMissingHint, dawnEnv, hasChromium } from './support/chromium.mjs';

const root = new URL('..', import.meta.url).pathname;
const checksOnly = process.argv.includes('--checks');
const env = { ...process.env, ...Object.fromEntries(Object.entries(dawnEnv).filter(([k]) => !process.env[k])) };

function step(title, command, args, options = {}) {
  console.log(`\n== ${title}: ${command} ${args.join(' ')}`);
  const r = spawnSync(command, args, { cwd: root, stdio: 'inherit', env, ...options });
  if (r.error?.code === 'ENOENT') {
    console.error(`${command} not found: see README.md, "Prerequisites".`);
    process.exit(1);
  }
  if (r.status !== 0) {
    console.error(`\n${title} failed.`);
    process.exit(r.status ?? 1);
  }
}

const bin = (name) => join(root, 'node_modules', '.bin', name);

if (!checksOnly && !hasChromium()) {
  console.error(chromeMissingHint);
  process.exit(1);
}

step('lint and format (biome)', bin('biome'), ['check', '.']);
step('types (tsc)', bin('tsc'), ['--noEmit']);
step('layers (one-way imports, no cycle)', 'node', ['scripts/layers.mjs']);
step('rustfmt', 'cargo', ['fmt', '--manifest-path', 'wasm/Cargo.toml', '--check']);
step('clippy', 'cargo', ['clippy', '--manifest-path', 'wasm/Cargo.toml', '--all-targets', '--', '-D', 'warnings']);
if (checksOnly) process.exit(0);

step('Rust tests', 'cargo', ['test', '--manifest-path', 'wasm/Cargo.toml']);

// The Python pipeline's own tests run against the committed model; the venv is rebuilt only when
// tools/requirements.txt changes.
const requirements = join(root, 'tools', 'requirements.txt');
if (existsSync(requirements) && existsSync(join(root, 'tools', 'tests'))) {
  const venv = join(root, 'tools', '.venv');
  const python = join(venv, 'bin', 'python');
  const stamp = join(venv, '.requirements.sha256');
  const want = createHash('sha256').update(readFileSync(requirements)).digest('hex');
  if (!existsSync(python) || !existsSync(stamp) || readFileSync(stamp, 'utf8') !== want) {
    step('Python venv for tools/', 'python3', ['-m', 'venv', venv]);
    step('Python packages', python, ['-m', 'pip', 'install', '-q', '-r', requirements]);
    writeFileSync(stamp, want);
  }
  step('Python tests (tools/)', python, ['-m', 'pytest', '-q', 'tools/tests']);
}

step('vitest (node, browser, e2e)', bin('vitest'), ['run']);
console.log('\nAll tests passed.');
