import type { Kinematics } from '../../kinematics/Kinematics';
import type { AtlasModel } from '../../model/AtlasModel';
import { BodyKeypointModel } from './BodyKeypointModel';
import { FitCamera } from './FitCamera';
import { type BodyFitInput, type BodyFitOptions, type BodyFitResult, type FitProgress, fitBody } from './fitBody';

/** What a page posts to the fit worker. */
export type FitWorkerRequest =
  | { type: 'init'; modelUrl: string }
  | {
      type: 'fit';
      id: number;
      input: BodyFitInput;
      options?: Pick<BodyFitOptions, 'weights' | 'minVisibility' | 'maxIterations'>;
      /**
       * `[468,2]` row-major MediaPipe Face Mesh landmarks, pixels: mapped onto the model's `face` keypoints
       * by its `faceMeshIndices` (the others get weight 0) when `input.face` is absent.
       */
      faceMesh?: number[];
    }
  | { type: 'cancel'; id: number };

/** What the fit worker posts back. */
export type FitWorkerReply =
  | { type: 'ready' }
  | { type: 'progress'; id: number; progress: FitProgress }
  | { type: 'result'; id: number; result: BodyFitResult; mesh: FittedMesh }
  | { type: 'error'; id: number | null; message: string; cancelled: boolean };

/**
 * The fitted body's base mesh and where the fitted camera sees it, for drawing it over the photo: vertex `v`
 * of the model's base mesh (`mesh.faces` indexes it).
 */
export interface FittedMesh {
  /** `[V,3]` row-major, metres, the camera's frame (x right, y up, looking down −z): the fitted body as posed. */
  positions: Float32Array;
  /** `[V,2]` row-major, pixels of the photo (origin top-left, v down): `positions` through the fitted camera. */
  pixels: Float32Array;
}

/** The fitted parameters' base mesh through the fitted camera (the evaluator is left at those parameters). */
export function projectFittedMesh(model: BodyKeypointModel, result: BodyFitResult): FittedMesh {
  const evaluator = model.evaluator;
  evaluator.setParams(result.parameters);
  evaluator.evaluate();
  const positions = Float32Array.from(evaluator.positions);
  const { width, height, focalPx, focalSource } = result.camera;
  const uv = new Float64Array((2 * positions.length) / 3);
  new FitCamera(width, height, focalPx, focalSource).project(positions, uv);
  return { positions, pixels: Float32Array.from(uv) };
}

/** Loads the kinematics module and a model (with its graphs) from a URL. */
export type FitModelLoader = (modelUrl: string) => Promise<{ kinematics: Kinematics; model: AtlasModel }>;

/**
 * The fit worker's message handling, apart from the Worker global so that Node tests drive it: `init`
 * loads the model once, `fit` runs {@link fitBody} (yielding to the event loop before every
 * iteration, so that a `cancel` for its id arrives and aborts it within one iteration), every fit
 * answers with `result` or `error`.
 */
export class FitWorkerHost {
  private model: BodyKeypointModel | null = null;
  private faceMap: { names: string[]; indices: Record<string, number> } | null = null;
  private readonly running = new Map<number, AbortController>();

  /**
   * @param post sends a reply to the page
   * @param load how `init` loads the model
   */
  constructor(
    private readonly post: (reply: FitWorkerReply) => void,
    private readonly load: FitModelLoader,
  ) {}

  /** Handles one request; resolves when it is answered. */
  async handle(request: FitWorkerRequest): Promise<void> {
    if (request.type === 'cancel') {
      this.running.get(request.id)?.abort(new Error(`fit ${request.id} cancelled`));
      return;
    }
    if (request.type === 'init') {
      try {
        const { kinematics, model } = await this.load(request.modelUrl);
        this.model?.dispose();
        this.model = BodyKeypointModel.create(kinematics, model);
        const face = model.meta.keypoints.face;
        this.faceMap = face ? { names: face.names, indices: model.meta.faceMeshIndices } : null;
        this.post({ type: 'ready' });
      } catch (e) {
        this.post({ type: 'error', id: null, message: e instanceof Error ? e.message : String(e), cancelled: false });
      }
      return;
    }
    const { id } = request;
    const controller = new AbortController();
    this.running.set(id, controller);
    try {
      if (!this.model) throw new Error('fit worker: send init with the model URL before fit');
      const input =
        request.faceMesh && !request.input.face && this.faceMap
          ? { ...request.input, face: faceKeypoints(request.faceMesh, this.faceMap) }
          : request.input;
      const result = await fitBody(this.model, input, {
        ...request.options,
        signal: controller.signal,
        onProgress: (progress) => this.post({ type: 'progress', id, progress }),
        yieldControl: () => new Promise((resolve) => setTimeout(resolve, 0)),
      });
      this.post({ type: 'result', id, result, mesh: projectFittedMesh(this.model, result) });
    } catch (e) {
      const message = e instanceof Error ? e.message : String(e);
      this.post({ type: 'error', id, message, cancelled: controller.signal.aborted });
    } finally {
      this.running.delete(id);
    }
  }
}

/**
 * The model's `face` keypoints `[N,2]` (pixels) from MediaPipe's 468 face mesh landmarks `mesh` `[468,2]`:
 * a keypoint with a face mesh index takes that landmark with visibility 1, the others (brows, ears,
 * pupils: no landmark of the mesh is the same point) visibility 0.
 */
export function faceKeypoints(
  mesh: ArrayLike<number>,
  map: { names: string[]; indices: Record<string, number> },
): { keypoints: number[]; visibility: number[] } {
  if (mesh.length !== 936) throw new Error(`fit worker: faceMesh has ${mesh.length} values, expected 468×2`);
  const keypoints: number[] = [];
  const visibility: number[] = [];
  for (const name of map.names) {
    const i = map.indices[name];
    keypoints.push(i === undefined ? 0 : mesh[2 * i], i === undefined ? 0 : mesh[2 * i + 1]);
    visibility.push(i === undefined ? 0 : 1);
  }
  return { keypoints, visibility };
}
