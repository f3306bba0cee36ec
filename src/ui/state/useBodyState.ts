import { useEffect, useRef, useState } from 'react';
import { BodyStateController, type CameraHost, type StateTarget } from './BodyStateController';

/**
 * The {@link BodyStateController} of `target` (the whole body, once it is shown), made when it appears
 * and disposed when it goes: it reads the share link in the page's hash once, at that moment. `onReplaced`
 * is called whenever the controller replaced the parameters (undo, redo, a link, a file); its latest
 * value is used, so it need not be stable. With `camera` (the viewer), links and files hold the view too.
 */
export function useBodyState(
  target: StateTarget | null,
  onReplaced: () => void,
  camera: CameraHost | null = null,
): BodyStateController | null {
  const [controller, setController] = useState<BodyStateController | null>(null);
  const replaced = useRef(onReplaced);
  replaced.current = onReplaced;
  useEffect(() => {
    if (!target) return;
    const made = new BodyStateController(target, () => replaced.current(), document, camera);
    setController(made);
    return () => {
      made.dispose();
      setController(null);
    };
  }, [target, camera]);
  return controller;
}
