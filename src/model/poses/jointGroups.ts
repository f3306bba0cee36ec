/** A body part's joints, for a joint picker. */
export interface JointGroup {
  /** e.g. `Left arm`. */
  label: string;
  /** Joint indices, in the model's order. */
  joints: number[];
}

const SIDES = [
  ['.L', 'Left'],
  ['.R', 'Right'],
] as const;

/** The part a MakeHuman joint name belongs to (`Trunk` for anything unrecognised). */
function partOf(name: string): string {
  const side = SIDES.find(([suffix]) => name.endsWith(suffix));
  const base = side ? name.slice(0, -2) : name;
  if (/^(neck|head|jaw|eye)/.test(base)) return 'Head and neck';
  if (!side) return 'Trunk';
  if (/^(finger|metacarpal)/.test(base)) return `${side[1]} hand`;
  if (/^(clavicle|shoulder|upperarm|lowerarm|wrist)/.test(base)) return `${side[1]} arm`;
  if (/^(pelvis|upperleg|lowerleg|foot|toes)/.test(base)) return `${side[1]} leg`;
  return 'Trunk';
}

const ORDER = ['Trunk', 'Head and neck', 'Left arm', 'Left hand', 'Right arm', 'Right hand', 'Left leg', 'Right leg'];

/** The joints `names` `[J]` grouped by body part (trunk, head and neck, each arm, hand and leg); every joint in one group. */
export function groupJoints(names: readonly string[]): JointGroup[] {
  const groups = new Map<string, number[]>();
  names.forEach((name, j) => {
    const part = partOf(name);
    groups.set(part, [...(groups.get(part) ?? []), j]);
  });
  return [...groups.entries()]
    .sort(([a], [b]) => ORDER.indexOf(a) - ORDER.indexOf(b))
    .map(([label, joints]) => ({ label, joints }));
}
