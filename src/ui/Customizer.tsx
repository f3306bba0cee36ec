import { useCallback, useMemo, useState } from 'react';
import type { LevelName } from '../model/lod';
import type { Body } from '../scene/Body';
import {
  buildControls,
  type Control,
  groupControls,
  matchesSearch,
  readControl,
  SHOWN_SURFACE_COMPONENTS,
  writeControl,
} from './controls/buildControls';
import { ControlGroup } from './controls/ControlGroup';
import { ControlSlider } from './controls/ControlSlider';
import type { GroupId } from './controls/describeAttribute';
import { componentNamesOf } from './controls/modelComponentNames';
import './controls/customizer.css';

/** Props of {@link Customizer}. */
export interface CustomizerProps {
  /** The body the sliders drive; they show its parameters as they are when the panel mounts. */
  body: Body;
  /** Called after the body switched to another level of detail. */
  onLevelChange?: (level: LevelName) => void;
}

/**
 * The avatar customizer: sliders grouped by body part (whole body, torso and neck, arms, legs, hands,
 * each finger, head and face) with human labels and units, a search over labels and the model's
 * names, a Reset per group, left/right linked editing, the bones a slider moves highlighted while it
 * is dragged; plus the level of detail and the skeleton overlay (the pose has its own panel,
 * `pose/PosePanel.tsx`). It reads every
 * value from `body.params` when it renders, so a remount shows parameters changed elsewhere.
 */
export function Customizer({ body, onLevelChange }: CustomizerProps) {
  const [generation, setGeneration] = useState(0);
  // Bumped by every edit so that the sliders re-read body.params.
  const [, setEdits] = useState(0);
  const [level, setLevel] = useState<LevelName>(body.level);
  const [skeleton, setSkeleton] = useState(body.skeleton.visible);
  const [error, setError] = useState<string | null>(null);
  const [query, setQuery] = useState('');
  const [linked, setLinked] = useState(true);
  const [open, setOpen] = useState<ReadonlySet<GroupId>>(() => new Set(['body']));
  const [moreSurface, setMoreSurface] = useState(false);
  const p = body.params;
  const groups = useMemo(
    () => groupControls(buildControls(body.model.meta, componentNamesOf(body.model))),
    [body.model],
  );
  const change = useCallback(
    (control: Control, value: number) => {
      writeControl(body.params, control, value, linked);
      setEdits((n) => n + 1);
    },
    [body, linked],
  );
  // The overlay shows the bones a skeleton slider moves while it is held, even where it is off.
  const highlightStart = useCallback(
    (c: Control) => {
      if (c.movesSkeleton) body.highlightSkeleton(true);
    },
    [body],
  );
  const highlightEnd = useCallback(
    (c: Control) => {
      if (c.movesSkeleton) body.highlightSkeleton(false);
    },
    [body],
  );
  const searching = query.trim() !== '';
  const slider = (c: Control) => (
    <ControlSlider
      key={c.id}
      control={c}
      value={readControl(p, c)}
      onChange={change}
      onGestureStart={highlightStart}
      onGestureEnd={highlightEnd}
    />
  );
  const shown = groups
    .map((g) => ({ ...g, controls: g.controls.filter((c) => matchesSearch(c, query)) }))
    .filter((g) => g.controls.length > 0);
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
      <section className="customizer-find">
        <input
          type="search"
          value={query}
          placeholder="Search sliders: thigh, smile, scale.head…"
          aria-label="search sliders"
          onChange={(e) => setQuery(e.target.value)}
        />
        <label title="Moving a left or right slider moves its twin on the other side too">
          <input type="checkbox" checked={linked} onChange={(e) => setLinked(e.target.checked)} /> link left and right
        </label>
      </section>
      {searching && shown.length === 0 && <p className="customizer-empty">No slider matches “{query.trim()}”.</p>}
      {shown.map((g) => {
        const all = groups.find((x) => x.id === g.id)?.controls ?? [];
        const part = (kind: Control['kind']) => g.controls.filter((c) => c.kind === kind);
        const surface = part('surface');
        const extra = surface.filter((c) => c.extra);
        const others = g.controls.filter((c) => c.kind !== 'surface' && !(g.id === 'body' && c.kind === 'skeleton'));
        return (
          <ControlGroup
            key={g.id}
            title={g.title}
            count={searching ? g.controls.length : all.length}
            open={searching || open.has(g.id)}
            onToggle={(now) =>
              setOpen((was) => {
                const next = new Set(was);
                if (now) next.add(g.id);
                else next.delete(g.id);
                return next;
              })
            }
            onReset={() => {
              for (const c of all) writeControl(p, c, 0, false);
              setEdits((n) => n + 1);
            }}
          >
            {others.map(slider)}
            {g.id === 'body' && part('skeleton').length > 0 && (
              <>
                <h4 className="control-subhead">Proportions: skeleton components</h4>
                {part('skeleton').map(slider)}
              </>
            )}
            {surface.length > 0 && (
              <>
                <h4 className="control-subhead">Shape: surface components</h4>
                {surface.filter((c) => !c.extra).map(slider)}
                {extra.length > 0 && (
                  <details
                    className="control-more"
                    open={searching || moreSurface}
                    onToggle={(e) => {
                      const now = (e.currentTarget as HTMLDetailsElement).open;
                      if (!searching && now !== moreSurface) setMoreSurface(now);
                    }}
                  >
                    <summary>
                      {searching ? extra.length : `${extra.length} more`} surface components (after the first{' '}
                      {SHOWN_SURFACE_COMPONENTS})
                    </summary>
                    {extra.map(slider)}
                  </details>
                )}
              </>
            )}
          </ControlGroup>
        );
      })}
    </aside>
  );
}
