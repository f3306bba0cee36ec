import type { MeshSource } from '../model/ModelSource';
import type { BakedBody, SampledClip } from './bakeBody';
import { type GltfJson, GltfWriter } from './GltfWriter';
import { restNormals } from './restNormals';

/** What {@link buildGltf} writes besides the baked body. */
export interface GltfOptions {
  /** `[J]` joint names, as the model names them. */
  jointNames: readonly string[];
  /** `[E]` expression names (ARKit's), the morph targets' names. */
  expressionNames: readonly string[];
  /** The model's parts (body, eyes): one primitive and material each. */
  parts?: MeshSource['parts'];
  /** Influences per vertex: 8 (JOINTS_0/1, WEIGHTS_0/1) or 4 (the largest, renormalised; three.js skins 4). */
  influences: 4 | 8;
  /** Also write the baked pose as a one-key animation named `pose`. */
  poseAnimation?: boolean;
  /** The file's scene and mesh name. */
  name: string;
}

/** A glTF document being built: its JSON and the writer holding its binary data. */
export interface GltfDocument {
  /** The JSON, without buffers, buffer views and accessors (the writer adds them). */
  json: GltfJson;
  /** The binary data. */
  writer: GltfWriter;
  /** Node index of the skinned mesh. */
  meshNode: number;
}

const MATERIALS: Record<string, { color: [number, number, number, number]; roughness: number }> = {
  // The viewer's skin tone 0xc99a82 (sRGB) in linear RGB, as glTF's baseColorFactor is.
  body: { color: [0.584, 0.323, 0.223, 1], roughness: 0.6 },
  eyes: { color: [0.92, 0.92, 0.9, 1], roughness: 0.2 },
};

/**
 * Per render vertex, the `n` largest influences of its mesh vertex, as JOINTS_k (u16) and WEIGHTS_k
 * (f32) arrays of 4 each, renormalised in double precision so that they sum to 1.
 */
function influenceAttributes(baked: BakedBody, renderVertices: Uint32Array, n: 4 | 8) {
  const { joints, weights } = baked.level.influences;
  const R = renderVertices.length;
  const sets = n / 4;
  const j = Array.from({ length: sets }, () => new Uint16Array(R * 4));
  const w = Array.from({ length: sets }, () => new Float32Array(R * 4));
  const order = [0, 1, 2, 3, 4, 5, 6, 7];
  for (let r = 0; r < R; r++) {
    const v = renderVertices[r] * 8;
    order.sort((a, b) => weights[v + b] - weights[v + a]);
    let total = 0;
    for (let i = 0; i < n; i++) total += weights[v + order[i]];
    for (let i = 0; i < n; i++) {
      const k = order[i];
      const weight = weights[v + k] / total;
      // An unused slot (weight 0) names joint 0, whatever the model's table holds there.
      j[i >> 2][r * 4 + (i & 3)] = weight > 0 ? joints[v + k] : 0;
      w[i >> 2][r * 4 + (i & 3)] = weight;
    }
  }
  return { joints: j, weights: w };
}

function addAnimation(
  json: GltfJson,
  writer: GltfWriter,
  name: string,
  times: Float32Array,
  rotations: Float32Array,
  rootTranslation: Float32Array,
  root: number,
): void {
  const J = rotations.length / 4 / times.length;
  const input = writer.addAccessor(times, 'SCALAR', { bounds: true });
  const samplers: Record<string, unknown>[] = [];
  const channels: Record<string, unknown>[] = [];
  for (let joint = 0; joint < J; joint++) {
    const out = new Float32Array(times.length * 4);
    for (let f = 0; f < times.length; f++)
      out.set(rotations.subarray((f * J + joint) * 4, (f * J + joint) * 4 + 4), f * 4);
    samplers.push({ input, output: writer.addAccessor(out, 'VEC4'), interpolation: 'LINEAR' });
    channels.push({ sampler: samplers.length - 1, target: { node: joint, path: 'rotation' } });
  }
  samplers.push({ input, output: writer.addAccessor(rootTranslation, 'VEC3'), interpolation: 'LINEAR' });
  channels.push({ sampler: samplers.length - 1, target: { node: root, path: 'translation' } });
  const animations = (json.animations as Record<string, unknown>[] | undefined) ?? [];
  animations.push({ name, samplers, channels });
  json.animations = animations;
}

/** The baked pose as a one-frame clip. */
function poseClip(baked: BakedBody): SampledClip {
  const J = baked.locals.length;
  const rotations = new Float32Array(J * 4);
  baked.locals.forEach((l, j) => {
    rotations.set(l.rotation, j * 4);
  });
  const root = baked.parents.indexOf(-1);
  return {
    name: 'pose',
    times: Float32Array.of(0),
    rotations,
    rootTranslation: Float32Array.from(baked.locals[root].translation),
  };
}

/**
 * A glTF 2.0 document of a baked body: one skinned mesh (a primitive per model part, sharing vertex
 * data) with its expressions as sparse morph targets named in `extras.targetNames`, one node per joint
 * named as the model names it (local transforms at the baked pose), a skin with the inverse bind
 * matrices, and optionally the pose and a clip as animations. Nodes: joints first (node j is joint j),
 * then the mesh, then `armature`, the scene's root for the skeleton.
 */
export function buildGltf(baked: BakedBody, options: GltfOptions): GltfDocument {
  const writer = new GltfWriter();
  const { render, mesh } = baked.level;
  const map = render.renderVertices;
  const R = map.length;
  const J = baked.locals.length;
  if (options.jointNames.length !== J)
    throw new Error(`export: ${options.jointNames.length} joint names for ${J} joints`);

  const expand = (from: Float32Array) => {
    const out = new Float32Array(R * 3);
    for (let r = 0; r < R; r++) out.set(from.subarray(map[r] * 3, map[r] * 3 + 3), r * 3);
    return out;
  };
  const uv = render.uvs.slice();
  // The model's UVs are OpenGL's (v up); glTF's origin is the top-left corner.
  for (let i = 1; i < uv.length; i += 2) uv[i] = 1 - uv[i];
  const attributes: Record<string, number> = {
    POSITION: writer.addAccessor(expand(baked.rest), 'VEC3', { bounds: true, target: 'vertex' }),
    NORMAL: writer.addAccessor(expand(restNormals(baked.rest, mesh.quads)), 'VEC3', { target: 'vertex' }),
    TEXCOORD_0: writer.addAccessor(uv, 'VEC2', { target: 'vertex' }),
  };
  const skin = influenceAttributes(baked, map, options.influences);
  skin.joints.forEach((a, k) => {
    attributes[`JOINTS_${k}`] = writer.addAccessor(a, 'VEC4', { target: 'vertex' });
  });
  skin.weights.forEach((a, k) => {
    attributes[`WEIGHTS_${k}`] = writer.addAccessor(a, 'VEC4', { target: 'vertex' });
  });

  // Morph targets as sparse accessors: an expression moves only the face's vertices.
  const index = new Int32Array(mesh.vertexCount);
  const targets = baked.expressions.map((e) => {
    index.fill(-1);
    e.rows.forEach((v, i) => {
      index[v] = i;
    });
    const at: number[] = [];
    for (let r = 0; r < R; r++) if (index[map[r]] >= 0) at.push(r);
    const values = new Float32Array(at.length * 3);
    at.forEach((r, i) => {
      const k = index[map[r]] * 3;
      values.set(e.deltas.subarray(k, k + 3), i * 3);
    });
    const wide = R > 0xffff;
    const indices = wide ? Uint32Array.from(at) : Uint16Array.from(at);
    return { POSITION: writer.addSparseVec3(R, indices, values) };
  });

  const tri = render.index;
  const triangles = R > 0xffff ? tri : Uint16Array.from(tri);
  const quadCount = tri.length / 6;
  const parts = options.parts?.length ? options.parts : [{ name: 'body', faceStart: 0, faceCount: quadCount }];
  // Each part's base faces stay contiguous at every level, 4^l quads each, 6 indices per quad.
  const perFace = (quadCount / parts.reduce((n, p) => n + p.faceCount, 0)) * 6;
  const materials = parts.map((p) => {
    const m = MATERIALS[p.name] ?? MATERIALS.body;
    return {
      name: p.name,
      pbrMetallicRoughness: { baseColorFactor: m.color, metallicFactor: 0, roughnessFactor: m.roughness },
    };
  });
  const primitives = parts.map((p, i) => ({
    attributes,
    indices: writer.addAccessor(
      triangles.subarray(p.faceStart * perFace, (p.faceStart + p.faceCount) * perFace),
      'SCALAR',
      { target: 'index' },
    ),
    material: i,
    mode: 4,
    ...(targets.length ? { targets } : {}),
  }));

  const nodes: Record<string, unknown>[] = baked.locals.map((l, j) => ({
    name: options.jointNames[j],
    translation: l.translation,
    rotation: l.rotation,
    scale: l.scale,
  }));
  baked.parents.forEach((p, j) => {
    if (p < 0) return;
    const parent = nodes[p];
    parent.children = [...((parent.children as number[] | undefined) ?? []), j];
  });
  const meshNode = J;
  nodes.push({ name: options.name, mesh: 0, skin: 0 });
  const roots = [...baked.parents.keys()].filter((j) => baked.parents[j] < 0);
  nodes.push({ name: 'armature', children: roots });
  const json: GltfJson = {
    asset: { version: '2.0', generator: 'ATLAS Web export' },
    scene: 0,
    scenes: [{ name: options.name, nodes: [J + 1, meshNode] }],
    nodes,
    meshes: [
      {
        name: options.name,
        primitives,
        ...(targets.length
          ? { weights: Array.from(baked.expressionWeights), extras: { targetNames: [...options.expressionNames] } }
          : {}),
      },
    ],
    materials,
    skins: [
      {
        name: 'skeleton',
        inverseBindMatrices: writer.addAccessor(baked.inverseBind, 'MAT4'),
        joints: [...Array(J).keys()],
        skeleton: J + 1,
      },
    ],
  };
  const root = roots[0];
  if (options.poseAnimation) {
    const c = poseClip(baked);
    addAnimation(json, writer, c.name, c.times, c.rotations, c.rootTranslation, root);
  }
  if (baked.clip) {
    const c = baked.clip;
    addAnimation(json, writer, c.name, c.times, c.rotations, c.rootTranslation, root);
  }
  return { json, writer, meshNode };
}
