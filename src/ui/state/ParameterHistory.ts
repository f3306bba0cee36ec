import { type ParameterSnapshot, snapshotsEqual } from '../../model/parameterSnapshot';

/** How many steps back {@link ParameterHistory} keeps by default (each step is ~2 KB of float32s). */
export const HISTORY_LIMIT = 200;

/**
 * Undo and redo over whole-parameter snapshots: one entry per committed step (a slider gesture, a
 * fit, a load), the current one among them. Committing a snapshot equal to the current entry, bit for
 * bit, adds nothing, so commits may be called after every gesture whether or not it changed anything.
 */
export class ParameterHistory {
  private entries: ParameterSnapshot[];
  private at = 0;

  /** A history whose only entry is `initial`, keeping at most `limit` entries (the oldest go first). */
  constructor(
    initial: ParameterSnapshot,
    private readonly limit = HISTORY_LIMIT,
  ) {
    this.entries = [initial];
  }

  /** The entry the body shows. */
  get current(): ParameterSnapshot {
    return this.entries[this.at];
  }

  /** Whether {@link ParameterHistory.undo} has a step to go back to. */
  get canUndo(): boolean {
    return this.at > 0;
  }

  /** Whether {@link ParameterHistory.redo} has an undone step to go forward to. */
  get canRedo(): boolean {
    return this.at < this.entries.length - 1;
  }

  /**
   * Records `snapshot` as a new step after the current one (dropping the steps that were undone), unless
   * it equals the current entry. The history keeps `snapshot` itself: do not change it afterwards.
   * @returns whether a step was added
   */
  commit(snapshot: ParameterSnapshot): boolean {
    if (snapshotsEqual(snapshot, this.current)) return false;
    this.entries.splice(this.at + 1, this.entries.length, snapshot);
    if (this.entries.length > this.limit) this.entries.shift();
    this.at = this.entries.length - 1;
    return true;
  }

  /** Steps back; returns the entry to show, or `null` at the oldest. */
  undo(): ParameterSnapshot | null {
    if (!this.canUndo) return null;
    this.at--;
    return this.current;
  }

  /** Steps forward again; returns the entry to show, or `null` at the newest. */
  redo(): ParameterSnapshot | null {
    if (!this.canRedo) return null;
    this.at++;
    return this.current;
  }
}
