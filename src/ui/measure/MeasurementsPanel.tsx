import { useEffect, useRef, useState } from 'react';
import { Kinematics } from '../../kinematics/Kinematics';
import { BodyMeasurer, type LengthMeasure, type Measurements } from '../../measure/BodyMeasurer';
import { solveLength } from '../../measure/solveLength';
import type { Body } from '../../scene/Body';
import { LiveMeasurements, type TimedMeasurements } from './LiveMeasurements';
import './measurements.css';

/** Props of {@link MeasurementsPanel}. */
export interface MeasurementsPanelProps {
  /** The body measured (and reshaped by "Set"). */
  body: Body;
  /** Called after "Set … to" replaced the body's attribute offsets (the customizer shows the new values). */
  onParametersReplaced: () => void;
}

type Unit = 'cm' | 'in';
type Key = Exclude<keyof Measurements, 'levels'>;

const ROWS: { key: Key; label: string; iso: string; settable?: boolean }[] = [
  { key: 'stature', label: 'Stature', iso: 'ISO 8559-1 stature: floor to the top of the head', settable: true },
  { key: 'shoulderWidth', label: 'Shoulder width', iso: 'biacromial breadth: acromion to acromion' },
  {
    key: 'armSpan',
    label: 'Arm span',
    iso: 'span: fingertip to fingertip, arms straightened sideways at the shoulder joints',
    settable: true,
  },
  { key: 'inseam', label: 'Inseam', iso: 'ISO 8559-1 crotch height: floor to the crotch', settable: true },
  { key: 'chestGirth', label: 'Chest girth', iso: 'ISO 8559-1 chest girth: horizontal, just under the armpits' },
  { key: 'waistGirth', label: 'Waist girth', iso: 'ISO 8559-1 waist girth: the narrowest over the lumbar spine' },
  { key: 'hipGirth', label: 'Hip girth', iso: 'ISO 8559-1 hip girth: the widest above the crotch' },
];

const PER_METRE: Record<Unit, number> = { cm: 100, in: 100 / 2.54 };
const message = (error: unknown) => (error instanceof Error ? error.message : String(error));

/**
 * The body's measurements in the rest pose (not the current pose), in cm or inches, kept current while
 * sliders move; and "Set stature/arm span/inseam to …", which solves the skeleton's bone lengths for the
 * value without touching the surface (docs/measurements.md).
 */
export function MeasurementsPanel({ body, onParametersReplaced }: MeasurementsPanelProps) {
  const [unit, setUnit] = useState<Unit>('cm');
  const [shown, setShown] = useState<TimedMeasurements | null>(null);
  const [error, setError] = useState<string | null>(null);
  const [outcome, setOutcome] = useState<string | null>(null);
  const [targets, setTargets] = useState<Partial<Record<LengthMeasure, string>>>({});
  const live = useRef<{ measurer: BodyMeasurer; live: LiveMeasurements } | null>(null);

  useEffect(() => {
    let cancelled = false;
    let made: { measurer: BodyMeasurer; live: LiveMeasurements } | null = null;
    Kinematics.load()
      .then((kinematics) => {
        if (cancelled) return;
        const measurer = BodyMeasurer.create(kinematics, body.model);
        made = {
          measurer,
          live: new LiveMeasurements(
            body,
            measurer,
            (m) => {
              setShown(m);
              setError(null);
            },
            (e) => setError(`Could not measure this body: ${message(e)}`),
          ),
        };
        live.current = made;
      })
      .catch((e) => !cancelled && setError(`Measurements are unavailable: ${message(e)}`));
    return () => {
      cancelled = true;
      made?.live.dispose();
      made?.measurer.dispose();
      live.current = null;
    };
  }, [body]);

  const format = (metres: number | null) =>
    metres === null ? '—' : `${(metres * PER_METRE[unit]).toFixed(1)} ${unit === 'cm' ? 'cm' : 'in'}`;

  const set = (key: LengthMeasure, label: string) => {
    const current = live.current;
    if (!current) return;
    const text = (targets[key] ?? '').trim();
    const typed = Number(text);
    if (text === '' || !Number.isFinite(typed)) {
      setOutcome(`${label}: type a length in ${unit === 'cm' ? 'centimetres' : 'inches'} first.`);
      return;
    }
    try {
      const target = typed / PER_METRE[unit];
      const names = body.params.names.attribute;
      const solution = solveLength(current.measurer, body.params, names, key, target);
      body.params.setParams({ skeleton: { attributeOffsets: solution.attributeOffsets } });
      current.live.measureNow();
      onParametersReplaced();
      setOutcome(
        solution.reached
          ? `${label} set to ${format(solution.value)} by the bone lengths; the surface is unchanged.`
          : `${label} ${format(target)} is out of reach of the attribute ranges; the nearest, ${format(solution.value)}, is set.`,
      );
    } catch (e) {
      setOutcome(message(e));
    }
  };

  return (
    <details className="measure-panel" data-testid="measurements" open>
      <summary>Measurements</summary>
      <fieldset className="measure-units">
        <legend>Units</legend>
        {(['cm', 'in'] as const).map((u) => (
          <label key={u}>
            <input type="radio" name="measure-unit" checked={unit === u} onChange={() => setUnit(u)} />
            {u === 'cm' ? 'cm' : 'inches'}
          </label>
        ))}
      </fieldset>
      {error && (
        <p className="customizer-error" role="alert">
          {error}
        </p>
      )}
      {!shown && !error && <p>Measuring…</p>}
      {shown && (
        <table className="measure-table">
          <tbody>
            {ROWS.map(({ key, label, iso, settable }) => (
              <tr key={key}>
                <th scope="row" title={iso}>
                  {label}
                </th>
                <td data-testid={`measure-${key}`}>{format(shown.values[key])}</td>
                <td>
                  {settable && (
                    <form
                      className="measure-set"
                      onSubmit={(e) => {
                        e.preventDefault();
                        set(key as LengthMeasure, label);
                      }}
                    >
                      <input
                        type="number"
                        step="0.1"
                        aria-label={`Set ${label.toLowerCase()} to (${unit})`}
                        value={targets[key as LengthMeasure] ?? ''}
                        onChange={(e) => setTargets({ ...targets, [key]: e.target.value })}
                      />
                      <button type="submit">Set</button>
                    </form>
                  )}
                </td>
              </tr>
            ))}
          </tbody>
        </table>
      )}
      {outcome && (
        <p className="measure-outcome" role="status" data-testid="measure-outcome">
          {outcome}
        </p>
      )}
      {shown && (
        <p className="measure-note" data-testid="measure-cost">
          In the rest pose, whatever the current pose; measured in {shown.milliseconds.toFixed(0)} ms on the CPU.
        </p>
      )}
    </details>
  );
}
