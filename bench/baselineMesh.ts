import type { BodyModelGpu } from '../src/gpu/BodyModelGpu';
import { LEVEL_NAMES, type LevelName } from '../src/model/lod';
import type { BaselineMesh } from './threeBaseline';

/**
 * The render mesh the body draws at `level`, for three.js's side of the comparison: the template
 * subdivided on the CPU with the level's stencils, expanded to render vertices, same triangles.
 */
export function baselineMesh(model: BodyModelGpu, level: LevelName): BaselineMesh {
  let rest = Float32Array.from(model.source.template);
  for (let l = 1; l <= LEVEL_NAMES.indexOf(level); l++) {
    const st = model.level(LEVEL_NAMES[l]).level.stencil;
    if (!st) continue;
    const fine = new Float32Array(st.rowCount * 3);
    for (let r = 0; r < st.rowCount; r++) {
      for (let k = st.rowOffsets[r]; k < st.rowOffsets[r + 1]; k++) {
        for (let a = 0; a < 3; a++) fine[r * 3 + a] += st.weights[k] * rest[st.cols[k] * 3 + a];
      }
    }
    rest = fine;
  }
  const render = model.level(level).level.render;
  const positions = new Float32Array(render.renderVertices.length * 3);
  render.renderVertices.forEach((v, r) => {
    positions.set(rest.subarray(v * 3, v * 3 + 3), r * 3);
  });
  return { name: level, positions, index: render.index };
}
