import type { AtlasModel } from '../../model/AtlasModel';
import { describeAttribute } from './describeAttribute';
import { nameSkeletonComponents } from './nameSkeletonComponents';
import { nameSurfaceComponents, type SurfaceRegions } from './nameSurfaceComponents';

/** What the customizer calls a model's PCA components. */
export interface ComponentNames {
  /** `[K]` skeleton components, e.g. `overall size`. */
  skeleton: string[];
  /** `[S]` surface components, e.g. `belly & chest`. */
  surface: string[];
}

// The regions surface components are named by, from the joint that skins a vertex most (MakeHuman's
// joint names); the torso's splits front (normal towards +Z) from back.
const REGIONS = [
  'head',
  'neck',
  'chest',
  'upper back',
  'belly',
  'lower back',
  'hips',
  'upper arms',
  'forearms',
  'hands',
  'thighs',
  'calves',
  'feet',
] as const;

function regionOfJoint(name: string, front: boolean): (typeof REGIONS)[number] {
  const base = name.replace(/\.[LR]$/, '');
  if (base === 'head' || base === 'jaw' || base === 'eye') return 'head';
  if (base.startsWith('neck')) return 'neck';
  if (base === 'spine01' || base === 'spine02' || base === 'clavicle') return front ? 'chest' : 'upper back';
  if (base.startsWith('spine')) return front ? 'belly' : 'lower back';
  if (base.startsWith('shoulder') || base.startsWith('upperarm')) return 'upper arms';
  if (base.startsWith('lowerarm')) return 'forearms';
  if (base === 'wrist' || base.startsWith('finger') || base.startsWith('metacarpal')) return 'hands';
  if (base.startsWith('upperleg')) return 'thighs';
  if (base.startsWith('lowerleg')) return 'calves';
  if (base === 'foot' || base === 'toes') return 'feet';
  return 'hips';
}

/** Each vertex's most weighted joint, `[V]`. */
function dominantJoints(model: AtlasModel): Int32Array {
  const indices = model.tensor('skin.indices');
  const weights = model.f32('skin.weights');
  const V = model.meta.mesh.vertices;
  const k = weights.length / V;
  const joint = new Int32Array(V);
  for (let v = 0; v < V; v++) {
    let best = 0;
    for (let i = 1; i < k; i++) if (weights[v * k + i] > weights[v * k + best]) best = i;
    joint[v] = Number(indices[v * k + best]);
  }
  return joint;
}

/** The template's regions, area weights and normals (`[V,3]`; quads' diagonals' cross products). */
export function surfaceRegionsOf(model: AtlasModel): SurfaceRegions {
  const X = model.template;
  const faces = model.faces;
  const V = X.length / 3;
  const vertexArea = new Float32Array(V);
  const vertexNormal = new Float32Array(V * 3);
  for (let f = 0; f < faces.length; f += 4) {
    const [a, b, c, d] = [faces[f], faces[f + 1], faces[f + 2], faces[f + 3]];
    const p = [X[c * 3] - X[a * 3], X[c * 3 + 1] - X[a * 3 + 1], X[c * 3 + 2] - X[a * 3 + 2]];
    const q = [X[d * 3] - X[b * 3], X[d * 3 + 1] - X[b * 3 + 1], X[d * 3 + 2] - X[b * 3 + 2]];
    // Half the cross product of a quad's diagonals: its area along its normal.
    const n = [(p[1] * q[2] - p[2] * q[1]) / 2, (p[2] * q[0] - p[0] * q[2]) / 2, (p[0] * q[1] - p[1] * q[0]) / 2];
    const area = Math.hypot(n[0], n[1], n[2]);
    for (const v of [a, b, c, d]) {
      vertexArea[v] += area / 4;
      for (let k = 0; k < 3; k++) vertexNormal[v * 3 + k] += n[k];
    }
  }
  const joints = dominantJoints(model);
  const jointNames = model.meta.joints.map((j) => j.name);
  const vertexRegion = new Uint8Array(V);
  for (let v = 0; v < V; v++) {
    const length = Math.hypot(vertexNormal[v * 3], vertexNormal[v * 3 + 1], vertexNormal[v * 3 + 2]) || 1;
    for (let k = 0; k < 3; k++) vertexNormal[v * 3 + k] /= length;
    const region = regionOfJoint(jointNames[joints[v]] ?? '', vertexNormal[v * 3 + 2] >= 0);
    vertexRegion[v] = REGIONS.indexOf(region);
  }
  return { names: REGIONS, vertexRegion, vertexArea, vertexNormal };
}

/**
 * `[A]` metres the body moves per unit of each skeletal attribute: a bone length's entries' summed
 * displacement per metre; a scale's ln 2 times half the diagonal of the box around the vertices its
 * joint's subtree skins (how far the part's far end moves per log2 unit, to first order).
 */
export function attributeEffects(model: AtlasModel): Float32Array {
  const meta = model.meta;
  const A = meta.skeletalAttributes.length;
  const start = model.tensor('attributes.lengthStart');
  const directions = model.f32('attributes.lengthDirections');
  const joints = dominantJoints(model);
  const X = model.template;
  const effect = new Float32Array(A);
  for (let a = 0; a < A; a++) {
    const attribute = meta.skeletalAttributes[a];
    if (attribute.kind === 'boneLength') {
      for (let e = Number(start[a]); e < Number(start[a + 1]); e++) {
        effect[a] += Math.hypot(directions[e * 3], directions[e * 3 + 1], directions[e * 3 + 2]);
      }
      continue;
    }
    // Parents precede children, so one pass marks the subtree.
    const inside = meta.joints.map(() => false);
    meta.joints.forEach((j, i) => {
      inside[i] = i === attribute.joint || (j.parent >= 0 && inside[j.parent]);
    });
    const low = [Infinity, Infinity, Infinity];
    const high = [-Infinity, -Infinity, -Infinity];
    for (let v = 0; v < joints.length; v++) {
      if (!inside[joints[v]]) continue;
      for (let k = 0; k < 3; k++) {
        low[k] = Math.min(low[k], X[v * 3 + k]);
        high[k] = Math.max(high[k], X[v * 3 + k]);
      }
    }
    const diagonal = low[0] <= high[0] ? Math.hypot(high[0] - low[0], high[1] - low[1], high[2] - low[2]) : 0;
    effect[a] = Math.LN2 * (diagonal / 2);
  }
  return effect;
}

const cache = new WeakMap<AtlasModel, ComponentNames>();

/**
 * The names of `model`'s skeleton and surface components (see {@link nameSkeletonComponents} and
 * {@link nameSurfaceComponents}), computed once per model (~tens of ms for 128 surface components).
 */
export function componentNamesOf(model: AtlasModel): ComponentNames {
  const known = cache.get(model);
  if (known) return known;
  const meta = model.meta;
  const features = meta.skeletalAttributes.map((a) => describeAttribute(a.name, a.kind).feature);
  const skeleton =
    meta.skeletonComponents > 0
      ? nameSkeletonComponents(model.f32('skeleton.basis'), features, attributeEffects(model))
      : [];
  const surface =
    meta.shapeComponents > 0 ? nameSurfaceComponents(model.f32('shape.basis'), surfaceRegionsOf(model)) : [];
  const names = { skeleton, surface };
  cache.set(model, names);
  return names;
}
