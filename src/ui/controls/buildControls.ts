import type { BodyParameters } from '../../model/BodyParameters';
import type { ModelMeta } from '../../model/modelMeta';
import { describeAttribute, GROUPS, type GroupId, type Side } from './describeAttribute';
import type { ComponentNames } from './modelComponentNames';

/** The parameter group a control edits. */
export type ControlKind = 'skeleton' | 'attribute' | 'surface' | 'expression';

/**
 * How a slider shows a value: `cm` a bone length (metres in the model), `%` a scale (log2 in the
 * model, shown as a percentage of the template's size), `σ` a PCA coefficient, `weight` an expression
 * (0–1 in the model, shown as 0–100 %).
 */
export type ControlUnit = 'cm' | '%' | 'σ' | 'weight';

/** One slider of the customizer. */
export interface Control {
  /** Unique key, `kind:modelName`. */
  id: string;
  /** The parameter group it edits. */
  kind: ControlKind;
  /** Its index in that group (`BodyParameters` arrays). */
  index: number;
  /** The model's name: `length.upperleg.L`, `skeleton.0`, `surface.3`, `jawOpen`. */
  modelName: string;
  /** The label people read, unique over every control, e.g. `Left thigh length`. */
  label: string;
  /** The body-part group it is shown in. */
  group: GroupId;
  /** The side it acts on. */
  side: Side;
  /** Index of its left/right twin in the same kind, or `null` where it has none. */
  mirror: number | null;
  /** How the slider shows the value. */
  unit: ControlUnit;
  /** Lowest value, model units. */
  min: number;
  /** Highest value, model units. */
  max: number;
  /** Shown only when the group's "more" expander is open (surface components past the 16th). */
  extra: boolean;
  /** It changes bone lengths (skeleton components and attributes): the overlay highlights them. */
  movesSkeleton: boolean;
}

/** Surface components shown before the expander. */
export const SHOWN_SURFACE_COMPONENTS = 16;
/** PCA sliders span ±3 standard deviations. */
const PCA_RANGE = 3;

const capitalise = (s: string) => s.charAt(0).toUpperCase() + s.slice(1);

/**
 * An ARKit expression name as words, its side first: `browDownLeft` → `Left brow down`, `jawOpen` →
 * `Jaw open`.
 */
export function expressionLabel(name: string): string {
  const side = /(Left|Right)$/.exec(name)?.[1];
  const base = side ? name.slice(0, -side.length) : name;
  const words = base.replace(/([a-z])([A-Z])/g, '$1 $2').toLowerCase();
  return side ? `${side} ${words}` : capitalise(words);
}

/** The twin of an ARKit name (`…Left` ↔ `…Right`), or `null`. */
function mirroredExpression(name: string): string | null {
  if (name.endsWith('Left')) return `${name.slice(0, -4)}Right`;
  if (name.endsWith('Right')) return `${name.slice(0, -5)}Left`;
  return null;
}

/**
 * Every slider of the customizer for a model: its skeleton components (named by `names`), its skeletal
 * attributes (grouped by body part with human labels), its surface components (the first 16 shown, the
 * rest `extra`) and its expressions. Labels are unique: a component whose name repeats another
 * control's label gets its kind after it, `head size (skeleton)`.
 */
export function buildControls(meta: ModelMeta, names: ComponentNames): Control[] {
  const controls: Control[] = [];
  const none = { mirror: null, side: 'middle' as const, extra: false };
  for (let i = 0; i < meta.skeletonComponents; i++) {
    const label = capitalise(names.skeleton[i] ?? `skeleton component ${i + 1}`);
    controls.push({
      ...none,
      id: `skeleton:skeleton.${i}`,
      kind: 'skeleton',
      index: i,
      modelName: `skeleton.${i}`,
      label,
      group: 'body',
      unit: 'σ',
      min: -PCA_RANGE,
      max: PCA_RANGE,
      movesSkeleton: true,
    });
  }
  meta.skeletalAttributes.forEach((a, i) => {
    const d = describeAttribute(a.name, a.kind);
    controls.push({
      id: `attribute:${a.name}`,
      kind: 'attribute',
      index: i,
      modelName: a.name,
      label: d.label,
      group: d.group,
      side: d.side,
      mirror: a.mirror !== i ? a.mirror : null,
      unit: a.kind === 'scale' ? '%' : 'cm',
      min: a.min,
      max: a.max,
      extra: false,
      movesSkeleton: true,
    });
  });
  for (let i = 0; i < meta.shapeComponents; i++) {
    controls.push({
      ...none,
      id: `surface:surface.${i}`,
      kind: 'surface',
      index: i,
      modelName: `surface.${i}`,
      label: capitalise(names.surface[i] ?? `surface component ${i + 1}`),
      group: 'body',
      unit: 'σ',
      min: -PCA_RANGE,
      max: PCA_RANGE,
      extra: i >= SHOWN_SURFACE_COMPONENTS,
      movesSkeleton: false,
    });
  }
  const expressionIndex = new Map(meta.expressions.map((e, i) => [e, i]));
  meta.expressions.forEach((name, i) => {
    const twin = mirroredExpression(name);
    const mirror = twin === null ? undefined : expressionIndex.get(twin);
    controls.push({
      id: `expression:${name}`,
      kind: 'expression',
      index: i,
      modelName: name,
      label: expressionLabel(name),
      group: 'head',
      side: name.endsWith('Left') ? 'left' : name.endsWith('Right') ? 'right' : 'middle',
      mirror: mirror ?? null,
      unit: 'weight',
      min: 0,
      max: 1,
      extra: false,
      movesSkeleton: false,
    });
  });
  const taken = new Set(controls.filter((c) => c.kind === 'attribute' || c.kind === 'expression').map((c) => c.label));
  for (const c of controls) {
    if (c.kind !== 'skeleton' && c.kind !== 'surface') continue;
    if (taken.has(c.label)) c.label = `${c.label} (${c.kind})`;
    taken.add(c.label);
  }
  return controls;
}

/** The controls of each group, in {@link GROUPS} order, empty groups left out. */
export function groupControls(controls: readonly Control[]): { id: GroupId; title: string; controls: Control[] }[] {
  return GROUPS.map((g) => ({ ...g, controls: controls.filter((c) => c.group === g.id) })).filter(
    (g) => g.controls.length > 0,
  );
}

/**
 * Whether `control` matches a search: every word of `query` (case-insensitive) is in its label or its
 * model name. An empty query matches everything.
 */
export function matchesSearch(control: Control, query: string): boolean {
  const words = query.toLowerCase().split(/\s+/).filter(Boolean);
  const text = `${control.label} ${control.modelName}`.toLowerCase();
  return words.every((w) => text.includes(w));
}

/** The control's value in model units, read from `params`. */
export function readControl(params: BodyParameters, control: Control): number {
  const arrays = {
    skeleton: params.skeleton,
    attribute: params.attributeOffsets,
    surface: params.surface,
    expression: params.expression,
  };
  return arrays[control.kind][control.index];
}

/**
 * Sets the control's parameter to `value` (model units) and, where `linked` and it has a twin, the
 * twin's to the same value. Throws `ParameterError` (from the setters) before changing anything on a
 * value that is not a finite number.
 */
export function writeControl(params: BodyParameters, control: Control, value: number, linked: boolean): void {
  const set = (i: number) => {
    if (control.kind === 'skeleton') params.setSkeleton(i, value);
    else if (control.kind === 'attribute') params.setAttributeOffset(i, value);
    else if (control.kind === 'surface') params.setSurface(i, value);
    else params.setExpression(i, value);
  };
  set(control.index);
  if (linked && control.mirror !== null) set(control.mirror);
}

/** Converts between model units and what a control's slider shows. */
export const units: Record<
  ControlUnit,
  { toSlider(v: number): number; fromSlider(s: number): number; format(s: number): string }
> = {
  cm: { toSlider: (v) => v * 100, fromSlider: (s) => s / 100, format: (s) => `${s > 0 ? '+' : ''}${s.toFixed(1)} cm` },
  '%': { toSlider: (v) => 100 * 2 ** v, fromSlider: (s) => Math.log2(s / 100), format: (s) => `${s.toFixed(1)} %` },
  σ: { toSlider: (v) => v, fromSlider: (s) => s, format: (s) => `${s > 0 ? '+' : ''}${s.toFixed(2)} σ` },
  weight: { toSlider: (v) => v * 100, fromSlider: (s) => s / 100, format: (s) => `${s.toFixed(0)} %` },
};
