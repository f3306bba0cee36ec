/** One entry of a parsed table. */
export interface ParsedEntry {
  /** The Rust variant, e.g. `SkinningTransforms`. */
  variant: string;
  /** The declared element type: `F32`, `U32` or `U8`. */
  element: string;
  /** The boundary id. */
  code: number;
  /** The shape its doc states, e.g. `[J,4,4]`. */
  shape: string;
  /** Its `///` lines. */
  doc: string[];
}
/** One parsed `buffer_table!`. */
export interface ParsedTable {
  /** The Rust enum, e.g. `RigBuffer`. */
  name: string;
  /** Its `///` lines. */
  doc: string[];
  /** Its entries in id order. */
  entries: ParsedEntry[];
}
/** Absolute path of wasm/src/buffers.rs. */
export const RUST_TABLES: string;
/** Absolute path of src/kinematics/bufferIds.ts. */
export const TS_TABLES: string;
/** The tables of a `buffers.rs` source; throws on anything it cannot read or that breaks a rule. */
export function parseTables(source: string): ParsedTable[];
/** The TypeScript module for a `buffers.rs` source. */
export function generateBufferIds(source: string): string;
