// The Rust toolchain and wasm target that wasm/rust-toolchain.toml pins, installed when missing (rustup's
// own auto-install can be off: RUSTUP_AUTO_INSTALL=0), or a stop at once with the exact command to run.
// Used by scripts/setup.mjs before the wasm build.
import { spawnSync } from 'node:child_process';
import { readFileSync } from 'node:fs';

const WASM_TARGET = 'wasm32-unknown-unknown';

/** `{ channel, targets }` of a rust-toolchain.toml's `[toolchain]` table. */
export function readToolchainFile(text) {
  const channel = /^\s*channel\s*=\s*"([^"]+)"/m.exec(text)?.[1];
  if (!channel) throw new Error('rust-toolchain.toml names no channel');
  const list = /^\s*targets\s*=\s*\[([^\]]*)\]/m.exec(text)?.[1] ?? '';
  const targets = [...list.matchAll(/"([^"]+)"/g)].map((m) => m[1]);
  return { channel, targets };
}

/** Runs a command and returns `{ status, stdout }` (status null when the command does not exist). */
function spawn(command, args, cwd) {
  const r = spawnSync(command, args, { cwd, encoding: 'utf8', stdio: ['ignore', 'pipe', 'inherit'] });
  return { status: r.error ? null : r.status, stdout: r.stdout ?? '' };
}

/**
 * Makes sure the pinned toolchain and the wasm target are installed.
 * @param {{ wasmDir: string, run?: typeof spawn, log?: (line: string) => void }} options `run` is
 *   replaceable for tests
 * @returns {{ ok: true, installed: string[] } | { ok: false, message: string }}
 */
export function ensureRustToolchain({ wasmDir, run = spawn, log = console.log }) {
  const { channel, targets } = readToolchainFile(readFileSync(`${wasmDir}/rust-toolchain.toml`, 'utf8'));
  const wanted = [...new Set([...targets, WASM_TARGET])];
  const command = `(cd wasm && rustup toolchain install && rustup target add --toolchain ${channel} ${wanted.join(' ')})`;
  const fail = (why) => ({ ok: false, message: `${why}\nRun this, then try again:\n  ${command}` });
  if (run('rustup', ['--version'], wasmDir).status === null) {
    return fail('rustup not found: install Rust from https://rustup.rs (the wasm build needs its pinned toolchain).');
  }
  const installed = [];
  const toolchains = run('rustup', ['toolchain', 'list'], wasmDir).stdout;
  if (!toolchains.split('\n').some((line) => line.startsWith(`${channel}-`) || line.startsWith(`${channel} `))) {
    log(`Installing the Rust toolchain ${channel} that wasm/rust-toolchain.toml pins…`);
    if (run('rustup', ['toolchain', 'install'], wasmDir).status !== 0) {
      return fail(`Could not install the Rust toolchain ${channel}.`);
    }
    installed.push(channel);
  }
  const have = run('rustup', ['target', 'list', '--installed', '--toolchain', channel], wasmDir).stdout.split('\n');
  const missing = wanted.filter((t) => !have.includes(t));
  if (missing.length) {
    log(`Installing the Rust target ${missing.join(', ')} for ${channel}…`);
    if (run('rustup', ['target', 'add', '--toolchain', channel, ...missing], wasmDir).status !== 0) {
      return fail(`Could not install the Rust target ${missing.join(', ')}.`);
    }
    installed.push(...missing);
  }
  return { ok: true, installed };
}
