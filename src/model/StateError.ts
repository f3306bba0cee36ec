/**
 * A saved or shared body state that was rejected: an unknown version, a link cut short or damaged, a
 * JSON field of the wrong kind or length, a value that is not a finite number, another model's state.
 * Whoever reads a state checks all of it before changing anything, so this error means nothing changed.
 */
export class StateError extends Error {
  /** Where the problem is: a JSON field path (`attributes["scale.body"]`) or the part of a link (`surface`). */
  readonly field: string;

  constructor(field: string, problem: string) {
    super(field ? `${field}: ${problem}` : problem);
    this.name = 'StateError';
    this.field = field;
  }
}
