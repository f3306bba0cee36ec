import { useEffect, useState } from 'react';
import type { Viewer } from '../Viewer';
import { FrameRate } from './FrameRate';

/** Props of {@link FpsReadout}. */
export interface FpsReadoutProps {
  /** The viewer whose frames are counted. */
  viewer: Viewer;
}

/**
 * Frames drawn in the last second and the mean CPU time of their draws. The viewer draws on demand,
 * so an idle view reads 0 fps: nothing is drawn.
 */
export function FpsReadout({ viewer }: FpsReadoutProps) {
  const [text, setText] = useState('0 fps (idle)');
  useEffect(() => {
    const rate = new FrameRate();
    const show = () => {
      const { fps, drawMs } = rate.read(performance.now());
      setText(fps === 0 ? '0 fps (idle)' : `${fps} fps · ${drawMs.toFixed(1)} ms a draw`);
    };
    const stop = viewer.onFrame((stats) => rate.add(stats.lastFrameAt, stats.lastDrawMs));
    // Once a second, so that the readout falls to 0 when drawing stops; a text update, not a frame.
    const timer = setInterval(show, 1000);
    return () => {
      stop();
      clearInterval(timer);
    };
  }, [viewer]);
  return (
    <output className="viewport-fps" data-testid="fps-readout">
      {text}
    </output>
  );
}
