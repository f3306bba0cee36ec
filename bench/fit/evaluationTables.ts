/**
 * The rendered evaluation's tables (docs/fitting.md, "Results"): the means per row of the ablation, the
 * PA-PVE per body part and with half of each fit swapped for the truth; from a run, or from the JSON a
 * run writes after every render (`node scripts/fitRenders.mjs summarise --json=FILE`, for a run cut short).
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { BODY_PARTS, vertexParts } from './bodyParts';
import {
  type FitConfiguration,
  jointNames,
  loadFitModel,
  type RenderOutcome,
  readRender,
  summarise,
} from './evaluateRenders';
import { errorsOf, evaluateBody, type RenderErrors } from './truth';

/**
 * Prints the Markdown tables of `all` (`[rows][renders]` outcomes) and `ceiling` (`[renders]` the
 * true skeleton and pose on the mean surface), headed by `where`.
 */
export function printTables(
  print: (line: string) => void,
  where: string,
  configurations: readonly FitConfiguration[],
  all: RenderOutcome[][],
  ceiling: RenderErrors[],
): void {
  const summaries = all.map(summarise);
  print(`\n${where}; means\n`);
  print(
    '| energy | fitted | failed | PA-MPJPE mm (median) | PA-PVE mm (median) | MPJPE mm | 2D px | detections px | bones mm | perception ms | solve ms | iterations |',
  );
  print('| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |');
  summaries.forEach((s, i) => {
    const m = s.means;
    print(
      `| ${configurations[i].label} | ${s.fitted} | ${s.failed} | ${m.paMpjpe.toFixed(1)} (${s.medians.paMpjpe.toFixed(1)}) | ` +
        `${m.paPve.toFixed(1)} (${s.medians.paPve.toFixed(1)}) | ${m.mpjpe.toFixed(1)} | ${m.keypointPx.toFixed(1)} | ` +
        `${m.detectionPx.toFixed(1)} | ${m.boneMm.toFixed(1)} | ${m.perceptionMs.toFixed(0)} | ${m.solveMs.toFixed(0)} | ${m.iterations.toFixed(1)} |`,
    );
  });
  const c = summarise(
    ceiling.map((errors) => ({
      ok: true,
      errors,
      detectionPx: 0,
      perceptionMs: 0,
      solveMs: 0,
      iterations: 0,
      stages: [],
    })),
  );
  print(
    `| the truth with the mean surface | ${ceiling.length} | 0 | ${c.means.paMpjpe.toFixed(1)} (${c.medians.paMpjpe.toFixed(1)}) | ` +
      `${c.means.paPve.toFixed(1)} (${c.medians.paPve.toFixed(1)}) | ${c.means.mpjpe.toFixed(1)} | ${c.means.keypointPx.toFixed(1)} | — | ${c.means.boneMm.toFixed(1)} | — | — | — |`,
  );
  printParts(
    print,
    configurations.map((c) => c.label),
    all,
    ceiling,
  );
  const failures = (all[0] ?? []).filter((o) => !o.ok);
  if (failures.length) print(`\nfailures: ${failures.map((o) => (o.ok ? '' : o.failure)).join('; ')}`);
}

/** Prints the PA-PVE per body part and with half of each fit swapped for the truth (means, mm). */
function printParts(
  print: (line: string) => void,
  labels: string[],
  all: RenderOutcome[][],
  ceiling: RenderErrors[],
): void {
  print(`\nPA-PVE per body part, mm (means; the whole body's alignment)\n`);
  print(`| energy | ${BODY_PARTS.join(' | ')} | fitted pose, true β^k | true pose, fitted β^k |`);
  print(`| --- | ${BODY_PARTS.map(() => '---').join(' | ')} | --- | --- |`);
  const mean = (values: number[]) => values.reduce((a, b) => a + b, 0) / values.length;
  const row = (label: string, errors: RenderErrors[], swapped: string[]) => {
    const cells = BODY_PARTS.map((p) => mean(errors.map((e) => e.parts?.[p] ?? Number.NaN)).toFixed(1));
    print(`| ${label} | ${cells.join(' | ')} | ${swapped.join(' | ')} |`);
  };
  all.forEach((outcomes, i) => {
    const ok = outcomes.flatMap((o) => (o.ok ? [o] : []));
    const swaps = ok.flatMap((o) => (o.swapped ? [o.swapped] : []));
    row(
      labels[i],
      ok.map((o) => o.errors),
      [mean(swaps.map((w) => w.trueSkeleton)).toFixed(1), mean(swaps.map((w) => w.truePose)).toFixed(1)],
    );
  });
  row('the truth with the mean surface', ceiling, ['—', '—']);
}

/**
 * Prints the tables of a run's JSON (`--json=FILE`, possibly cut short): the renders it has, with the
 * truth rows computed again from `dir`'s renders.
 */
export async function summariseJson(file: string, dir: string, print: (line: string) => void): Promise<void> {
  const run = JSON.parse(readFileSync(file, 'utf8')) as {
    configurations: FitConfiguration[];
    records: { name: string; outcomes: RenderOutcome[] }[];
  };
  if (run.records.length === 0) throw new Error(`${file} has no render yet`);
  const model = await loadFitModel();
  try {
    const parts = vertexParts(model, jointNames());
    const ceiling = run.records.map(({ name }) => {
      const { scene } = readRender(dir, name);
      const p = scene.parameters;
      return errorsOf(model, scene, evaluateBody(model, p), { ...p, surface: [], expression: [] }, parts);
    });
    const all = run.configurations.map((_, i) => run.records.map((r) => r.outcomes[i]));
    const names = run.records.map((r) => r.name);
    printTables(
      print,
      `${names.length} renders (${names[0]} … ${names[names.length - 1]}) in ${join(dir)}, from ${file}`,
      run.configurations,
      all,
      ceiling,
    );
  } finally {
    model.dispose();
  }
}
