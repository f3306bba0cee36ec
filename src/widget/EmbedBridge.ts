import type { BodyParams } from '../model/BodyParameters';
import type { AtlasBodyElement } from './AtlasBodyElement';

/** A command a host page sends to an embedded viewer (`iframe.contentWindow.postMessage`). */
export type EmbedCommand =
  | { type: 'set'; id?: number; parameters: BodyParams }
  | { type: 'get'; id?: number }
  | { type: 'export'; id?: number; format: 'png' | 'glb' };

/** A message the embedded viewer sends to its host. */
export type EmbedEvent =
  | { type: 'ready' }
  | { type: 'change'; parameters: BodyParams }
  | { type: 'parameters'; id?: number; parameters: BodyParams }
  | { type: 'exported'; id?: number; format: 'png' | 'glb'; blob: Blob }
  | { type: 'error'; id?: number; message: string };

/**
 * The postMessage API of the iframe embed (`embed.html`): relays commands from the host page to the
 * page's `<atlas-body>` and its events back. Only the host's origin, named in the page's URL
 * (`embed.html?origin=https://host.example`; the viewer's own origin where none is named), is listened
 * to and written to: messages from any other origin are ignored, and nothing is ever posted to `*`.
 */
export class EmbedBridge {
  private readonly element: AtlasBodyElement;
  private readonly target: Window;
  /** The one origin commands are taken from and events sent to. */
  readonly hostOrigin: string;
  private readonly onMessage = (event: MessageEvent) => this.receive(event);

  /**
   * @param element the page's widget
   * @param target the host window (`window.parent`)
   * @param hostOrigin the host page's origin
   */
  constructor(element: AtlasBodyElement, target: Window, hostOrigin: string) {
    this.element = element;
    this.target = target;
    this.hostOrigin = hostOrigin;
    globalThis.addEventListener('message', this.onMessage);
    element.addEventListener('load', () => this.send({ type: 'ready' }));
    element.addEventListener('change', (e) =>
      this.send({ type: 'change', parameters: (e as CustomEvent<{ parameters: BodyParams }>).detail.parameters }),
    );
    element.addEventListener('error', (e) =>
      this.send({ type: 'error', message: (e as unknown as CustomEvent<{ message: string }>).detail.message }),
    );
  }

  /**
   * The host origin a page's URL names (`?origin=`), checked to be an origin (scheme, host, port and
   * nothing else); the page's own origin where none is named.
   * @throws Error where `?origin=` is not an origin
   */
  static hostOriginOf(location: Location): string {
    const named = new URLSearchParams(location.search).get('origin');
    if (named === null) return location.origin;
    let url: URL;
    try {
      url = new URL(named);
    } catch {
      throw new Error(`embed: origin "${named}" is not a URL`);
    }
    if (url.origin !== named.replace(/\/$/, ''))
      throw new Error(`embed: "${named}" is not an origin (scheme://host:port)`);
    return url.origin;
  }

  /** Stops listening. */
  dispose(): void {
    globalThis.removeEventListener('message', this.onMessage);
  }

  private send(message: EmbedEvent): void {
    this.target.postMessage(message, this.hostOrigin);
  }

  private async receive(event: MessageEvent): Promise<void> {
    if (event.origin !== this.hostOrigin || event.source !== this.target) return;
    const command = event.data as EmbedCommand;
    const id = typeof command?.id === 'number' ? command.id : undefined;
    try {
      switch (command?.type) {
        case 'set':
          this.element.setParameters(command.parameters);
          return;
        case 'get':
          this.send({ type: 'parameters', id, parameters: this.element.getParameters() });
          return;
        case 'export': {
          if (command.format !== 'png' && command.format !== 'glb')
            throw new Error(`export: format "${String(command.format)}" is not png or glb`);
          const blob = command.format === 'png' ? await this.element.toBlob() : await this.element.exportGLB();
          this.send({ type: 'exported', id, format: command.format, blob });
          return;
        }
        default:
          throw new Error(
            `unknown command ${JSON.stringify((command as { type?: unknown })?.type)} (set, get, export)`,
          );
      }
    } catch (error) {
      this.send({ type: 'error', id, message: error instanceof Error ? error.message : String(error) });
    }
  }
}
