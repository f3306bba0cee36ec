import { BufferAttribute, BufferGeometry } from 'three/webgpu';
import { type DetailLevel, LEVEL_NAMES, type LevelName } from '../model/lod';
import type { MeshSource } from '../model/ModelSource';

/**
 * The geometry a body draws at one level: `position` and `normal` `[R,3]` per render vertex (filled
 * by the evaluator, GPU or CPU), the level's `uv` `[R,2]` and triangle index `[F·6]`, and one draw
 * group per model part (skin, eyes) so that each part gets its own material.
 */
export function createBodyGeometry(
  level: DetailLevel,
  levelName: LevelName,
  parts: MeshSource['parts'],
): BufferGeometry {
  const render = level.render;
  const R = render.renderVertices.length;
  const geometry = new BufferGeometry();
  geometry.setAttribute('position', new BufferAttribute(new Float32Array(R * 3), 3));
  geometry.setAttribute('normal', new BufferAttribute(new Float32Array(R * 3), 3));
  geometry.setAttribute('uv', new BufferAttribute(render.uvs, 2));
  geometry.setIndex(new BufferAttribute(render.index, 1));
  // Each part's faces stay contiguous at every level (4^l children per face, 6 indices each).
  const split = 4 ** LEVEL_NAMES.indexOf(levelName) * 6;
  parts?.forEach((p, i) => {
    geometry.addGroup(p.faceStart * split, p.faceCount * split, i);
  });
  return geometry;
}
