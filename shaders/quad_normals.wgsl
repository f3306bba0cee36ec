// Area-weighted vertex normals of a quad mesh: n_v = normalize(Σ_{f ∋ v} (p_c − p_a) × (p_d − p_b)).
// The cross product of a quad's diagonals is twice its vector area, so summing it weights each face
// by its area. Also expands positions to render vertices: texture seams split a mesh vertex into
// several render vertices, which share its position and its normal. Each render vertex gathers over
// its mesh vertex's faces (no atomics); one invocation per render vertex.

struct NormalsParams {
  renderCount: u32,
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
// [R] mesh vertex of each render vertex.
@group(0) @binding(3) var<storage, read> renderVertices: array<u32>;
@group(0) @binding(4) var<uniform> params: NormalsParams;

// Group 1: [V,3] mesh vertex positions, tightly packed.
@group(1) @binding(0) var<storage, read> positions: array<f32>;

// Group 2: [R,3] render positions and [R,3] unit normals, tightly packed: the vertex buffers drawn.
@group(2) @binding(0) var<storage, read_write> outPositions: array<f32>;
@group(2) @binding(1) var<storage, read_write> outNormals: array<f32>;

fn position(i: u32) -> vec3<f32> {
  return vec3<f32>(positions[3u * i], positions[3u * i + 1u], positions[3u * i + 2u]);
}

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
  let r = gid.x;
  if (r >= params.renderCount) {
    return;
  }
  let v = renderVertices[r];
  var n = vec3<f32>(0.0);
  for (var k = faceOffsets[v]; k < faceOffsets[v + 1u]; k++) {
    let q = quads[vertexFaces[k]];
    n += cross(position(q.z) - position(q.x), position(q.w) - position(q.y));
  }
  let len = length(n);
  // An isolated or degenerate vertex gets +Y rather than NaN.
  let unit = select(vec3<f32>(0.0, 1.0, 0.0), n / len, len > 1e-20);
  let p = position(v);
  outPositions[3u * r] = p.x;
  outPositions[3u * r + 1u] = p.y;
  outPositions[3u * r + 2u] = p.z;
  outNormals[3u * r] = unit.x;
  outNormals[3u * r + 1u] = unit.y;
  outNormals[3u * r + 2u] = unit.z;
}
