import type { BodyParameters } from '../../model/BodyParameters';
import type { LevelName } from '../../model/lod';
import { applySnapshot, type ParameterSnapshot, snapshotSizes, takeSnapshot } from '../../model/parameterSnapshot';
import { type CameraView, decodeStateToken, encodeStateToken, type SharedState } from '../../model/stateCodec';
import { parseStateJson, type StateModel, toStateJson } from '../../model/stateJson';
import { ParameterHistory } from './ParameterHistory';
import { isTextEntry, readStateHash, writeStateHash } from './stateHash';

/** What the controller keeps the state of: a `Body`, or anything with its parameters and level. */
export interface StateTarget {
  /** The parameters, changed in place. */
  readonly params: BodyParameters;
  /** The level of detail drawn. */
  readonly level: LevelName;
  /** Switches the level of detail. */
  setLevel(level: LevelName): void;
  /** The model, for its name in saved files. */
  readonly model: { readonly meta: { readonly name: string } };
}

/** The viewer's camera, as links and files keep it (`Viewer` is one). */
export interface CameraHost {
  /** Where the camera is, or `null` while the automatic framing placed it (then links leave it out). */
  cameraView(): CameraView | null;
  /** Puts the camera there and keeps it there against the automatic framing until the user's next input. */
  setCameraView(view: CameraView): void;
  /** Calls `listener` when the user's camera move ends and when it has come to rest; returns the unsubscribe. */
  onCameraMoved(listener: () => void): () => void;
}

/** How long after the last edit the address bar is updated, milliseconds. */
export const URL_DELAY_MS = 300;

/** Events that end a gesture on a control (a drag, a key press, a click): each is a history step. */
const GESTURE_ENDS = ['pointerup', 'keyup', 'change', 'click'] as const;

/**
 * The body's state as the page keeps it: undo/redo history (a step per gesture or programmatic change),
 * the share link in the address bar (updated shortly after each edit, without reloading), and JSON
 * save/load. `onReplaced` is called whenever it replaced the parameters itself (undo, redo, a link, a
 * file), so that whatever shows parameter values can show the new ones.
 */
export class BodyStateController {
  /** What went wrong with the last link or file read, for the page to show; `null` when nothing did. */
  error: string | null = null;
  private readonly history: ParameterHistory;
  private readonly model: StateModel;
  private readonly listeners = new Set<() => void>();
  private version = 0;
  private commitTimer: ReturnType<typeof setTimeout> | undefined;
  private urlTimer: ReturnType<typeof setTimeout> | undefined;
  private readonly detach: () => void;
  private disposed = false;

  /**
   * Starts keeping `target`'s state: reads a share link in the page's hash (the body is left as it was
   * where the link is bad, and {@link BodyStateController.error} says why), then listens on `root`'s
   * gestures and shortcuts: Ctrl+Z undoes, Ctrl+Shift+Z and Ctrl+Y redo, except while typing in a text field.
   * With `camera`, links and files also hold the view (once the user or a link placed the camera), a
   * link's or file's camera is shown, and the link is updated when the user's camera move ends and when it comes to rest;
   * undo and redo leave the camera alone.
   */
  constructor(
    private readonly target: StateTarget,
    private readonly onReplaced: () => void,
    root: Document = document,
    private readonly camera: CameraHost | null = null,
  ) {
    this.model = { name: target.model.meta.name, names: target.params.names };
    this.readHash();
    this.history = new ParameterHistory(takeSnapshot(target.params));
    const gesture = () => this.scheduleCommit();
    const edit = () => this.scheduleUrl();
    const key = (e: KeyboardEvent) => this.handleShortcut(e);
    const hash = () => {
      if (this.readHash()) this.commit();
    };
    for (const type of GESTURE_ENDS) root.addEventListener(type, gesture);
    root.addEventListener('input', edit);
    root.addEventListener('keydown', key);
    globalThis.addEventListener('hashchange', hash);
    const stopCamera = camera?.onCameraMoved(() => this.scheduleUrl());
    this.detach = () => {
      stopCamera?.();
      for (const type of GESTURE_ENDS) root.removeEventListener(type, gesture);
      root.removeEventListener('input', edit);
      root.removeEventListener('keydown', key);
      globalThis.removeEventListener('hashchange', hash);
    };
  }

  /** Whether there is a step to undo. */
  get canUndo(): boolean {
    return this.history.canUndo;
  }

  /** Whether there is an undone step to redo. */
  get canRedo(): boolean {
    return this.history.canRedo;
  }

  /** Calls `listener` after every change of history, error or link; returns the unsubscribe. For `useSyncExternalStore`. */
  subscribe = (listener: () => void): (() => void) => {
    this.listeners.add(listener);
    return () => this.listeners.delete(listener);
  };

  /** A number that changes whenever what {@link BodyStateController.subscribe} reports does. */
  getVersion = (): number => this.version;

  /**
   * Records the parameters as they are now as one history step (nothing where they have not changed)
   * and schedules the link's update. Call it after changing the parameters from code (a fit, a preset).
   */
  commit(): void {
    // A disposed controller's body is gone or another controller's: it must not write the link.
    if (this.disposed) return;
    clearTimeout(this.commitTimer);
    if (this.history.commit(takeSnapshot(this.target.params))) this.changed();
    this.scheduleUrl();
  }

  /** Goes one step back, restoring those parameters exactly; does nothing at the oldest step. */
  undo(): void {
    this.commit();
    const s = this.history.undo();
    if (s) this.show(s);
  }

  /** Goes one step forward again; does nothing at the newest step. */
  redo(): void {
    this.commit();
    const s = this.history.redo();
    if (s) this.show(s);
  }

  /** The current state as a body state file (docs/sharing.md). */
  saveJson(): string {
    return toStateJson(this.current(), this.model);
  }

  /**
   * Loads a body state file or a saved fit as one history step. A bad file changes nothing; the error
   * (naming the field) is kept in {@link BodyStateController.error} and returned.
   */
  loadJson(text: string): string | null {
    try {
      this.replace(parseStateJson(text, this.model, this.current()));
      this.commit();
      this.setError(null);
    } catch (error) {
      this.setError(`That file could not be loaded: ${error instanceof Error ? error.message : String(error)}`);
    }
    return this.error;
  }

  /** Clears the error shown. */
  dismissError(): void {
    this.setError(null);
  }

  /** Writes the share link into the address bar now (what the debounce would do) and returns the page's URL. */
  flushUrl(): string {
    clearTimeout(this.urlTimer);
    const state = this.current();
    const rest =
      state.level === 'base' &&
      !state.camera &&
      Object.values(state.parameters).every((a) => a.every((v: number) => Object.is(v, 0)));
    const hash = writeStateHash(globalThis.location.hash, rest ? null : encodeStateToken(state));
    if (hash !== globalThis.location.hash && !(hash === '' && globalThis.location.hash === '#')) {
      const { pathname, search } = globalThis.location;
      globalThis.history.replaceState(globalThis.history.state, '', `${pathname}${search}${hash}`);
    }
    return globalThis.location.href;
  }

  /** Stops listening and drops pending updates (the link is written once more first). */
  dispose(): void {
    if (this.urlTimer !== undefined) this.flushUrl();
    this.disposed = true;
    clearTimeout(this.commitTimer);
    this.detach();
    this.listeners.clear();
  }

  private current(): SharedState {
    const camera = this.camera?.cameraView();
    return { parameters: takeSnapshot(this.target.params), level: this.target.level, ...(camera ? { camera } : {}) };
  }

  /** Reads the page's share link, if any, into the body; returns whether it replaced the parameters. */
  private readHash(): boolean {
    const token = readStateHash(globalThis.location.hash);
    if (token === null) return false;
    try {
      this.replace(decodeStateToken(token, snapshotSizes(this.target.params)));
      this.setError(null);
      return true;
    } catch (error) {
      this.setError(`The link's body could not be shown: ${error instanceof Error ? error.message : String(error)}`);
      return false;
    }
  }

  private replace(state: SharedState): void {
    applySnapshot(this.target.params, state.parameters);
    if (state.level !== this.target.level) this.target.setLevel(state.level);
    if (state.camera) this.camera?.setCameraView(state.camera);
    this.onReplaced();
  }

  private show(snapshot: ParameterSnapshot): void {
    applySnapshot(this.target.params, snapshot);
    this.onReplaced();
    this.changed();
    this.scheduleUrl();
  }

  private handleShortcut(e: KeyboardEvent): void {
    if (!(e.ctrlKey || e.metaKey) || e.altKey || isTextEntry(e.target)) return;
    const key = e.key.toLowerCase();
    if (key === 'z' && !e.shiftKey) this.undo();
    else if ((key === 'z' && e.shiftKey) || (key === 'y' && !e.shiftKey)) this.redo();
    else return;
    e.preventDefault();
  }

  /** After the event's own handlers have run (a Reset button's click changes the parameters in its handler). */
  private scheduleCommit(): void {
    clearTimeout(this.commitTimer);
    this.commitTimer = setTimeout(() => this.commit(), 0);
  }

  private scheduleUrl(): void {
    clearTimeout(this.urlTimer);
    if (this.disposed) return;
    this.urlTimer = setTimeout(() => {
      this.urlTimer = undefined;
      this.flushUrl();
    }, URL_DELAY_MS);
  }

  private setError(error: string | null): void {
    if (error === this.error) return;
    this.error = error;
    this.changed();
  }

  private changed(): void {
    this.version++;
    for (const listener of this.listeners) listener();
  }
}
