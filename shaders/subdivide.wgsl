// One subdivision step as a sparse stencil matrix (CSR): out_r = Σ_k w_k in_{col_k}. Catmull-Clark
// is linear in the control points, so rest geometry at a finer level of detail is this product.
// One invocation per output vertex.

struct SubdivideParams {
  rowCount: u32,
  _pad0: u32,
  _pad1: u32,
  _pad2: u32,
};

// Group 0: the stencil of one level, uploaded once.
// [R+1] row offsets into cols/weights.
@group(0) @binding(0) var<storage, read> rowOffsets: array<u32>;
// [nnz] source vertex of each stencil entry.
@group(0) @binding(1) var<storage, read> cols: array<u32>;
// [nnz] weight of each stencil entry.
@group(0) @binding(2) var<storage, read> weights: array<f32>;
@group(0) @binding(3) var<uniform> params: SubdivideParams;

// Group 1: [Vin,3] coarse positions, tightly packed.
@group(1) @binding(0) var<storage, read> coarse: array<f32>;

// Group 2: [R,3] fine positions, tightly packed.
@group(2) @binding(0) var<storage, read_write> fine: array<f32>;

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
  let r = gid.x;
  if (r >= params.rowCount) {
    return;
  }
  var p = vec3<f32>(0.0);
  for (var k = rowOffsets[r]; k < rowOffsets[r + 1u]; k++) {
    let c = cols[k];
    p += weights[k] * vec3<f32>(coarse[3u * c], coarse[3u * c + 1u], coarse[3u * c + 2u]);
  }
  fine[3u * r] = p.x;
  fine[3u * r + 1u] = p.y;
  fine[3u * r + 2u] = p.z;
}
