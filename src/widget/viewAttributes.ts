import type { LevelName } from '../model/lod';
import { type CameraOrbit, DEFAULT_ORBIT, parseCameraOrbit } from './cameraOrbit';
import type { WidgetView } from './WidgetView';

/** Attributes `<atlas-body>` follows (docs/embedding.md, "Attributes"). */
export const OBSERVED_ATTRIBUTES = [
  'src',
  'params',
  'pose',
  'clip',
  'level',
  'controls',
  'auto-rotate',
  'camera-orbit',
  'loading',
  'poster',
  'background',
] as const;

const LEVELS: readonly LevelName[] = ['base', 'high', 'ultra'];

/**
 * The `level` attribute's level; `base` where it is absent.
 * @param problem called with what is wrong where the value is no level (then `base`)
 */
export function readLevel(host: Element, problem: (text: string, error: unknown) => void): LevelName {
  const level = host.getAttribute('level') ?? 'base';
  if ((LEVELS as readonly string[]).includes(level)) return level as LevelName;
  problem(`level "${level}" is not one of ${LEVELS.join(', ')}; showing base`, new Error(level));
  return 'base';
}

/**
 * Applies the view attributes of `host` to `view`: `level`, `controls`, `auto-rotate`, `background` and
 * `camera-orbit` (the framed default where it cannot be read).
 * @param problem called with what is wrong with a value (the rest still apply)
 */
export function applyViewAttributes(
  host: Element,
  view: WidgetView,
  problem: (text: string, error: unknown) => void,
): void {
  const level = readLevel(host, problem);
  if (view.body.level !== level) view.body.setLevel(level);
  view.controls.enabled = host.hasAttribute('controls');
  view.controls.autoRotate = host.hasAttribute('auto-rotate');
  view.setBackground(host.getAttribute('background'));
  let orbit: CameraOrbit = DEFAULT_ORBIT;
  const attr = host.getAttribute('camera-orbit');
  if (attr) {
    try {
      orbit = parseCameraOrbit(attr);
    } catch (error) {
      problem(error instanceof Error ? error.message : String(error), error);
    }
  }
  view.setOrbit(orbit);
}
