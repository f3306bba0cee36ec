/** Layers from the ground floor up (scripts/layers.mjs). */
export const LAYERS: string[][];
/** Layer rank of a path relative to src/, or -1 when it is in no layer. */
export function layerOf(path: string): number;
/** Import specifiers of a TypeScript source with their 1-based lines. */
export function importsOf(source: string): { specifier: string; line: number }[];
/** Checks the tree under `srcDir`: violations of the layer rule and cycles. */
export function checkLayers(srcDir: string): { violations: string[]; files: number; edges: number };
