// The sparse stage of the pose correctives (paper §3.3): for each vertex some joint's corrective may
// move, rest_v = expressed_v + Σ over its entries k of P_k · h_{g(k)}, with P_k the [3,C] rows of the
// vertex in group g's sparse P_j (mask φ(A_j) folded in) and h_g that group's MLP output. Gathered per
// vertex (vertex-major tables built at load), so no two invocations write one vertex. The vertices no
// corrective touches are copied by the host before this pass.

struct CorrectiveParams {
  // T: vertices with at least one entry.
  touchedCount: u32,
  // C rounded up to a multiple of 4 (P and h are read as vec4 rows, zero-padded).
  paddedWidth: u32,
  _pad0: u32,
  _pad1: u32,
};

// Group 0: the model's corrective tables, uploaded once.
// [T] vertex index of each touched vertex.
@group(0) @binding(0) var<storage, read> touched: array<u32>;
// [T+1] start of each touched vertex's entries.
@group(0) @binding(1) var<storage, read> entryStart: array<u32>;
// [E] (row of P, group) per entry.
@group(0) @binding(2) var<storage, read> entries: array<vec2<u32>>;
// [E,3,C4/4] P rows, row-major, as vec4.
@group(0) @binding(3) var<storage, read> p: array<vec4<f32>>;
@group(0) @binding(4) var<uniform> params: CorrectiveParams;

// Group 1: this body's [G,C4/4] MLP outputs h as vec4 and its [V,3] expressed rest shape.
@group(1) @binding(0) var<storage, read> h: array<vec4<f32>>;
@group(1) @binding(1) var<storage, read> expressed: array<f32>;

// Group 2: [V,3] corrected rest shape X̃ (its untouched vertices already copied from `expressed`).
@group(2) @binding(0) var<storage, read_write> corrected: array<f32>;

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
  let t = gid.x;
  if (t >= params.touchedCount) {
    return;
  }
  let v = touched[t];
  let q = params.paddedWidth / 4u;
  var acc = vec3<f32>(expressed[3u * v], expressed[3u * v + 1u], expressed[3u * v + 2u]);
  for (var e = entryStart[t]; e < entryStart[t + 1u]; e++) {
    let row = entries[e].x * 3u * q;
    let g = entries[e].y * q;
    for (var k = 0u; k < q; k++) {
      let w = h[g + k];
      acc += vec3<f32>(dot(p[row + k], w), dot(p[row + q + k], w), dot(p[row + 2u * q + k], w));
    }
  }
  corrected[3u * v] = acc.x;
  corrected[3u * v + 1u] = acc.y;
  corrected[3u * v + 2u] = acc.z;
}
