/** One measured configuration of a benchmark suite. */
export interface BenchRow {
  /** What was measured, e.g. `WGSL LBS, 8 influences`. */
  label: string;
  /** Vertex count, where it applies. */
  vertices?: number;
  /**
   * Median wall time per evaluation (submit to GPU done, or one CPU call), ms. Absent where the row has
   * no wall time of its own, e.g. one stage among several in a single submit (its GPU time is then in
   * {@link gpuMedianMs} alone).
   */
  medianMs?: number;
  /** Median GPU time from timestamp queries, ms, where the adapter has `timestamp-query`. */
  gpuMedianMs?: number;
  /** Repetitions behind the medians. */
  runs: number;
}

/** A derived or non-timing figure of a suite: a ratio, a memory size, an accuracy. */
export interface BenchFact {
  /** What it is. */
  label: string;
  /** The figure. */
  value: number;
  /** Its unit (`×`, `MiB`, `m`, …). */
  unit: string;
  /** The goal it is held to, in words, where there is one. */
  goal?: string;
}

/** A suite's results. */
export interface BenchSuite {
  /** Suite name. */
  name: string;
  /** How the figures were taken, in one sentence. */
  method: string;
  /** Measured rows. */
  rows: BenchRow[];
  /** Derived figures (ratios, memory, accuracy), where the suite has them. */
  facts?: BenchFact[];
}

/** What the bench page hands to `bench/run.mjs`. */
export interface BenchPageResult {
  /** WebGPU adapter description. */
  adapter: { vendor: string; architecture: string; device: string; description: string };
  /** Every suite run. */
  suites: BenchSuite[];
}

/** Median of a non-empty list. */
export function median(values: number[]): number {
  const s = [...values].sort((a, b) => a - b);
  const m = s.length >> 1;
  return s.length % 2 ? s[m] : (s[m - 1] + s[m]) / 2;
}
