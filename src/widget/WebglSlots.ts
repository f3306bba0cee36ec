/** A widget holding (or asking for) a WebGL slot: the least recently used one gives its slot up first. */
export interface WebglSlotHolder {
  /** When the widget was last used (loaded, changed, interacted with), `performance.now()` ms. */
  lastUsed(): number;
  /**
   * Gives the slot back now (the widget keeps a still of its last frame and says why), releasing it
   * before returning; `false` where it cannot yet (still building its view).
   */
  yieldSlot(): boolean;
}

/**
 * The page's WebGL fallback renderers, at most `max` alive at once: browsers keep about 16 contexts a
 * page and silently drop the oldest, which would blank a widget without a word. When all are taken, the
 * least recently used widget that can gives its slot to the one asking (LRU); only where none can does
 * the asker wait.
 */
export class WebglSlots {
  private readonly holders = new Map<object, WebglSlotHolder>();
  private readonly waiting: (() => void)[] = [];

  /** @param max the most slots held at once */
  constructor(readonly max: number) {}

  /** Slots held now. */
  get used(): number {
    return this.holders.size;
  }

  /** Whether every slot is held (an asker takes one from the least recently used holder, or waits). */
  get full(): boolean {
    return this.holders.size >= this.max;
  }

  /**
   * A slot for `holder`: a free one, else the least recently used other holder's that can give it up,
   * else, after waiting, the first freed or given up (see {@link WebglSlots.announceYieldable}).
   * @returns a function that gives the slot back (once; later calls do nothing)
   */
  async acquire(holder: WebglSlotHolder): Promise<() => void> {
    while (this.full) {
      // A holder that yields releases its slot before returning: the loop then finds it free.
      if (this.byLastUse(holder).some((h) => h.yieldSlot())) continue;
      await new Promise<void>((resolve) => this.waiting.push(resolve));
    }
    const token = {};
    this.holders.set(token, holder);
    return () => {
      if (!this.holders.delete(token)) return;
      this.waiting.shift()?.();
    };
  }

  /** Tells the askers waiting that a holder can now give its slot up (it finished building its view). */
  announceYieldable(): void {
    for (const wake of this.waiting.splice(0)) wake();
  }

  /** The holders other than `asker`, least recently used first. */
  private byLastUse(asker: WebglSlotHolder): WebglSlotHolder[] {
    return [...this.holders.values()].filter((h) => h !== asker).sort((a, b) => a.lastUsed() - b.lastUsed());
  }
}
