/** The key of the body state in the page's hash: `#s=1.<base64url>`. */
export const STATE_HASH_KEY = 's';

/** The share token in a location hash (`#s=…`, among other `&`-separated entries), or `null`. */
export function readStateHash(hash: string): string | null {
  return new URLSearchParams(hash.replace(/^#/, '')).get(STATE_HASH_KEY);
}

/**
 * `hash` with the share token set to `token` (or removed where `null`), other entries kept: the hash
 * to put in the address bar, `''` when nothing is left.
 */
export function writeStateHash(hash: string, token: string | null): string {
  const entries = new URLSearchParams(hash.replace(/^#/, ''));
  if (token === null) entries.delete(STATE_HASH_KEY);
  else entries.set(STATE_HASH_KEY, token);
  const text = entries.toString();
  return text ? `#${text}` : '';
}

/** Input types a keystroke does not type into: Ctrl+Z there means undo the body, not the text. */
const NOT_TEXT = new Set(['range', 'checkbox', 'radio', 'button', 'submit', 'reset', 'color', 'file', 'image']);

/** Whether `target` takes typed text (a text field, a text area, editable content), where Ctrl+Z is the field's. */
export function isTextEntry(target: EventTarget | null): boolean {
  if (!(target instanceof HTMLElement)) return false;
  if (target.isContentEditable || target instanceof HTMLTextAreaElement) return true;
  return target instanceof HTMLInputElement && !NOT_TEXT.has(target.type);
}
