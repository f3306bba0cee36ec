import { useState } from 'react';

/** Props of {@link ParameterSlider}. */
export interface ParameterSliderProps {
  /** Shown beside the slider and used as its accessible name. */
  label: string;
  /** Lowest value. */
  min: number;
  /** Highest value. */
  max: number;
  /** Starting value (the slider is uncontrolled; remount it to reset). */
  initial: number;
  /** Units shown after the value (e.g. `m`, `log2`). */
  units?: string;
  /** Called on every movement with the new value; throw to reject it (the message is shown). */
  onChange: (value: number) => void;
}

/** One labelled range input with its value, for one body parameter. */
export function ParameterSlider({ label, min, max, initial, units, onChange }: ParameterSliderProps) {
  const [value, setValue] = useState(initial);
  const [error, setError] = useState<string | null>(null);
  // A locked degree of freedom (min = max) still gets a valid input.
  const step = max > min ? (max - min) / 200 : 'any';
  return (
    <label className="slider" title={error ?? label}>
      <span className="slider-label">{label}</span>
      <input
        type="range"
        min={min}
        max={max}
        step={step}
        defaultValue={initial}
        aria-label={label}
        onInput={(e) => {
          const v = Number((e.target as HTMLInputElement).value);
          try {
            onChange(v);
            setValue(v);
            setError(null);
          } catch (err) {
            setError(err instanceof Error ? err.message : String(err));
          }
        }}
      />
      <span className={error ? 'slider-value slider-error' : 'slider-value'}>
        {error ? '!' : `${value.toFixed(Math.abs(max - min) < 0.5 ? 3 : 2)}${units ? ` ${units}` : ''}`}
      </span>
    </label>
  );
}
