import { useState } from 'react';
import type { LevelName } from '../model/lod';
import type { Body } from '../scene/Body';
import { ParameterSlider } from './ParameterSlider';

/** Props of {@link Customizer}. */
export interface CustomizerProps {
  /** The body the sliders drive. */
  body: Body;
  /** Skeletal attribute metadata, in the model's order. */
  attributes: readonly { name: string; kind: 'scale' | 'boneLength'; min: number; max: number }[];
  /** Called after the body switched to another level of detail. */
  onLevelChange?: (level: LevelName) => void;
}

const PCA_RANGE = 3;

/**
 * The avatar customizer: a slider for every parameter of the body — skeleton PCA components, each of
 * the 76 skeletal attributes, surface components, expressions — plus the level of detail and the
 * skeleton overlay (the pose has its own panel, `pose/PosePanel.tsx`). Moves take effect on the next frame.
 */
export function Customizer({ body, attributes, onLevelChange }: CustomizerProps) {
  const [generation, setGeneration] = useState(0);
  const [level, setLevel] = useState<LevelName>(body.level);
  const [skeleton, setSkeleton] = useState(body.skeleton.visible);
  const [error, setError] = useState<string | null>(null);
  const p = body.params;
  const n = p.names;
  return (
    <aside className="customizer" data-testid="customizer" key={generation}>
      <section className="customizer-view">
        <label>
          Detail{' '}
          <select
            value={level}
            aria-label="level of detail"
            onChange={(e) => {
              const next = e.target.value as LevelName;
              try {
                body.setLevel(next);
                setLevel(next);
                setError(null);
                onLevelChange?.(next);
              } catch (err) {
                setError(`Could not switch to ${next}: ${err instanceof Error ? err.message : String(err)}`);
              }
            }}
          >
            <option value="base">base</option>
            <option value="high">high (4× the faces)</option>
            <option value="ultra">ultra (16× the faces)</option>
          </select>
        </label>
        <label>
          <input
            type="checkbox"
            checked={skeleton}
            onChange={(e) => {
              body.showSkeleton(e.target.checked);
              setSkeleton(e.target.checked);
            }}
          />{' '}
          skeleton
        </label>
        <button
          type="button"
          onClick={() => {
            p.reset();
            setGeneration((g) => g + 1);
          }}
        >
          Reset
        </button>
      </section>
      {error && (
        <p className="customizer-error" role="alert">
          {error}
        </p>
      )}
      <details open>
        <summary>Skeleton components ({n.skeleton.length})</summary>
        {n.skeleton.map((name, i) => (
          <ParameterSlider
            key={name}
            label={`component ${i + 1}`}
            min={-PCA_RANGE}
            max={PCA_RANGE}
            initial={p.skeleton[i]}
            onChange={(v) => p.setSkeleton(i, v)}
          />
        ))}
      </details>
      <details>
        <summary>Skeletal attributes ({attributes.length})</summary>
        {attributes.map((a, i) => (
          <ParameterSlider
            key={a.name}
            label={a.name}
            min={a.min}
            max={a.max}
            units={a.kind === 'scale' ? 'log2' : 'm'}
            initial={p.attributeOffsets[i]}
            onChange={(v) => p.setAttributeOffset(i, v)}
          />
        ))}
      </details>
      <details>
        <summary>Surface components ({n.surface.length})</summary>
        {n.surface.map((name, i) => (
          <ParameterSlider
            key={name}
            label={`component ${i + 1}`}
            min={-PCA_RANGE}
            max={PCA_RANGE}
            initial={p.surface[i]}
            onChange={(v) => p.setSurface(i, v)}
          />
        ))}
      </details>
      <details>
        <summary>Expressions ({n.expression.length})</summary>
        {n.expression.map((name, i) => (
          <ParameterSlider
            key={name}
            label={name}
            min={0}
            max={1}
            initial={p.expression[i]}
            onChange={(v) => p.setExpression(i, v)}
          />
        ))}
      </details>
    </aside>
  );
}
