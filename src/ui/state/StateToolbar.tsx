import { useRef, useState, useSyncExternalStore } from 'react';
import type { BodyStateController } from './BodyStateController';
import './state.css';

/** Props of {@link StateToolbar}. */
export interface StateToolbarProps {
  /** The body's state: history, link, files. */
  controller: BodyStateController;
}

/** The file name a saved body gets. */
const FILE_NAME = 'atlas-body.json';

/**
 * Undo and redo (also Ctrl+Z, Ctrl+Shift+Z, Ctrl+Y), copying the share link, saving the body as JSON and
 * loading a saved body or fit; a link or file that could not be read is reported here, and the body
 * stays as it was.
 */
export function StateToolbar({ controller }: StateToolbarProps) {
  useSyncExternalStore(controller.subscribe, controller.getVersion);
  const fileInput = useRef<HTMLInputElement>(null);
  const [note, setNote] = useState<string | null>(null);
  const save = () => {
    const url = URL.createObjectURL(new Blob([controller.saveJson()], { type: 'application/json' }));
    const a = document.createElement('a');
    a.href = url;
    a.download = FILE_NAME;
    a.click();
    // The download has its own reference to the blob once it starts.
    setTimeout(() => URL.revokeObjectURL(url), 1000);
  };
  const copy = async () => {
    const href = controller.flushUrl();
    try {
      await navigator.clipboard.writeText(href);
      setNote('Link copied.');
    } catch {
      setNote('The address bar holds the link; copy it from there.');
    }
  };
  return (
    <section className="state-toolbar" aria-label="history and sharing" data-testid="state-toolbar">
      <div className="state-actions">
        <button type="button" onClick={() => controller.undo()} disabled={!controller.canUndo} title="Undo (Ctrl+Z)">
          Undo
        </button>
        <button
          type="button"
          onClick={() => controller.redo()}
          disabled={!controller.canRedo}
          title="Redo (Ctrl+Shift+Z or Ctrl+Y)"
        >
          Redo
        </button>
        <button type="button" onClick={copy} title="Copy a link that opens this body">
          Copy link
        </button>
        <button type="button" onClick={save} title={`Save the body as ${FILE_NAME}`}>
          Save JSON
        </button>
        <button type="button" onClick={() => fileInput.current?.click()} title="Load a saved body or fit">
          Load JSON…
        </button>
        <input
          ref={fileInput}
          type="file"
          accept=".json,application/json"
          hidden
          aria-label="body file to load"
          onChange={async (e) => {
            const file = e.target.files?.[0];
            e.target.value = '';
            if (!file) return;
            setNote(controller.loadJson(await file.text()) ? null : `Loaded ${file.name}.`);
          }}
        />
      </div>
      {note && !controller.error && (
        <p className="state-note" role="status">
          {note}
        </p>
      )}
      {controller.error && (
        <p className="state-error" role="alert" data-testid="state-error">
          {controller.error}{' '}
          <button type="button" onClick={() => controller.dismissError()}>
            Dismiss
          </button>
        </p>
      )}
    </section>
  );
}
