/**
 * The WebGL fallback's slots (src/widget/WebglSlots.ts): at most `max` held; past that the least
 * recently used holder that can gives its slot up (LRU), and an asker waits only where none can.
 */
import { describe, expect, it } from 'vitest';
import { type WebglSlotHolder, WebglSlots } from '../../src/widget/WebglSlots';

/** A widget stand-in: `canYield` false while it is still building its view. */
class Holder implements WebglSlotHolder {
  release: (() => void) | null = null;
  yielded = 0;
  constructor(
    public used: number,
    public canYield = true,
  ) {}
  lastUsed(): number {
    return this.used;
  }
  yieldSlot(): boolean {
    if (!this.canYield || !this.release) return false;
    this.yielded++;
    this.release();
    this.release = null;
    return true;
  }
  async take(slots: WebglSlots): Promise<void> {
    this.release = await slots.acquire(this);
  }
}

describe('WebglSlots', () => {
  it('hands out max slots, then takes the least recently used holder’s', async () => {
    const slots = new WebglSlots(3);
    const holders = [new Holder(30), new Holder(10), new Holder(20)];
    for (const h of holders) await h.take(slots);
    expect(slots.used).toBe(3);
    expect(slots.full).toBe(true);
    const late = new Holder(40);
    await late.take(slots);
    expect(holders.map((h) => h.yielded)).toEqual([0, 1, 0]);
    expect(slots.used).toBe(3);
    // The next asker takes the then least recent: used at 20.
    await new Holder(50).take(slots);
    expect(holders.map((h) => h.yielded)).toEqual([0, 1, 1]);
    expect(slots.used).toBe(3);
  });

  it('skips holders that cannot yield, and waits where none can, until a slot is given back', async () => {
    const slots = new WebglSlots(2);
    const building = new Holder(1, false);
    const ready = new Holder(2);
    await building.take(slots);
    await ready.take(slots);
    await new Holder(3, false).take(slots);
    expect([building.yielded, ready.yielded]).toEqual([0, 1]);
    const waiter = new Holder(4);
    let got = false;
    const taking = waiter.take(slots).then(() => {
      got = true;
    });
    await Promise.resolve();
    expect(got).toBe(false);
    building.release?.();
    // A second call of the same release gives nothing more back.
    building.release?.();
    await taking;
    expect(got).toBe(true);
    expect(slots.used).toBe(2);
  });

  it('wakes a waiting asker when a holder finishes building, and takes that one’s slot', async () => {
    const slots = new WebglSlots(1);
    const building = new Holder(1, false);
    await building.take(slots);
    const asker = new Holder(2);
    let got = false;
    const taking = asker.take(slots).then(() => {
      got = true;
    });
    await Promise.resolve();
    expect(got).toBe(false);
    building.canYield = true;
    slots.announceYieldable();
    await taking;
    expect([got, building.yielded, slots.used]).toEqual([true, 1, 1]);
  });
});
