import type { InferenceSession, Tensor } from 'onnxruntime-web';
import type { Ort } from '../../kinematics/loadOrt';
import { type ModelSpec, shapeOf } from './modelSpecs';
import { PerceptionError } from './PerceptionError';

/** Options of {@link PerceptionModel.create}. */
export interface PerceptionModelOptions {
  /** onnxruntime-web execution providers, in order of preference (default: `['wasm']`). */
  executionProviders?: InferenceSession.ExecutionProviderConfig[];
}

type TensorMetadata = InferenceSession.ValueMetadata & { isTensor: true };

function describe(shape: readonly (number | string)[]): string {
  return `[${shape.join(',')}]`;
}

function matches(shape: readonly (number | string)[], want: readonly number[]): boolean {
  return shape.length === want.length && shape.every((d, i) => typeof d === 'string' || d === want[i]);
}

/**
 * One perception network in an onnxruntime-web session, its input and outputs checked against a
 * {@link ModelSpec} when it loads: the input by shape, each output found by its shape (outputs that
 * share a shape in the file's order).
 */
export class PerceptionModel<Role extends string = string> {
  /** The spec it was checked against. */
  readonly spec: ModelSpec<Role>;
  private readonly ort: Ort;
  private readonly session: InferenceSession;
  private readonly inputName: string;
  private readonly outputNames: Record<Role, string>;

  private constructor(
    ort: Ort,
    session: InferenceSession,
    spec: ModelSpec<Role>,
    input: string,
    outputs: Record<Role, string>,
  ) {
    this.ort = ort;
    this.session = session;
    this.spec = spec;
    this.inputName = input;
    this.outputNames = outputs;
  }

  /**
   * Loads a model's bytes into a session and checks it against `spec`.
   * @throws PerceptionError `model-corrupt` when onnxruntime-web cannot load the bytes,
   *   `model-mismatch` when the input or an output is not of the spec's shape
   */
  static async create<Role extends string>(
    ort: Ort,
    bytes: Uint8Array,
    spec: ModelSpec<Role>,
    options: PerceptionModelOptions = {},
  ): Promise<PerceptionModel<Role>> {
    let session: InferenceSession;
    try {
      session = await ort.InferenceSession.create(bytes, {
        executionProviders: options.executionProviders ?? ['wasm'],
      });
    } catch (e) {
      throw new PerceptionError(
        'model-corrupt',
        `${spec.file} (${bytes.length} bytes) is not a model onnxruntime-web can load: ${(e as Error).message}`,
      );
    }
    try {
      const { input, outputs } = PerceptionModel.bind(session, spec);
      return new PerceptionModel(ort, session, spec, input, outputs);
    } catch (e) {
      await session.release();
      throw e;
    }
  }

  private static bind<Role extends string>(
    session: InferenceSession,
    spec: ModelSpec<Role>,
  ): { input: string; outputs: Record<Role, string> } {
    const tensors = (list: readonly InferenceSession.ValueMetadata[]): TensorMetadata[] =>
      list.filter((m): m is TensorMetadata => m.isTensor);
    const inputs = tensors(session.inputMetadata);
    if (inputs.length !== 1 || inputs[0].type !== 'float32' || !matches(inputs[0].shape, spec.input)) {
      const got = inputs.map((m) => `${m.name} ${m.type} ${describe(m.shape)}`).join(', ');
      throw new PerceptionError(
        'model-mismatch',
        `${spec.file}: expected one float32 input ${describe(spec.input)} (NHWC), found ${got || 'none'}`,
      );
    }
    const available = tensors(session.outputMetadata).filter((m) => m.type === 'float32');
    const outputs = {} as Record<Role, string>;
    const roles = Object.keys(spec.outputs) as Role[];
    for (const role of roles) {
      const want = shapeOf(spec.outputs[role]);
      const wanted = spec.outputs[role];
      const nth = 'nth' in wanted ? wanted.nth : 0;
      const sharing = roles.filter((r) => describe(shapeOf(spec.outputs[r])) === describe(want)).length;
      const found = available.filter((m) => matches(m.shape, want));
      if (found.length !== sharing) {
        const got = available.map((m) => `${m.name} ${describe(m.shape)}`).join(', ');
        throw new PerceptionError(
          'model-mismatch',
          `${spec.file}: expected ${sharing} float32 output(s) ${describe(want)} (${role}), found ${found.length} among ${got || 'none'}`,
        );
      }
      outputs[role] = found[nth].name;
    }
    return { input: inputs[0].name, outputs };
  }

  /**
   * Runs the network on one input.
   * @param input `[1,H,W,3]` NHWC row-major as the spec's input
   * @returns each output by role, flat row-major in the spec's shape
   */
  async run(input: Float32Array): Promise<Record<Role, Float32Array>> {
    const [, h, w] = this.spec.input;
    if (input.length !== h * w * 3) {
      throw new Error(`${this.spec.file}: input needs ${h * w * 3} floats, got ${input.length}`);
    }
    const feeds: Record<string, Tensor> = {
      [this.inputName]: new this.ort.Tensor('float32', input, [...this.spec.input]),
    };
    const results = await this.session.run(feeds);
    const out = {} as Record<Role, Float32Array>;
    for (const role of Object.keys(this.outputNames) as Role[]) {
      const t = results[this.outputNames[role]];
      out[role] = t.data as Float32Array;
    }
    return out;
  }

  /** Releases the session. */
  async dispose(): Promise<void> {
    await this.session.release();
  }
}
