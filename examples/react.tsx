import { useEffect, useRef, useState } from 'react';
import { createRoot } from 'react-dom/client';
import type { AtlasBodyElement } from '../src/widget/index';
import '../src/widget/index';

declare module 'react' {
  namespace JSX {
    interface IntrinsicElements {
      'atlas-body': React.DetailedHTMLProps<React.HTMLAttributes<AtlasBodyElement>, AtlasBodyElement> & {
        controls?: boolean;
        'camera-orbit'?: string;
        params?: string;
      };
    }
  }
}

/** One widget whose jaw a React slider opens: parameters go in by `setParameters`, events come out. */
function JawDemo() {
  const ref = useRef<AtlasBodyElement>(null);
  const [jaw, setJaw] = useState(0);
  const [loaded, setLoaded] = useState(false);
  useEffect(() => {
    const el = ref.current;
    if (!el) return;
    const onLoad = () => setLoaded(true);
    el.addEventListener('load', onLoad);
    return () => el.removeEventListener('load', onLoad);
  }, []);
  useEffect(() => {
    const el = ref.current;
    if (!el || !loaded) return;
    const names = el.parameterNames?.expression ?? [];
    el.setParameters({ expression: names.map((name) => (name === 'jawOpen' ? jaw : 0)) });
  }, [jaw, loaded]);
  return (
    <section>
      <atlas-body ref={ref} controls camera-orbit="15deg 85deg" />
      <label>
        jaw open{' '}
        <input type="range" min={0} max={1} step={0.01} value={jaw} onChange={(e) => setJaw(Number(e.target.value))} />
      </label>
    </section>
  );
}

const root = document.getElementById('root');
if (!root) throw new Error('react.html has no #root');
createRoot(root).render(<JawDemo />);
