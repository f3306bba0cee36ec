/**
 * The iframe embed's page script (`embed.html`): the page's `<atlas-body>` takes its attributes from the
 * page's URL (`?params=…&level=high&background=%23fff&camera-orbit=…&auto-rotate`) and talks to the
 * host through {@link EmbedBridge}.
 */
import type { AtlasBodyElement } from './AtlasBodyElement';
import { EmbedBridge } from './EmbedBridge';
import './index';

const ATTRIBUTES = ['src', 'params', 'level', 'background', 'camera-orbit', 'auto-rotate', 'poster'];

const element = document.querySelector('atlas-body') as AtlasBodyElement | null;
if (!element) throw new Error('embed.html has no <atlas-body>');
const query = new URLSearchParams(location.search);
for (const name of ATTRIBUTES) {
  const value = query.get(name);
  if (value !== null) element.setAttribute(name, value);
}
if (query.get('controls') === 'false') element.removeAttribute('controls');
if (window.parent !== window) new EmbedBridge(element, window.parent, EmbedBridge.hostOriginOf(location));
