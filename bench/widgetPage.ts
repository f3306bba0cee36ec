/**
 * The page side of the `widget` bench suite (bench/widgetSuite.mjs drives it): `<atlas-body>` widgets on
 * one page, their create/remove cycles, many updates of one, and frame times with 1, 5, 20 on the page.
 */
import type { AtlasBodyElement } from '../src/widget/index';
import { makeRandom } from '../tests/support/syntheticSkin';
import { type WidgetResources, WidgetWorkout } from '../tests/support/widgetWorkout';

/** What bench/widgetSuite.mjs calls through `page.evaluate`. */
export interface WidgetBenchPage {
  /** Starts the shared device and the ledger on it. */
  start(): Promise<void>;
  /** What the device and wasm hold now. */
  snapshot(): Promise<WidgetResources>;
  /** `n` cycles of one widget added, drawn and removed. */
  cycles(n: number): Promise<void>;
  /** Adds widgets until `n` are on the page (each 160×200 CSS px), waiting for their loads. */
  mount(n: number): Promise<void>;
  /** Removes every widget. */
  unmountAll(): Promise<void>;
  /** `n` drawn updates of the first widget (seeded values), continuing the count of earlier calls. */
  updates(n: number): Promise<void>;
  /** `runs` times: ms from a change of the first widget (`one`) or of all to their frame done. */
  timeChanges(which: 'one' | 'all', runs: number): Promise<number[]>;
}

declare global {
  interface Window {
    /** Set once the module has loaded. */
    atlasWidgetBench?: WidgetBenchPage;
  }
}

let workout: WidgetWorkout | null = null;
let widgets: AtlasBodyElement[] = [];
let updatesDone = 0;
const rnd = makeRandom(15);
const need = () => {
  if (!workout) throw new Error('widget bench: start() first');
  return workout;
};

window.atlasWidgetBench = {
  async start() {
    workout = await WidgetWorkout.start();
  },
  snapshot: () => need().snapshot(),
  async cycles(n) {
    for (let c = 0; c < n; c++) await need().unmount(await need().mount(1));
  },
  async mount(n) {
    widgets.push(...(await need().mount(n - widgets.length)));
  },
  async unmountAll() {
    await need().unmount(widgets);
    widgets = [];
  },
  async updates(n) {
    for (let u = 0; u < n; u++) await need().update(widgets[0], updatesDone++, rnd());
  },
  async timeChanges(which, runs) {
    const times: number[] = [];
    for (let r = 0; r < runs; r++) {
      times.push(await need().timeChange(which === 'one' ? widgets.slice(0, 1) : widgets, (r % 2) * 0.5 + 0.25));
    }
    return times;
  },
};
