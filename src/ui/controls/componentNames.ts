/**
 * Joins two feature words into one name: `thigh length` and `upper-arm length` with `&` give
 * `thigh & upper-arm length` (a shared last word is said once).
 */
export function joinNames(a: string, b: string, conjunction: '&' | 'vs'): string {
  const aWords = a.split(' ');
  const bWords = b.split(' ');
  const last = aWords[aWords.length - 1];
  if (aWords.length > 1 && bWords.length > 1 && bWords[bWords.length - 1] === last) {
    return `${aWords.slice(0, -1).join(' ')} ${conjunction} ${bWords.slice(0, -1).join(' ')} ${last}`;
  }
  return `${a} ${conjunction} ${b}`;
}

/** Makes names unique in order: the second `belly` becomes `belly (2)`, the third `belly (3)`. */
export function numberRepeats(names: readonly string[]): string[] {
  const seen = new Map<string, number>();
  return names.map((name) => {
    const n = (seen.get(name) ?? 0) + 1;
    seen.set(name, n);
    return n === 1 ? name : `${name} (${n})`;
  });
}

/** One part of a component's effect: its name, its share of the whole and its signed direction. */
export interface Part {
  /** A feature or region, e.g. `thigh length`, `belly`. */
  name: string;
  /** Its weight: a share of squared displacement, or one relative to the body's mean. */
  weight: number;
  /** Which way it moves: positive grows, negative shrinks, near zero mixed. */
  sign: number;
}

/**
 * A name from a component's parts, heaviest first: the heaviest alone, or with the second where that
 * weighs at least `pairRatio` of it — `A & B` when both move the same way, `A vs B` when they move
 * clearly opposite ways (one grows where the other shrinks).
 */
export function nameFromParts(parts: readonly Part[], pairRatio: number): string {
  const sorted = [...parts].sort((a, b) => b.weight - a.weight);
  const [first, second] = sorted;
  if (!first || !(first.weight > 0)) return 'no effect';
  if (!second || second.weight < pairRatio * first.weight) return first.name;
  const opposite = first.sign * second.sign < 0 && Math.abs(first.sign) >= 0.5 && Math.abs(second.sign) >= 0.5;
  return joinNames(first.name, second.name, opposite ? 'vs' : '&');
}
