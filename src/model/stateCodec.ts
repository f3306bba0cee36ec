import { ByteReader } from './ByteReader';
import { ByteWriter } from './ByteWriter';
import { crc32 } from './crc32';
import { LEVEL_NAMES, type LevelName } from './lod';
import { type ParameterSnapshot, SNAPSHOT_GROUPS, type SnapshotSizes, zeroSnapshot } from './parameterSnapshot';
import { StateError } from './StateError';

/**
 * The newest share-link format, which {@link encodeStateToken} writes for a state with a camera:
 * version 1 and an optional part (the camera). A state without one is written as version 1, byte for
 * byte as before, and {@link decodeStateToken} reads both.
 */
export const STATE_TOKEN_VERSION = 2;
/** The first share-link format: the parameters and the level, nothing optional. */
const BODY_ONLY_VERSION = 1;

/** Where the viewer's camera is and what it looks at. */
export interface CameraView {
  /** `[3]` the camera's position x, y, z, metres, world (+Y up, the body facing +Z). */
  position: [number, number, number];
  /** `[3]` the point it looks at and orbits about, metres, world. */
  target: [number, number, number];
}

/** What a share link holds: every parameter and the view state worth keeping. */
export interface SharedState {
  /** The parameters, bit for bit. */
  parameters: ParameterSnapshot;
  /** The level of detail drawn. */
  level: LevelName;
  /** The camera (float32, bit for bit), where the link holds one. */
  camera?: CameraView;
}

/** Bit of the optional part's flags byte that says a camera follows. */
const HAS_CAMERA = 1;
/** No camera coordinate is farther than this from the origin, metres: a larger one is a damaged link. */
const CAMERA_RANGE = 1000;

/**
 * Checks a camera read from a link or a file: finite, within {@link CAMERA_RANGE} and not looking at
 * its own position.
 * @throws StateError naming `field` and the coordinate
 */
export function checkCameraView(camera: CameraView, field = 'camera'): CameraView {
  for (const key of ['position', 'target'] as const) {
    camera[key].forEach((v, i) => {
      if (!Number.isFinite(v) || Math.abs(v) > CAMERA_RANGE) {
        throw new StateError(`${field}.${key}[${i}]`, `${v} is not a coordinate within ±${CAMERA_RANGE} m`);
      }
    });
  }
  if (camera.position.every((v, i) => v === camera.target[i])) {
    throw new StateError(field, 'the camera is where it looks: no direction to look in');
  }
  return camera;
}

const BASE64URL = 'ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_';

/** `bytes` as base64url without padding (RFC 4648 §5). */
export function toBase64Url(bytes: Uint8Array): string {
  let out = '';
  for (let i = 0; i < bytes.length; i += 3) {
    const n = (bytes[i] << 16) | ((bytes[i + 1] ?? 0) << 8) | (bytes[i + 2] ?? 0);
    const chars = Math.min(4, Math.ceil(((bytes.length - i) * 8) / 6));
    for (let k = 0; k < chars; k++) out += BASE64URL[(n >> (18 - 6 * k)) & 63];
  }
  return out;
}

/**
 * The bytes of unpadded base64url `text`.
 * @throws StateError on a character outside the alphabet or a length no byte string has
 */
export function fromBase64Url(text: string): Uint8Array {
  if (text.length % 4 === 1) throw new StateError('data', `${text.length} characters is no whole number of bytes`);
  const bytes = new Uint8Array(Math.floor((text.length * 6) / 8));
  let bits = 0;
  let value = 0;
  let at = 0;
  for (let i = 0; i < text.length; i++) {
    const v = BASE64URL.indexOf(text[i]);
    if (v < 0) throw new StateError('data', `character ${JSON.stringify(text[i])} at ${i} is not base64url`);
    value = ((value << 6) | v) & 0xffffff;
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      bytes[at++] = (value >> bits) & 0xff;
    }
  }
  // The last character's unused low bits must be zero, else two texts would give the same bytes and a
  // changed character there would go unnoticed.
  if (value & ((1 << bits) - 1))
    throw new StateError('data', 'the last character has stray bits: the link was cut short or damaged');
  return bytes;
}

const LIST = 0;
const MASK = 1;

/**
 * The share token of `state`: `1.` and base64url of, in order, the level's index (a byte), the six group
 * sizes (varints), per group the non-zero entries (a varint `count·2 + mode`; mode 0 lists each index as
 * a varint gap from the last, mode 1 a bitmask of the group's size rounded up to whole bytes,
 * least-significant bit first; whichever is shorter; then the `count` float32 bit patterns, little-endian),
 * and a CRC-32 of all that (4 bytes, little-endian). An entry is non-zero when its bits are: `-0` is kept.
 * With a camera the token is `2.`: the same, then before the CRC a flags byte (bit 0: a camera follows)
 * and the camera's position and target as six float32 bit patterns (x, y, z each), little-endian.
 */
export function encodeStateToken(state: SharedState): string {
  const out = new ByteWriter();
  out.writeByte(LEVEL_NAMES.indexOf(state.level));
  for (const group of SNAPSHOT_GROUPS) out.writeVarint(state.parameters[group].length);
  for (const group of SNAPSHOT_GROUPS) {
    const values = state.parameters[group];
    const bits = new Uint32Array(values.buffer, values.byteOffset, values.length);
    const indices: number[] = [];
    for (let i = 0; i < bits.length; i++) if (bits[i] !== 0) indices.push(i);
    const gaps = indices.map((i, k) => i - (k === 0 ? 0 : indices[k - 1] + 1));
    const listBytes = gaps.reduce((sum, g) => sum + (g < 0x80 ? 1 : g < 0x4000 ? 2 : 3), 0);
    const mode = listBytes <= Math.ceil(bits.length / 8) ? LIST : MASK;
    out.writeVarint(indices.length * 2 + mode);
    if (mode === LIST) {
      for (const g of gaps) out.writeVarint(g);
    } else {
      const mask = new Uint8Array(Math.ceil(bits.length / 8));
      for (const i of indices) mask[i >> 3] |= 1 << (i & 7);
      for (const b of mask) out.writeByte(b);
    }
    for (const i of indices) out.writeBits(bits[i]);
  }
  if (state.camera) {
    out.writeByte(HAS_CAMERA);
    const xyz = new Float32Array([...state.camera.position, ...state.camera.target]);
    for (const b of new Uint32Array(xyz.buffer)) out.writeBits(b);
  }
  const body = out.finish();
  const sum = crc32(body);
  const whole = new Uint8Array(body.length + 4);
  whole.set(body);
  new DataView(whole.buffer).setUint32(body.length, sum, true);
  return `${state.camera ? STATE_TOKEN_VERSION : BODY_ONLY_VERSION}.${toBase64Url(whole)}`;
}

/** Reads one group's non-zero entries into `target`; throws on an index past its end or a non-finite value. */
function readGroup(input: ByteReader, group: string, target: Float32Array): void {
  const header = input.readVarint(group);
  const count = Math.floor(header / 2);
  if (count > target.length) throw new StateError(group, `${count} entries, the group has ${target.length}`);
  const indices: number[] = [];
  if (header % 2 === LIST) {
    let next = 0;
    for (let k = 0; k < count; k++) {
      const i = next + input.readVarint(group);
      if (i >= target.length)
        throw new StateError(group, `index ${i} is out of range (the group has ${target.length})`);
      indices.push(i);
      next = i + 1;
    }
  } else {
    for (let byte = 0; byte < Math.ceil(target.length / 8); byte++) {
      const b = input.readByte(group);
      for (let k = 0; k < 8; k++) {
        if (!(b & (1 << k))) continue;
        const i = byte * 8 + k;
        if (i >= target.length)
          throw new StateError(group, `index ${i} is out of range (the group has ${target.length})`);
        indices.push(i);
      }
    }
    if (indices.length !== count) throw new StateError(group, `the mask marks ${indices.length} entries, not ${count}`);
  }
  const bits = new Uint32Array(target.buffer, target.byteOffset, target.length);
  for (const i of indices) {
    bits[i] = input.readBits(group);
    if (!Number.isFinite(target[i])) throw new StateError(`${group}[${i}]`, `${target[i]} is not a finite number`);
  }
}

/** Version 2's optional part: the flags byte and what it says follows. */
function readOptional(input: ByteReader): Pick<SharedState, 'camera'> {
  const flags = input.readByte('camera');
  if (flags & ~HAS_CAMERA) throw new StateError('data', `optional parts ${flags} are unknown to this app`);
  if (!(flags & HAS_CAMERA)) return {};
  const bits = new Uint32Array(6);
  for (let i = 0; i < 6; i++) bits[i] = input.readBits('camera');
  const xyz = Array.from(new Float32Array(bits.buffer));
  const camera: CameraView = { position: [xyz[0], xyz[1], xyz[2]], target: [xyz[3], xyz[4], xyz[5]] };
  return { camera: checkCameraView(camera) };
}

/** The body of {@link decodeStateToken} once the version is known: every check but the checksum's. */
function readState(input: ByteReader, sizes: SnapshotSizes, version: number): SharedState {
  const levelIndex = input.readByte('level');
  const level = LEVEL_NAMES[levelIndex];
  if (level === undefined) throw new StateError('level', `level ${levelIndex} is unknown (${LEVEL_NAMES.join(', ')})`);
  for (const group of SNAPSHOT_GROUPS) {
    const n = input.readVarint('sizes');
    if (n !== sizes[group]) {
      throw new StateError(
        group,
        `the link has ${n} values, this model ${sizes[group]}: it was made for another model`,
      );
    }
  }
  const parameters = zeroSnapshot(sizes);
  for (const group of SNAPSHOT_GROUPS) readGroup(input, group, parameters[group]);
  const optional = version >= 2 ? readOptional(input) : {};
  if (input.left < 4)
    throw new StateError('checksum', 'the link ends here: it was cut short (copy all of it) or damaged');
  if (input.left > 4) throw new StateError('data', `${input.left - 4} bytes too many after the parameters`);
  return { parameters, level, ...optional };
}

/**
 * The state in a token that {@link encodeStateToken} wrote, for a model of `sizes`, with every bit as it
 * was written. Checks everything before returning, so a rejected token changes nothing.
 * @throws StateError naming the problem: no or an unknown version, a character outside base64url, a
 * link cut short, a damaged one (the checksum), a model of other sizes, an index out of range, a
 * non-finite value, a camera out of range or looking at itself
 */
export function decodeStateToken(token: string, sizes: SnapshotSizes): SharedState {
  const dot = token.indexOf('.');
  if (dot < 0) throw new StateError('', 'not a body state (expected "<version>.<data>")');
  const version = token.slice(0, dot);
  if (version !== String(BODY_ONLY_VERSION) && version !== String(STATE_TOKEN_VERSION)) {
    throw new StateError(
      'version',
      `state version ${JSON.stringify(version)} is unknown; this app reads versions ${BODY_ONLY_VERSION} and ${STATE_TOKEN_VERSION}`,
    );
  }
  const bytes = fromBase64Url(token.slice(dot + 1));
  const input = new ByteReader(bytes);
  const damaged = () =>
    bytes.length >= 4 &&
    crc32(bytes.subarray(0, bytes.length - 4)) !== new DataView(bytes.buffer).getUint32(bytes.length - 4, true);
  let state: SharedState;
  try {
    state = readState(input, sizes, Number(version));
  } catch (error) {
    // A changed character shows first as whatever it broke; say so only where the checksum confirms
    // that the token is intact (a crafted one), else call it damaged.
    const cutShort = error instanceof StateError && /cut short/.test(error.message);
    if (!cutShort && damaged()) throw new StateError('checksum', 'the link is damaged (a character was changed)');
    throw error;
  }
  if (damaged()) throw new StateError('checksum', 'the link is damaged (a character was changed)');
  return state;
}
