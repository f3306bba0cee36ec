/** Undo/redo over snapshots: steps, the dropped redo tail, no step for an unchanged commit, the limit. */
import { describe, expect, it } from 'vitest';
import { type SnapshotSizes, zeroSnapshot } from '../../src/model/parameterSnapshot';
import { ParameterHistory } from '../../src/ui/state/ParameterHistory';

const sizes: SnapshotSizes = {
  surface: 4,
  skeleton: 2,
  attributeOffsets: 3,
  expression: 2,
  rotations: 6,
  translation: 3,
};
const withSurface = (v: number) => {
  const s = zeroSnapshot(sizes);
  s.surface[0] = v;
  return s;
};

describe('ParameterHistory', () => {
  it('steps back and forward; a commit after an undo drops what was undone', () => {
    const h = new ParameterHistory(withSurface(0));
    expect(h.canUndo).toBe(false);
    expect(h.commit(withSurface(1))).toBe(true);
    expect(h.commit(withSurface(2))).toBe(true);
    expect(h.undo()?.surface[0]).toBe(1);
    expect(h.undo()?.surface[0]).toBe(0);
    expect(h.undo()).toBeNull();
    expect(h.redo()?.surface[0]).toBe(1);
    expect(h.canRedo).toBe(true);
    expect(h.commit(withSurface(5))).toBe(true);
    expect(h.canRedo).toBe(false);
    expect(h.redo()).toBeNull();
    expect(h.undo()?.surface[0]).toBe(1);
  });

  it('adds no step for a snapshot equal to the current one, bit for bit; -0 is a change', () => {
    const h = new ParameterHistory(withSurface(0));
    expect(h.commit(withSurface(0))).toBe(false);
    expect(h.canUndo).toBe(false);
    expect(h.commit(withSurface(-0))).toBe(true);
  });

  it('keeps at most its limit, dropping the oldest', () => {
    const h = new ParameterHistory(withSurface(0), 3);
    for (let v = 1; v <= 5; v++) h.commit(withSurface(v));
    expect(h.undo()?.surface[0]).toBe(4);
    expect(h.undo()?.surface[0]).toBe(3);
    expect(h.undo()).toBeNull();
  });
});
