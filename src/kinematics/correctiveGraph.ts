import type { InferenceSession } from 'onnxruntime-web';
import type { Ort } from './loadOrt';

/** Input of `pose_correctives.onnx`: `[N,J,6]` f32 pose features, the rig's `poseFeatures` for N = 1. */
export const CORRECTIVE_GRAPH_INPUT = 'poseFeatures';
/** Output of `pose_correctives.onnx`: `[N,G,C]` f32 MLP outputs h, group-major (docs/model-format.md). */
export const CORRECTIVE_GRAPH_OUTPUT = 'h';

/** The sizes the corrective graph must have to stand in for the crate's `CorrectiveMlp`. */
export interface CorrectiveGraphSizes {
  /** Joints J of the rig whose features feed it. */
  jointCount: number;
  /** Groups G. */
  groupCount: number;
  /** Output width C. */
  outputWidth: number;
}

/**
 * An onnxruntime-web session of the model's corrective MLP graph, checked to take `poseFeatures`
 * `[N,J,6]` and give `h` `[N,G,C]` with the model's sizes (a symbolic N, or 1).
 * @throws Error naming what disagrees; the session is released first
 */
export async function createCorrectiveSession(
  ort: Ort,
  graph: ArrayBuffer | Uint8Array,
  sizes: CorrectiveGraphSizes,
  options: InferenceSession.SessionOptions,
): Promise<InferenceSession> {
  const bytes = graph instanceof Uint8Array ? graph : new Uint8Array(graph);
  const session = await ort.InferenceSession.create(bytes, { graphOptimizationLevel: 'all', ...options });
  const { jointCount: J, groupCount: G, outputWidth: C } = sizes;
  const input = session.inputMetadata.find((m) => m.name === CORRECTIVE_GRAPH_INPUT);
  const output = session.outputMetadata.find((m) => m.name === CORRECTIVE_GRAPH_OUTPUT);
  const fits = (m: InferenceSession.ValueMetadata | undefined, tail: number[]) =>
    m?.isTensor === true &&
    m.type === 'float32' &&
    m.shape.length === tail.length + 1 &&
    (typeof m.shape[0] === 'string' || m.shape[0] === 1) &&
    tail.every((d, i) => m.shape[i + 1] === d);
  if (!fits(input, [J, 6]) || !fits(output, [G, C])) {
    await session.release();
    const shape = (m: InferenceSession.ValueMetadata | undefined) => (m?.isTensor ? `[${m.shape.join(',')}]` : 'none');
    throw new Error(
      `corrective graph: expected ${CORRECTIVE_GRAPH_INPUT} [N,${J},6] → ${CORRECTIVE_GRAPH_OUTPUT} [N,${G},${C}] ` +
        `float32, got ${shape(input)} → ${shape(output)}`,
    );
  }
  return session;
}
