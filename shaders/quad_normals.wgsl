// Area-weighted vertex normals of a quad mesh: n_v = normalize(Σ_{f ∋ v} (p_c − p_a) × (p_d − p_b)).
// The cross product of a quad's diagonals is twice its vector area, so summing it weights each face
// by its area. Each vertex gathers over its own faces (no atomics); one invocation per vertex.

struct NormalsParams {
  vertexCount: u32,
  _pad0: u32,
  _pad1: u32,
  _pad2: u32,
};

// Group 0: topology, uploaded once per level of detail.
// [F,4] vertex indices of each quad, counter-clockwise seen from outside.
@group(0) @binding(0) var<storage, read> quads: array<vec4<u32>>;
// [V+1] offsets into vertexFaces.
@group(0) @binding(1) var<storage, read> faceOffsets: array<u32>;
// [Σ valence] faces around each vertex.
@group(0) @binding(2) var<storage, read> vertexFaces: array<u32>;
@group(0) @binding(3) var<uniform> params: NormalsParams;

// Group 1: [V,3] positions, tightly packed.
@group(1) @binding(0) var<storage, read> positions: array<f32>;

// Group 2: [V,3] unit normals, tightly packed.
@group(2) @binding(0) var<storage, read_write> normals: array<f32>;

fn position(i: u32) -> vec3<f32> {
  return vec3<f32>(positions[3u * i], positions[3u * i + 1u], positions[3u * i + 2u]);
}

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
  let v = gid.x;
  if (v >= params.vertexCount) {
    return;
  }
  var n = vec3<f32>(0.0);
  for (var k = faceOffsets[v]; k < faceOffsets[v + 1u]; k++) {
    let q = quads[vertexFaces[k]];
    n += cross(position(q.z) - position(q.x), position(q.w) - position(q.y));
  }
  let len = length(n);
  // An isolated or degenerate vertex gets +Y rather than NaN.
  let unit = select(vec3<f32>(0.0, 1.0, 0.0), n / len, len > 1e-20);
  normals[3u * v] = unit.x;
  normals[3u * v + 1u] = unit.y;
  normals[3u * v + 2u] = unit.z;
}
