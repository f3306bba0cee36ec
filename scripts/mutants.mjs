// Mutation checks: applies each known bug alone to the source, runs the tests that are meant to
// catch it and reports whether they failed, as they must. Not part of `npm test` (it takes minutes);
//   node scripts/mutants.mjs              every mutant
//   node scripts/mutants.mjs lod-smallest-weights  the named ones
// Each test command first runs on the unchanged tree and must pass there. It works on a scratch
// worktree of the last commit (node_modules and tools/.venv linked in, the built wasm/pkg copied), so
// the working tree is never touched: commit what you want checked first. Exits non-zero when a mutant
// survives or no longer applies (its code moved: update scripts/mutantList.mjs).
import { spawnSync } from 'node:child_process';
import { cpSync, existsSync, mkdtempSync, readFileSync, rmSync, symlinkSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { MUTANTS } from './mutantList.mjs';

const root = new URL('..', import.meta.url).pathname;
const wanted = process.argv.slice(2);
const chosen = wanted.length ? MUTANTS.filter((m) => wanted.includes(m.name)) : MUTANTS;
if (wanted.length && chosen.length !== wanted.length) {
  console.error(`unknown mutant; known: ${MUTANTS.map((m) => m.name).join(', ')}`);
  process.exit(2);
}

const git = (...args) => spawnSync('git', args, { cwd: root, encoding: 'utf8' });
const work = join(mkdtempSync(join(tmpdir(), 'atlas-mutants-')), 'tree');
if (git('worktree', 'add', '--detach', work, 'HEAD').status !== 0) {
  console.error('git worktree add failed');
  process.exit(2);
}
for (const built of ['node_modules', 'tools/.venv'])
  if (existsSync(join(root, built))) symlinkSync(join(root, built), join(work, built));
// Copied, not linked: vite serves nothing from outside its root, and the wasm module is fetched.
cpSync(join(root, 'wasm', 'pkg'), join(work, 'wasm', 'pkg'), { recursive: true });
const cleanUp = () => {
  git('worktree', 'remove', '--force', work);
  rmSync(join(work, '..'), { recursive: true, force: true });
};
process.on('exit', cleanUp);
for (const signal of ['SIGINT', 'SIGTERM']) process.on(signal, () => process.exit(130));

const runIn = (command) =>
  spawnSync(command[0], command.slice(1), {
    cwd: work,
    encoding: 'utf8',
    env: { ...process.env, NO_COLOR: '1', FORCE_COLOR: '0' },
  });

// Each command must pass on the unchanged tree first, or a failure would say nothing about the bug.
for (const command of new Set(chosen.map((m) => m.command.join('\0')))) {
  const argv = command.split('\0');
  const run = runIn(argv);
  if (run.status !== 0) {
    console.error(`${argv.join(' ')} fails without any mutant:\n${run.stdout}${run.stderr}`);
    process.exit(2);
  }
}

const results = [];
for (const mutant of chosen) {
  const path = join(work, mutant.file);
  const original = readFileSync(path, 'utf8');
  const hits = original.split(mutant.find).length - 1;
  if (hits !== 1) {
    results.push({ mutant, outcome: `does not apply (${hits} matches of its code)` });
    continue;
  }
  writeFileSync(path, original.replace(mutant.find, mutant.replace));
  console.log(`\n== ${mutant.name}: ${mutant.bug}\n   ${mutant.command.join(' ')}`);
  const t0 = Date.now();
  const run = runIn(mutant.command);
  writeFileSync(path, original);
  const output = `${run.stdout ?? ''}${run.stderr ?? ''}`;
  // A failure must come from an assertion, not from a mutant that breaks the build or the runner.
  const lines = output.split('\n').map((l) => l.trim());
  const failedLines = [
    ...lines.filter((l) => /AssertionError|panicked at|assert(ion)? failed/.test(l)).slice(0, 2),
    ...lines.filter((l) => /^(×|FAILED)/.test(l)).slice(0, 2),
  ];
  const outcome =
    run.status === 0 ? 'SURVIVED (tests passed)' : failedLines.length ? 'caught' : 'failed, but not on an assertion';
  results.push({ mutant, outcome, seconds: (Date.now() - t0) / 1000, evidence: failedLines });
  console.log(`   ${outcome} in ${((Date.now() - t0) / 1000).toFixed(0)} s`);
  for (const l of failedLines) console.log(`   ${l}`);
}

console.log('\nmutant                         outcome');
for (const r of results) console.log(`${r.mutant.name.padEnd(30)} ${r.outcome}`);
process.exit(results.every((r) => r.outcome === 'caught') ? 0 : 1);
