import type { LoadProgress } from '../../model/loadModel';
import './viewport.css';

/** Props of {@link LoadingProgress}. */
export interface LoadingProgressProps {
  /** What is loading, e.g. "Downloading the body model". */
  label: string;
  /** Bytes so far and their total, or `null` before the first report (an indeterminate bar). */
  progress: LoadProgress | null;
  /** `center` over an empty viewer; `inline` in the status line, while a body is drawn. */
  placement: 'center' | 'inline';
}

const MB = 1e6;

/** Bytes as megabytes with one decimal, e.g. `1.5 MB`. */
export function formatMegabytes(bytes: number): string {
  return `${(bytes / MB).toFixed(1)} MB`;
}

/**
 * A progress bar with the bytes downloaded and their total, over the viewer while the model's files
 * arrive: "Downloading the body model: 0.8 of 1.5 MB".
 */
export function LoadingProgress({ label, progress, placement }: LoadingProgressProps) {
  const known = progress !== null && progress.total > 0;
  const words = known ? `${formatMegabytes(progress.loaded)} of ${formatMegabytes(progress.total)}` : 'starting…';
  return (
    <div className={`viewport-loading viewport-loading-${placement}`} data-testid="loading-progress">
      <div className="viewport-loading-label">
        {label}: <span data-testid="loading-bytes">{words}</span>
      </div>
      {known ? (
        <progress max={progress.total} value={progress.loaded} aria-label={label} />
      ) : (
        <progress aria-label={label} />
      )}
    </div>
  );
}
