// Adds a linear blend shape basis to the vertices it touches (paper eq. 1 terms B^s, B^f, B^p):
// out_{rows[k]} += Σ_n c_n · basis_n[k]. A dense basis lists every vertex in `rows`; a sparse one
// (expressions: the face only) lists its own. Rows are distinct, so threads never write the same
// vertex. One invocation per row.

struct BlendParams {
  rowCount: u32,
  componentCount: u32,
  _pad0: u32,
  _pad1: u32,
};

// Group 0: the basis, uploaded once per model.
// [N, K, 3] basis vectors, component-major: component n's offsets of row k at (n·K + k)·3.
@group(0) @binding(0) var<storage, read> basis: array<f32>;
// [K] vertex index of each row.
@group(0) @binding(1) var<storage, read> rows: array<u32>;
@group(0) @binding(2) var<uniform> params: BlendParams;

// Group 1: [N] coefficients (β^s, β^f, or corrective features), per parameter change.
@group(1) @binding(0) var<storage, read> coefficients: array<f32>;

// Group 2: [V,3] vertices, tightly packed, updated in place.
@group(2) @binding(0) var<storage, read_write> vertices: array<f32>;

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
  let k = gid.x;
  if (k >= params.rowCount) {
    return;
  }
  var d = vec3<f32>(0.0);
  let stride = params.rowCount * 3u;
  for (var n = 0u; n < params.componentCount; n++) {
    let c = coefficients[n];
    // Zero coefficients are the common case (unused components); skipping them saves the reads.
    if (c != 0.0) {
      let at = n * stride + 3u * k;
      d += c * vec3<f32>(basis[at], basis[at + 1u], basis[at + 2u]);
    }
  }
  let v = rows[k];
  vertices[3u * v] += d.x;
  vertices[3u * v + 1u] += d.y;
  vertices[3u * v + 2u] += d.z;
}
