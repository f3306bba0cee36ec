/** `{ channel, targets }` of a rust-toolchain.toml's `[toolchain]` table (scripts/rustToolchain.mjs). */
export function readToolchainFile(text: string): { channel: string; targets: string[] };
/** What the runner returns: the exit status (null: no such command) and stdout. */
export type RunResult = { status: number | null; stdout: string };
/** Makes sure the pinned toolchain and the wasm target are installed. */
export function ensureRustToolchain(options: {
  wasmDir: string;
  run?: (command: string, args: string[], cwd: string) => RunResult;
  log?: (line: string) => void;
}): { ok: true; installed: string[] } | { ok: false; message: string };
