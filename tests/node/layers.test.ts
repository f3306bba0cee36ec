/**
 * The import rule's checker (scripts/layers.mjs, run by `npm test`): it must find what it forbids —
 * an upward import, a cycle, an import it cannot resolve, a file outside every layer — in every form
 * an import is written, and nothing in comments or strings; and src/ itself must pass.
 */
import { mkdirSync, mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { checkLayers, importsOf } from '../../scripts/layers.mjs';

function tree(files: Record<string, string>): string {
  const root = mkdtempSync(join(tmpdir(), 'layers-'));
  for (const [path, text] of Object.entries(files)) {
    mkdirSync(dirname(join(root, path)), { recursive: true });
    writeFileSync(join(root, path), text);
  }
  return root;
}

describe('scripts/layers.mjs', () => {
  it('reads every form of import and none in comments or strings', () => {
    const source = [
      "import { a } from './a';",
      'import type { B } from "./b";',
      'import {',
      '  c,',
      '  type D,',
      "} from '../c';",
      "export { e } from './e';",
      "export * from './f';",
      "import './g';",
      "const h = await import('./h');",
      "// import { x } from './commented';",
      "/* import { y } from './block'; */",
      'const s = "import { z } from \'./string\'";',
      "import shader from '../../shaders/k.wgsl?raw';",
    ].join('\n');
    const found = importsOf(source).map((f) => `${f.line}:${f.specifier}`);
    expect(found).toEqual([
      '1:./a',
      '2:./b',
      '6:../c',
      '7:./e',
      '8:./f',
      '9:./g',
      '10:./h',
      '14:../../shaders/k.wgsl?raw',
    ]);
  });

  it('reports an upward import, a cycle, a dangling import and a file outside the layers', () => {
    const root = tree({
      'model/A.ts': "import { g } from '../gpu/G';\nexport const a = 1;\n",
      'gpu/G.ts': "import type { K } from '../kinematics/K';\nexport const g = 1;\n",
      'kinematics/K.ts': "import { a } from '../model/A';\nimport { m } from './missing';\nexport type K = 1;\n",
      'scene/S.ts': "import { g } from '../gpu/G';\n",
      'misc/X.ts': 'export const x = 1;\n',
    });
    const { violations } = checkLayers(root);
    expect(violations).toEqual([
      "kinematics/K.ts:2: './missing' does not resolve to a file",
      'misc/X.ts: not in a layer (add its folder to LAYERS in scripts/layers.mjs)',
      'model/A.ts:1: imports gpu/G.ts, a layer above (model < gpu)',
      'import cycle: gpu/G.ts → kinematics/K.ts → model/A.ts',
    ]);
  });

  it('passes src/', () => {
    const { violations, files, edges } = checkLayers(join(__dirname, '../../src'));
    expect(violations).toEqual([]);
    expect(files).toBeGreaterThan(40);
    expect(edges).toBeGreaterThan(100);
  });
});
