/** Appends bytes: unsigned LEB128 varints, little-endian float32 bit patterns. */
export class ByteWriter {
  private bytes: number[] = [];

  /** Appends the low 8 bits of `b`. */
  writeByte(b: number): void {
    this.bytes.push(b & 0xff);
  }

  /** Appends `n` (a non-negative integer) as an unsigned LEB128 varint: 7 bits a byte, low first. */
  writeVarint(n: number): void {
    let v = n;
    while (v >= 0x80) {
      this.bytes.push((v & 0x7f) | 0x80);
      v = Math.floor(v / 128);
    }
    this.bytes.push(v);
  }

  /** Appends a 32-bit pattern (a float32's bits), little-endian. */
  writeBits(bits: number): void {
    for (let k = 0; k < 4; k++) this.bytes.push((bits >>> (8 * k)) & 0xff);
  }

  /** The bytes appended so far. */
  finish(): Uint8Array {
    return Uint8Array.from(this.bytes);
  }
}
