let sheet: CSSStyleSheet | null = null;

/**
 * The shadow root's styles, one constructed sheet for every widget: constructed sheets need no inline
 * `<style>`, so a page's strict `style-src 'self'` does not block them.
 */
export function widgetStyles(): CSSStyleSheet {
  if (sheet) return sheet;
  sheet = new CSSStyleSheet();
  sheet.replaceSync(`
    :host { display: block; position: relative; width: 300px; height: 400px; contain: content; }
    :host([hidden]) { display: none; }
    canvas { display: block; width: 100%; height: 100%; touch-action: none; outline: none; }
    canvas[part='still'] { position: absolute; inset: 0; cursor: pointer; }
    img[part='poster'] { position: absolute; inset: 0; width: 100%; height: 100%; object-fit: contain; }
    [hidden] { display: none !important; }
    div[part='status'] {
      position: absolute; left: 0.5em; right: 0.5em; bottom: 0.5em; padding: 0.3em 0.6em;
      font: 12px/1.4 system-ui, sans-serif; color: #f4f4f4; background: rgb(20 22 28 / 0.8); border-radius: 4px;
    }
    div[part='status'][role='alert'] { background: rgb(120 24 24 / 0.9); }
  `);
  return sheet;
}
