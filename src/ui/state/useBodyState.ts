import { useEffect, useRef, useState } from 'react';
import { BodyStateController, type StateTarget } from './BodyStateController';

/**
 * The {@link BodyStateController} of `target` (the whole body, once it is shown), made when it appears
 * and disposed when it goes: it reads the share link in the page's hash once, at that moment. `onReplaced`
 * is called whenever the controller replaced the parameters (undo, redo, a link, a file); its latest
 * value is used, so it need not be stable.
 */
export function useBodyState(target: StateTarget | null, onReplaced: () => void): BodyStateController | null {
  const [controller, setController] = useState<BodyStateController | null>(null);
  const replaced = useRef(onReplaced);
  replaced.current = onReplaced;
  useEffect(() => {
    if (!target) return;
    const made = new BodyStateController(target, () => replaced.current());
    setController(made);
    return () => {
      made.dispose();
      setController(null);
    };
  }, [target]);
  return controller;
}
