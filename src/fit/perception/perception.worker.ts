/**
 * The perception Worker: onnxruntime-web's wasm EP (SIMD; threads where the page is
 * cross-origin isolated, as `loadOrt` decides) running {@link PosePipeline}, {@link HandPipeline},
 * {@link FacePipeline} and {@link SelfieSegmenter} off the page's main thread. Every file comes from the page's own origin. Start it with {@link PerceptionClient}.
 */
import { loadOrt, type Ort } from '../../kinematics/loadOrt';
import { FacePipeline } from './FacePipeline';
import { HandPipeline } from './HandPipeline';
import { PerceptionError } from './PerceptionError';
import { PerceptionService } from './PerceptionService';
import { PosePipeline } from './PosePipeline';
import type { PerceptionConfig, PerceptionRequest, PerceptionResponse } from './protocol';
import { SelfieSegmenter } from './SelfieSegmenter';
import type { RgbaImage } from './types';

interface WorkerScope {
  location: { origin: string };
  postMessage(message: PerceptionResponse, transfer: Transferable[]): void;
  onmessage: ((event: MessageEvent<PerceptionRequest>) => void) | null;
}

const scope = globalThis as unknown as WorkerScope;
let config: PerceptionConfig | null = null;

async function fetchModel(file: string): Promise<Uint8Array> {
  if (!config) throw new Error('the Worker was not configured');
  const url = new URL(file, config.modelsBase);
  if (url.origin !== scope.location.origin) throw new Error(`${url.href} is not on this page's origin`);
  const response = await fetch(url);
  if (!response.ok) throw new Error(`${url.href}: HTTP ${response.status} ${response.statusText}`);
  return new Uint8Array(await response.arrayBuffer());
}

function readBitmap(bitmap: ImageBitmap): RgbaImage {
  if (bitmap.width === 0 || bitmap.height === 0) {
    throw new PerceptionError('bad-image', `image of ${bitmap.width}×${bitmap.height} pixels is empty`);
  }
  const canvas = new OffscreenCanvas(bitmap.width, bitmap.height);
  const context = canvas.getContext('2d');
  if (!context) throw new PerceptionError('bad-image', 'no 2D context to read the image with');
  context.drawImage(bitmap, 0, 0);
  return context.getImageData(0, 0, bitmap.width, bitmap.height);
}

let ort: Promise<Ort> | null = null;

/** onnxruntime-web's wasm build, loaded once for all three pipelines. */
function runtime(): Promise<Ort> {
  if (!ort) {
    const base = config?.ortBase ? new URL(config.ortBase) : undefined;
    ort = loadOrt('wasm', base ? { base } : {});
    ort.catch(() => {
      ort = null;
    });
  }
  return ort;
}

const service = new PerceptionService((message, transfer) => scope.postMessage(message, transfer), {
  createPosePipeline: async () => PosePipeline.create(await runtime(), fetchModel),
  createHandPipeline: async () => HandPipeline.create(await runtime(), fetchModel),
  createFacePipeline: async () => FacePipeline.create(await runtime(), fetchModel),
  createSelfieSegmenter: async () => SelfieSegmenter.create(await runtime(), fetchModel),
  readBitmap,
});

scope.onmessage = (event) => {
  const request = event.data;
  if (request.type === 'configure') config = request.config;
  else service.handle(request);
};
