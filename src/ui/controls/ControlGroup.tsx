import type { ReactNode } from 'react';

/** Props of {@link ControlGroup}. */
export interface ControlGroupProps {
  /** The group's title, e.g. `Arms`. */
  title: string;
  /** How many sliders it holds (shown after the title). */
  count: number;
  /** Whether it is open. */
  open: boolean;
  /** Called when the user opens or closes it. */
  onToggle: (open: boolean) => void;
  /** Sets every slider of the group back to the template. */
  onReset: () => void;
  /** The group's sliders (and sub-headings). */
  children: ReactNode;
}

/** A collapsible body-part group of sliders with its own Reset. */
export function ControlGroup({ title, count, open, onToggle, onReset, children }: ControlGroupProps) {
  return (
    <details
      className="control-group"
      open={open}
      onToggle={(e) => {
        const now = (e.currentTarget as HTMLDetailsElement).open;
        if (now !== open) onToggle(now);
      }}
    >
      <summary>
        {title} <span className="control-count">({count})</span>
      </summary>
      <div className="control-group-tools">
        <button type="button" onClick={onReset} aria-label={`Reset ${title.toLowerCase()}`}>
          Reset {title.toLowerCase()}
        </button>
      </div>
      {children}
    </details>
  );
}
