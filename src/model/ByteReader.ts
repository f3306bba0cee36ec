import { StateError } from './StateError';

/** Reads what `ByteWriter` wrote; running past the end is a cut-short link. */
export class ByteReader {
  /** The next byte's offset. */
  at = 0;

  /** A reader at the start of `bytes`. */
  constructor(private readonly bytes: Uint8Array) {}

  /** Bytes not read yet. */
  get left(): number {
    return this.bytes.length - this.at;
  }

  /**
   * The next byte.
   * @param what the part being read, named in the error
   * @throws StateError past the end
   */
  readByte(what: string): number {
    if (this.at >= this.bytes.length) {
      throw new StateError(what, 'the link ends here: it was cut short (copy all of it) or damaged');
    }
    return this.bytes[this.at++];
  }

  /** The next unsigned LEB128 varint (at most 5 bytes); throws a StateError naming `what` on a bad one. */
  readVarint(what: string): number {
    let value = 0;
    for (let shift = 0; shift < 35; shift += 7) {
      const b = this.readByte(what);
      value += (b & 0x7f) * 2 ** shift;
      if (b < 0x80) return value;
    }
    throw new StateError(what, 'a number runs on past 5 bytes: the link is damaged');
  }

  /** The next 32-bit pattern, little-endian; throws a StateError naming `what` past the end. */
  readBits(what: string): number {
    let bits = 0;
    for (let k = 0; k < 4; k++) bits |= this.readByte(what) << (8 * k);
    return bits >>> 0;
  }
}
