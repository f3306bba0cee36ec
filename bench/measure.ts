import { Kinematics } from '../src/kinematics/Kinematics';
import { BodyMeasurer } from '../src/measure/BodyMeasurer';
import { solveLength } from '../src/measure/solveLength';
import { BodyParameters } from '../src/model/BodyParameters';
import { loadModel } from '../src/model/loadModel';
import { type BenchFact, type BenchRow, type BenchSuite, median } from './types';

/**
 * Median wall time [ms] of `call` over `runs` calls, after 300 ms of warm-up; the least of them goes to
 * `least` (the figure the other processes on a shared machine touch least).
 */
function time(least: BenchFact[], label: string, runs: number, call: (i: number) => void): BenchRow {
  let i = 0;
  for (const start = performance.now(); performance.now() - start < 300; ) call(i++);
  const times: number[] = [];
  for (let r = 0; r < runs; r++) {
    const t0 = performance.now();
    call(i++);
    times.push(performance.now() - t0);
  }
  least.push({ label: `least of the ${runs}: ${label}`, value: Math.min(...times), unit: 'ms' });
  return { label, medianMs: median(times), runs };
}

/**
 * The Measurements panel's cost per update on the page's thread (docs/measurements.md, "Cost"): a
 * full measurement after a skeleton edit (skinning at the base and the girths' scans), after a surface
 * edit (the blend shapes too), the scans alone, one length for the solver, and a whole "Set stature".
 */
export async function benchMeasure(): Promise<BenchSuite> {
  const model = await loadModel(new URL('/models/default/model.json', location.href), { graphs: false });
  const measurer = BodyMeasurer.create(await Kinematics.load(), model);
  const names = model.meta.skeletalAttributes.map((a) => a.name);
  const p = new BodyParameters(model.meta);
  const rows: BenchRow[] = [];
  const least: BenchFact[] = [];
  // Each call changes the group it times (a slider's drag), so no call finds the body already measured.
  rows.push(
    time(least, 'measure after a skeleton edit (skin + scans)', 40, (i) => {
      p.setAttributeOffset('length.upperleg.L', (i % 10) * 0.005);
      measurer.measure(p);
    }),
  );
  rows.push(
    time(least, 'measure after a surface edit (blend + skin + scans)', 40, (i) => {
      p.setSurface(0, (i % 10) * 0.2);
      measurer.measure(p);
    }),
  );
  rows.push(time(least, 'girth scans alone (body unchanged)', 40, () => measurer.measure(p)));
  rows.push(
    time(least, 'stature alone after a skeleton edit (the solver’s step)', 100, (i) => {
      p.setAttributeOffset('length.upperleg.L', (i % 10) * 0.005);
      measurer.length('stature', p);
    }),
  );
  rows.push(
    time(least, 'Set stature to 1.60 / 1.90 m (whole solve)', 20, (i) => {
      solveLength(measurer, p, names, 'stature', i % 2 ? 1.6 : 1.9);
    }),
  );
  measurer.dispose();
  return {
    name: 'measure',
    method:
      'BodyMeasurer on the default model in the page (wasm + JS, one thread): median wall time per call after 300 ms of warm-up.',
    rows,
    facts: least,
  };
}
