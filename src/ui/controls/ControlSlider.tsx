import { memo, useRef, useState } from 'react';
import { type Control, units } from './buildControls';

/** Props of {@link ControlSlider}. */
export interface ControlSliderProps {
  /** What the slider edits. */
  control: Control;
  /** The current value, model units (read from `body.params` by the caller). */
  value: number;
  /** Called on every movement with the new value in model units; throw to reject it (the message is shown). */
  onChange: (control: Control, value: number) => void;
  /** A drag or a key press on the slider began (pointerdown, the first keydown). */
  onGestureStart?: (control: Control) => void;
  /** It ended (pointerup anywhere, keyup, blur). */
  onGestureEnd?: (control: Control) => void;
}

/** Keys with which a range input changes its value. */
const VALUE_KEYS = new Set(['ArrowLeft', 'ArrowRight', 'ArrowUp', 'ArrowDown', 'PageUp', 'PageDown', 'Home', 'End']);

/**
 * One labelled `<input type=range>` for one control, in the units people read (cm, %, σ), controlled
 * by `value`. Its input, pointer and key events bubble, so that an undo history around the panel sees
 * each gesture. Memoised: an edit re-renders only the sliders whose value (or callbacks) changed.
 */
export const ControlSlider = memo(function ControlSlider({
  control,
  value,
  onChange,
  onGestureStart,
  onGestureEnd,
}: ControlSliderProps) {
  const [error, setError] = useState<string | null>(null);
  const gesture = useRef(false);
  const unit = units[control.unit];
  const low = unit.toSlider(control.min);
  const high = unit.toSlider(control.max);
  // The parameters are float32: seven digits say all they hold, and a typed −5 cm reads back as −5.
  const shown = Number(unit.toSlider(value).toPrecision(7));
  const text = unit.format(shown);
  const end = () => {
    if (!gesture.current) return;
    gesture.current = false;
    onGestureEnd?.(control);
  };
  const start = () => {
    if (gesture.current) return;
    gesture.current = true;
    onGestureStart?.(control);
    // The pointer may be released outside the slider.
    globalThis.addEventListener('pointerup', end, { once: true });
  };
  return (
    <label className="control-slider" title={error ?? `${control.label} (${control.modelName})`}>
      <span className="control-label">{control.label}</span>
      <input
        type="range"
        min={low}
        max={high}
        // Any value, so that 0 (the template) need not fall on a step of an asymmetric range; arrow keys
        // then move by a hundredth of the range, Page Up/Down by a tenth.
        step="any"
        value={shown}
        aria-label={control.label}
        aria-valuetext={text}
        data-parameter={control.modelName}
        onInput={(e) => {
          const v = unit.fromSlider(Number((e.target as HTMLInputElement).value));
          try {
            onChange(control, v);
            setError(null);
          } catch (err) {
            setError(err instanceof Error ? err.message : String(err));
          }
        }}
        onPointerDown={start}
        onPointerCancel={end}
        onKeyDown={(e) => {
          if (VALUE_KEYS.has(e.key)) start();
        }}
        onKeyUp={end}
        onBlur={end}
      />
      <span className={error ? 'control-value control-error' : 'control-value'}>{error ? '!' : text}</span>
    </label>
  );
});
