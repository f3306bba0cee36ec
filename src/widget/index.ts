/**
 * The embeddable body viewer: importing this module defines `<atlas-body>` (once per page).
 * `import 'atlas-web/widget'` or `<script type="module" src=".../atlas-body.js">` — docs/embedding.md.
 */
import { AtlasBodyElement } from './AtlasBodyElement';

export type { AtlasBodyErrorDetail, AtlasBodyProgress } from './AtlasBodyElement';
export { AtlasBodyElement, DEFAULT_SRC } from './AtlasBodyElement';
export { type CameraOrbit, parseCameraOrbit } from './cameraOrbit';

/** Defines `<atlas-body>` unless the page has already (a second copy of the library does nothing). */
export function defineAtlasBody(name = 'atlas-body'): void {
  if (!customElements.get(name))
    customElements.define(name, name === 'atlas-body' ? AtlasBodyElement : class extends AtlasBodyElement {});
}

defineAtlasBody();
