/**
 * scripts/rustToolchain.mjs (the first step of `npm start` and `npm test`): installs the toolchain and
 * the wasm target that wasm/rust-toolchain.toml pins only when they are missing, and stops with the
 * exact command when rustup is missing or an install fails. rustup is replaced by a recording fake.
 */
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { ensureRustToolchain, type RunResult, readToolchainFile } from '../../scripts/rustToolchain.mjs';

const wasmDir = join(__dirname, '../../wasm');

function fakeRustup(state: { toolchains: string[]; targets: string[]; fail?: string }) {
  const calls: string[] = [];
  const run = (command: string, args: string[]): RunResult => {
    calls.push([command, ...args].join(' '));
    if (command !== 'rustup' || state.fail === 'missing') return { status: null, stdout: '' };
    const [verb, sub] = args;
    if (verb === '--version') return { status: 0, stdout: 'rustup 1.28.2' };
    if (verb === 'toolchain' && sub === 'list') return { status: 0, stdout: state.toolchains.join('\n') };
    if (verb === 'toolchain' && sub === 'install') return { status: state.fail === 'toolchain' ? 1 : 0, stdout: '' };
    if (verb === 'target' && sub === 'list') return { status: 0, stdout: state.targets.join('\n') };
    if (verb === 'target' && sub === 'add') return { status: state.fail === 'target' ? 1 : 0, stdout: '' };
    throw new Error(`unexpected rustup ${args.join(' ')}`);
  };
  return { run, calls };
}

describe('scripts/rustToolchain.mjs', () => {
  const { channel } = readToolchainFile('[toolchain]\nchannel = "1.95.0"\ntargets = ["wasm32-unknown-unknown"]\n');

  it('reads the pinned channel and targets', () => {
    expect(channel).toBe('1.95.0');
    expect(readToolchainFile('[toolchain]\nchannel = "1.2.3"\n')).toEqual({ channel: '1.2.3', targets: [] });
  });

  it('installs nothing when the toolchain and target are there', () => {
    const rustup = fakeRustup({
      toolchains: ['stable-x86_64-unknown-linux-gnu (default)', '1.95.0-x86_64-unknown-linux-gnu'],
      targets: ['wasm32-unknown-unknown', 'x86_64-unknown-linux-gnu'],
    });
    expect(ensureRustToolchain({ wasmDir, run: rustup.run, log: () => {} })).toEqual({ ok: true, installed: [] });
    expect(rustup.calls.filter((c) => /toolchain install|target add/.test(c))).toEqual([]);
  });

  it('installs a missing toolchain, then a missing target', () => {
    const rustup = fakeRustup({ toolchains: ['stable-x86_64-unknown-linux-gnu (default)'], targets: [] });
    expect(ensureRustToolchain({ wasmDir, run: rustup.run, log: () => {} })).toEqual({
      ok: true,
      installed: ['1.95.0', 'wasm32-unknown-unknown'],
    });
    expect(rustup.calls).toContain('rustup toolchain install');
    expect(rustup.calls).toContain('rustup target add --toolchain 1.95.0 wasm32-unknown-unknown');
  });

  it('stops with the exact command when rustup is missing or an install fails', () => {
    const command =
      '(cd wasm && rustup toolchain install && rustup target add --toolchain 1.95.0 wasm32-unknown-unknown)';
    for (const fail of ['missing', 'toolchain', 'target']) {
      const rustup = fakeRustup({ toolchains: [], targets: [], fail });
      const got = ensureRustToolchain({ wasmDir, run: rustup.run, log: () => {} });
      expect(got.ok).toBe(false);
      if (!got.ok) expect(got.message).toContain(command);
    }
  });
});
