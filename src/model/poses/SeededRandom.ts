/**
 * A small seeded random number generator (mulberry32, 32-bit state) with standard normal draws
 * (Box–Muller): the same seed gives the same sequence on every machine, so that a randomised body can
 * be tested and reproduced. Not for cryptography.
 */
export class SeededRandom {
  private state: number;
  private spare: number | null = null;

  /** @param seed any number; its low 32 bits are the state (default: from `Math.random`) */
  constructor(seed: number = Math.floor(Math.random() * 2 ** 32)) {
    this.state = seed >>> 0;
  }

  /** A uniform draw in [0, 1). */
  uniform(): number {
    this.state = (this.state + 0x6d2b79f5) >>> 0;
    let t = this.state;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  }

  /** A standard normal draw, N(0, 1). */
  normal(): number {
    if (this.spare !== null) {
      const s = this.spare;
      this.spare = null;
      return s;
    }
    // 1 − u keeps the logarithm's argument in (0, 1].
    const r = Math.sqrt(-2 * Math.log(1 - this.uniform()));
    const a = 2 * Math.PI * this.uniform();
    this.spare = r * Math.sin(a);
    return r * Math.cos(a);
  }

  /** `[n]` standard normal draws, each clipped to ±`bound`. */
  clippedNormals(n: number, bound: number): Float64Array {
    const out = new Float64Array(n);
    for (let i = 0; i < n; i++) out[i] = Math.max(-bound, Math.min(bound, this.normal()));
    return out;
  }
}
