/**
 * GPU time of named compute passes from timestamp queries, for benchmarks and profiling. Needs a device
 * created with the `timestamp-query` feature. Use: pass {@link StageTimer.writes} as a pass's
 * `timestampWrites`, call {@link StageTimer.resolve} on the same encoder before `finish()`, submit,
 * then `await` {@link StageTimer.read}.
 */
export class StageTimer {
  /** The device whose queue the passes run on. */
  readonly device: GPUDevice;
  private readonly capacity: number;
  private readonly querySet: GPUQuerySet;
  private readonly resolveBuffer: GPUBuffer;
  private readonly readback: GPUBuffer;
  private labels: string[] = [];
  private span = 0;

  /**
   * @param device a device with `timestamp-query`
   * @param capacity the most passes timed between two reads
   */
  constructor(device: GPUDevice, capacity = 32) {
    if (!device.features.has('timestamp-query')) throw new Error('StageTimer: the device lacks timestamp-query');
    this.device = device;
    this.capacity = capacity;
    this.querySet = device.createQuerySet({ label: 'stage-timer', type: 'timestamp', count: 2 * capacity });
    const bytes = 16 * capacity;
    this.resolveBuffer = device.createBuffer({
      label: 'stage-timer/resolve',
      size: bytes,
      usage: GPUBufferUsage.QUERY_RESOLVE | GPUBufferUsage.COPY_SRC,
    });
    this.readback = device.createBuffer({
      label: 'stage-timer/readback',
      size: bytes,
      usage: GPUBufferUsage.MAP_READ | GPUBufferUsage.COPY_DST,
    });
  }

  /**
   * GPU milliseconds from the first timed pass's start to the last one's end in the round the last
   * {@link StageTimer.read} returned: the whole update, gaps between passes included, so at least the
   * sum of the passes' times where they ran one after another (0 before any round).
   */
  get spanMs(): number {
    return this.span;
  }

  /** Timestamp writes for the next pass, recorded under `label`. */
  writes(label: string): GPUComputePassTimestampWrites {
    if (this.labels.length >= this.capacity) throw new Error(`StageTimer: more than ${this.capacity} passes`);
    const i = this.labels.length;
    this.labels.push(label);
    return { querySet: this.querySet, beginningOfPassWriteIndex: 2 * i, endOfPassWriteIndex: 2 * i + 1 };
  }

  /** Records the copy of the timestamps written so far into the readback buffer. */
  resolve(encoder: GPUCommandEncoder): void {
    const n = 2 * this.labels.length;
    if (n === 0) return;
    encoder.resolveQuerySet(this.querySet, 0, n, this.resolveBuffer, 0);
    encoder.copyBufferToBuffer(this.resolveBuffer, 0, this.readback, 0, n * 8);
  }

  /**
   * Waits for the submitted work and returns each label's GPU milliseconds (summed where a label
   * was timed more than once), then starts a new round.
   */
  async read(): Promise<Map<string, number>> {
    const labels = this.labels;
    this.labels = [];
    const out = new Map<string, number>();
    this.span = 0;
    if (!labels.length) return out;
    await this.readback.mapAsync(GPUMapMode.READ, 0, labels.length * 16);
    const t = new BigUint64Array(this.readback.getMappedRange(0, labels.length * 16));
    labels.forEach((label, i) => {
      const ms = Number(t[2 * i + 1] - t[2 * i]) / 1e6;
      out.set(label, (out.get(label) ?? 0) + ms);
    });
    this.span = Number(t[2 * labels.length - 1] - t[0]) / 1e6;
    this.readback.unmap();
    return out;
  }

  /** Frees the query set and buffers. */
  destroy(): void {
    this.querySet.destroy();
    this.resolveBuffer.destroy();
    this.readback.destroy();
  }
}
