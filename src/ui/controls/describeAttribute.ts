/** The body-part groups of the customizer, in the order the panel shows them. */
export const GROUPS = [
  { id: 'body', title: 'Whole body' },
  { id: 'torso', title: 'Torso and neck' },
  { id: 'arms', title: 'Arms' },
  { id: 'legs', title: 'Legs and feet' },
  { id: 'hands', title: 'Hands' },
  { id: 'thumb', title: 'Thumbs' },
  { id: 'index', title: 'Index fingers' },
  { id: 'middle', title: 'Middle fingers' },
  { id: 'ring', title: 'Ring fingers' },
  { id: 'pinky', title: 'Little fingers' },
  { id: 'head', title: 'Head and face' },
  { id: 'other', title: 'Other' },
] as const;

/** A group's id (`GROUPS[i].id`). */
export type GroupId = (typeof GROUPS)[number]['id'];

/** Which side of the body a control acts on (the body's own left, +X). */
export type Side = 'left' | 'right' | 'middle';

/** How the customizer presents one skeletal attribute. */
export interface AttributeDescription {
  /** The group it is shown in. */
  group: GroupId;
  /** Human label with its side, e.g. `Left thigh length`. */
  label: string;
  /** The body's side it acts on. */
  side: Side;
  /**
   * What it changes without the side, e.g. `thigh length`: the word the skeleton components are
   * named by ({@link nameSkeletonComponents}).
   */
  feature: string;
}

const FINGERS: Record<string, { group: GroupId; name: string }> = {
  thumb: { group: 'thumb', name: 'thumb' },
  index: { group: 'index', name: 'index finger' },
  middle: { group: 'middle', name: 'middle finger' },
  ring: { group: 'ring', name: 'ring finger' },
  pinky: { group: 'pinky', name: 'little finger' },
};

// The model's words for a finger's segments, as a person would say them (the thumb's "carpal" is the
// bone from the wrist to its first joint).
const FINGER_BONES: Record<string, string> = {
  carpal: 'base bone',
  metacarpal: 'palm bone',
  proximal: 'first segment',
  middle: 'middle segment',
};

// Bone-length attributes by the model's name without its side: group, label and the feature the
// skeleton components are named by.
const LENGTHS: Record<string, { group: GroupId; label: string; feature: string }> = {
  'spine.lower': { group: 'torso', label: 'lower spine length', feature: 'torso length' },
  'spine.middle': { group: 'torso', label: 'middle spine length', feature: 'torso length' },
  'spine.upper': { group: 'torso', label: 'upper spine length', feature: 'torso length' },
  'spine.chest': { group: 'torso', label: 'chest length', feature: 'torso length' },
  'neck.offset': { group: 'torso', label: 'neck base length', feature: 'neck length' },
  'neck.lower': { group: 'torso', label: 'lower neck length', feature: 'neck length' },
  'neck.middle': { group: 'torso', label: 'middle neck length', feature: 'neck length' },
  'neck.upper': { group: 'torso', label: 'upper neck length', feature: 'neck length' },
  'clavicle.offset': { group: 'torso', label: 'collarbone offset', feature: 'shoulder width' },
  clavicle: { group: 'torso', label: 'collarbone length', feature: 'shoulder width' },
  'shoulder.width': { group: 'torso', label: 'shoulder width', feature: 'shoulder width' },
  'hip.width': { group: 'torso', label: 'hip width', feature: 'hip width' },
  'hip.height': { group: 'torso', label: 'hip height', feature: 'hip height' },
  'hip.depth': { group: 'torso', label: 'hip depth', feature: 'hip depth' },
  upperarm: { group: 'arms', label: 'upper arm length', feature: 'upper-arm length' },
  lowerarm: { group: 'arms', label: 'forearm length', feature: 'forearm length' },
  upperleg: { group: 'legs', label: 'thigh length', feature: 'thigh length' },
  lowerleg: { group: 'legs', label: 'lower leg length', feature: 'lower-leg length' },
  foot: { group: 'legs', label: 'foot length', feature: 'foot length' },
};

// Scale attributes by the part they scale.
const SCALES: Record<string, { group: GroupId; label: string; feature: string }> = {
  body: { group: 'body', label: 'body size', feature: 'overall size' },
  head: { group: 'head', label: 'head size', feature: 'head size' },
  hand: { group: 'hands', label: 'hand size', feature: 'hand size' },
  foot: { group: 'legs', label: 'foot size', feature: 'foot size' },
};

const capitalise = (s: string) => s.charAt(0).toUpperCase() + s.slice(1);

/** The side a model name ends in (`.L`, `.R`) and the name without it. */
function splitSide(name: string): { base: string; side: Side } {
  if (name.endsWith('.L')) return { base: name.slice(0, -2), side: 'left' };
  if (name.endsWith('.R')) return { base: name.slice(0, -2), side: 'right' };
  return { base: name, side: 'middle' };
}

function withSide(side: Side, label: string): string {
  return side === 'middle' ? capitalise(label) : `${side === 'left' ? 'Left' : 'Right'} ${label}`;
}

/**
 * How the customizer shows the skeletal attribute `name` (the model's `skeletalAttributes[].name`,
 * e.g. `length.upperleg.L` → group `legs`, `Left thigh length`). Names this table does not know go to
 * the `other` group with their model name spelt out, so that a rebuilt model loses no slider.
 */
export function describeAttribute(name: string, kind: 'scale' | 'boneLength'): AttributeDescription {
  const { base, side } = splitSide(name);
  const [prefix, ...rest] = base.split('.');
  const part = rest.join('.');
  const finger = FINGERS[rest[0]];
  if (kind === 'scale' && prefix === 'scale') {
    if (finger && rest.length === 1) {
      return { group: finger.group, label: withSide(side, `${finger.name} size`), side, feature: 'finger length' };
    }
    const known = SCALES[part];
    if (known) return { group: known.group, label: withSide(side, known.label), side, feature: known.feature };
  }
  if (kind === 'boneLength' && prefix === 'length') {
    const bone = FINGER_BONES[rest[1]];
    if (finger && bone && rest.length === 2) {
      const feature = rest[1] === 'metacarpal' && rest[0] !== 'thumb' ? 'palm length' : 'finger length';
      return { group: finger.group, label: withSide(side, `${finger.name} ${bone} length`), side, feature };
    }
    const known = LENGTHS[part];
    if (known) return { group: known.group, label: withSide(side, known.label), side, feature: known.feature };
  }
  const words = base.split('.').join(' ');
  return { group: 'other', label: withSide(side, words), side, feature: words };
}
