// The import rule of src/ (ARCHITECTURE.md, "Layers"): each folder is a layer, a file imports only
// from its own layer or one below, and no import cycle exists, type-only imports included.
//   node scripts/layers.mjs          checks src/, prints each violation, exits 1 if there is any
// TypeScript 7 has no JavaScript API (so dependency-cruiser cannot parse our .ts/.tsx); the scanner
// below reads import specifiers with the tokens that matter (strings, comments, template literals)
// skipped properly, which is all the rule needs.
import { existsSync, readdirSync, readFileSync, statSync } from 'node:fs';
import { dirname, join, relative, resolve } from 'node:path';

/** Layers from the ground floor up; a file may import its own layer and those listed before it. */
export const LAYERS = [
  ['model'],
  ['kinematics'],
  ['gpu'],
  ['scene'],
  ['fit', 'export', 'measure'],
  ['ui'],
  ['widget'],
  ['main.tsx'],
];

/** Layer rank of a path relative to src/ (`gpu/BlendPass.ts` → 2), or -1 when it is in no layer. */
export function layerOf(path) {
  const head = path.split('/')[0];
  return LAYERS.findIndex((names) => names.includes(head));
}

/**
 * Import specifiers of a TypeScript source: static imports and re-exports (type-only too), side-effect
 * imports and dynamic `import('…')` with a literal, each with its 1-based line.
 * @returns {{ specifier: string, line: number }[]}
 */
export function importsOf(source) {
  // Blank out comments and the insides of strings and template literals first (keeping newlines and
  // lengths), so that an import inside a comment or string is not read and lines stay countable.
  let code = '';
  const literals = [];
  for (let i = 0; i < source.length; ) {
    const c = source[i];
    const next = source[i + 1];
    if (c === '/' && next === '/') {
      const end = source.indexOf('\n', i);
      const stop = end < 0 ? source.length : end;
      code += ' '.repeat(stop - i);
      i = stop;
    } else if (c === '/' && next === '*') {
      const end = source.indexOf('*/', i + 2);
      const stop = end < 0 ? source.length : end + 2;
      code += source.slice(i, stop).replace(/[^\n]/g, ' ');
      i = stop;
    } else if (c === "'" || c === '"' || c === '`') {
      let j = i + 1;
      while (j < source.length && source[j] !== c) j += source[j] === '\\' ? 2 : 1;
      literals.push({ start: code.length, text: source.slice(i + 1, j) });
      code += `${c}${'_'.repeat(Math.max(0, j - i - 1))}${c}`;
      i = j + 1;
    } else {
      code += c;
      i++;
    }
  }
  const literalAt = new Map(literals.map((l) => [l.start, l.text]));
  const found = [];
  const patterns = [
    /(?:^|[;\n}])\s*(?:import|export)\s+(?:type\s+)?[^'";]*?\bfrom\s*(['"])/g,
    /(?:^|[;\n}])\s*import\s*(['"])/g,
    /\bimport\s*\(\s*(['"])/g,
  ];
  for (const pattern of patterns) {
    for (const m of code.matchAll(pattern)) {
      const start = m.index + m[0].length - 1;
      const specifier = literalAt.get(start);
      if (specifier === undefined) continue;
      found.push({ specifier, line: code.slice(0, start).split('\n').length });
    }
  }
  return found.sort((a, b) => a.line - b.line);
}

function sourceFiles(dir) {
  const out = [];
  for (const name of readdirSync(dir).sort()) {
    const path = join(dir, name);
    if (statSync(path).isDirectory()) out.push(...sourceFiles(path));
    else if (/\.(ts|tsx)$/.test(name) && !name.endsWith('.d.ts')) out.push(path);
  }
  return out;
}

function resolveImport(from, specifier) {
  const base = resolve(dirname(from), specifier.replace(/\?.*$/, ''));
  for (const candidate of [base, `${base}.ts`, `${base}.tsx`, join(base, 'index.ts'), join(base, 'index.tsx')]) {
    if (existsSync(candidate) && statSync(candidate).isFile()) return candidate;
  }
  return null;
}

/** Strongly connected components of more than one file, or a file importing itself (Tarjan). */
function cycles(graph) {
  let counter = 0;
  const index = new Map();
  const low = new Map();
  const stack = [];
  const onStack = new Set();
  const out = [];
  const visit = (v) => {
    index.set(v, counter);
    low.set(v, counter++);
    stack.push(v);
    onStack.add(v);
    for (const w of graph.get(v) ?? []) {
      if (!index.has(w)) {
        visit(w);
        low.set(v, Math.min(low.get(v), low.get(w)));
      } else if (onStack.has(w)) low.set(v, Math.min(low.get(v), index.get(w)));
    }
    if (low.get(v) === index.get(v)) {
      const component = [];
      let w;
      do {
        w = stack.pop();
        onStack.delete(w);
        component.push(w);
      } while (w !== v);
      if (component.length > 1 || graph.get(v)?.has(v)) out.push(component.sort());
    }
  };
  for (const v of [...graph.keys()].sort()) if (!index.has(v)) visit(v);
  return out;
}

/**
 * Checks the tree under `srcDir`.
 * @returns {{ violations: string[], files: number, edges: number }}
 */
export function checkLayers(srcDir) {
  const violations = [];
  const graph = new Map();
  let edges = 0;
  const files = sourceFiles(srcDir);
  for (const file of files) {
    const from = relative(srcDir, file);
    const rank = layerOf(from);
    if (rank < 0) violations.push(`${from}: not in a layer (add its folder to LAYERS in scripts/layers.mjs)`);
    const targets = new Set();
    graph.set(from, targets);
    for (const { specifier, line } of importsOf(readFileSync(file, 'utf8'))) {
      if (!specifier.startsWith('.')) continue;
      const target = resolveImport(file, specifier);
      if (!target) {
        violations.push(`${from}:${line}: '${specifier}' does not resolve to a file`);
        continue;
      }
      const to = relative(srcDir, target);
      if (to.startsWith('..')) continue;
      edges++;
      targets.add(to);
      const toRank = layerOf(to);
      if (rank >= 0 && toRank > rank) {
        violations.push(`${from}:${line}: imports ${to}, a layer above (${LAYERS[rank][0]} < ${LAYERS[toRank][0]})`);
      }
    }
  }
  for (const component of cycles(graph)) violations.push(`import cycle: ${component.join(' → ')}`);
  return { violations, files: files.length, edges };
}

if (import.meta.url === `file://${process.argv[1]}`) {
  const srcDir = join(new URL('..', import.meta.url).pathname, 'src');
  const { violations, files, edges } = checkLayers(srcDir);
  for (const v of violations) console.error(v);
  console.log(`${files} files, ${edges} imports inside src/: ${violations.length} violations of the layer rule.`);
  process.exit(violations.length ? 1 : 0);
}
