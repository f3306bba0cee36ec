// Adds a linear blend shape basis to the vertices it touches (paper eq. 1 terms B^s and B^f):
// out_{rows[k]} += Σ_n c_n · basis_n[k]. A dense basis lists every vertex in `rows`; a sparse one
// (expressions: the face only) lists its own. Rows are distinct, so threads never write the same
// vertex. One invocation per row.

struct BlendParams {
  rowCount: u32,
  // N4: the component count N rounded up to a multiple of 4.
  coefficientSlots: u32,
  _pad0: u32,
  _pad1: u32,
};

// Group 0: the basis, uploaded once per model.
// [K, 3, N4] basis vectors, vertex-major, as vec4s: row k's axis-a offsets of components 4q..4q+3
// at (3k + a)·N4/4 + q, zeros past N.
@group(0) @binding(0) var<storage, read> basis: array<vec4<f32>>;
// [K] vertex index of each row.
@group(0) @binding(1) var<storage, read> rows: array<u32>;
@group(0) @binding(2) var<uniform> params: BlendParams;

// Group 1: [N4/4] coefficients (β^s or β^f) as vec4s, zeros past N, per parameter change.
@group(1) @binding(0) var<storage, read> coefficients: array<vec4<f32>>;

// Group 2: [V,3] vertices, tightly packed, updated in place.
@group(2) @binding(0) var<storage, read_write> vertices: array<f32>;

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
  let k = gid.x;
  if (k >= params.rowCount) {
    return;
  }
  var d = vec3<f32>(0.0);
  let quads = params.coefficientSlots / 4u;
  let at = 3u * k * quads;
  for (var q = 0u; q < quads; q++) {
    let c = coefficients[q];
    // Zero coefficients are the common case (unused components); skipping them saves the reads.
    if (any(c != vec4<f32>(0.0))) {
      d += vec3<f32>(dot(basis[at + q], c), dot(basis[at + quads + q], c), dot(basis[at + 2u * quads + q], c));
    }
  }
  let v = rows[k];
  vertices[3u * v] += d.x;
  vertices[3u * v + 1u] += d.y;
  vertices[3u * v + 2u] += d.z;
}
