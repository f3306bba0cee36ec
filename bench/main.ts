import { requestGpuDevice } from '../src/gpu/requestGpuDevice';
import { benchBody } from './body';
import { benchBodyEdits } from './bodyEdits';
import { benchBodyStages } from './bodyStages';
import { benchCorrectiveMlp } from './correctiveMlp';
import { benchFit } from './fitSuite';
import { benchKinematics } from './kinematics';
import { benchLoad } from './load';
import { benchMeasure } from './measure';
import { benchSkinning } from './skinning';
import type { BenchPageResult } from './types';

declare global {
  interface Window {
    /** Set when the page has finished: its results, or why it failed. */
    atlasBench?: { ok: true; result: BenchPageResult } | { ok: false; error: string };
  }
}

const log = document.getElementById('log');

async function run(): Promise<BenchPageResult> {
  const got = await requestGpuDevice(navigator.gpu, {
    optionalFeatures: ['timestamp-query'],
    limits: { maxStorageBufferBindingSize: 1 << 30, maxBufferSize: 1 << 30 },
  });
  if (!got.ok) throw new Error(got.message);
  const info = got.adapterInfo;
  // ?suites=skinning,body runs a subset; ?frames=N sets the frames per body measurement.
  const params = new URLSearchParams(location.search);
  const wanted = params.get('suites')?.split(',');
  const frames = Number(params.get('frames') ?? 10);
  const all: Record<string, () => Promise<BenchPageResult['suites'][number]>> = {
    skinning: () => benchSkinning(got.device),
    kinematics: () => benchKinematics(),
    body: () => benchBody(got.device, frames),
    'body-stages': () => benchBodyStages(got.device, frames),
    'body-edits': () => benchBodyEdits(got.device, frames),
    'correctives-mlp': () => benchCorrectiveMlp(got.device),
    load: () => benchLoad(got.device),
    fit: () => benchFit(),
    measure: () => benchMeasure(),
  };
  const suites = [];
  for (const [name, run] of Object.entries(all)) if (!wanted || wanted.includes(name)) suites.push(await run());
  return {
    adapter: {
      vendor: info.vendor,
      architecture: info.architecture,
      device: info.device,
      description: info.description,
    },
    suites,
  };
}

run().then(
  (result) => {
    window.atlasBench = { ok: true, result };
    if (log) log.textContent = JSON.stringify(result, null, 2);
  },
  (error: unknown) => {
    window.atlasBench = { ok: false, error: String(error) };
    if (log) log.textContent = String(error);
  },
);
