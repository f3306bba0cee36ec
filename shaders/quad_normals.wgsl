// Vertex normals of a quad mesh, the second half of the normals stage, and the drawn vertex buffers:
// n_v = normalize(Σ_{f ∋ v} a_f) over the area-weighted face normals of face_normals.wgsl. Also
// expands positions to render vertices: texture seams split a mesh vertex into several render
// vertices, which share its position and its normal. Each render vertex gathers over its mesh
// vertex's faces (no atomics); one invocation per render vertex.

struct NormalsParams {
  renderCount: u32,
  _pad0: u32,
  _pad1: u32,
  _pad2: u32,
};

// Group 0: topology, uploaded once per level of detail.
// [V+1] offsets into vertexFaces.
@group(0) @binding(0) var<storage, read> faceOffsets: array<u32>;
// [Σ valence] faces around each vertex.
@group(0) @binding(1) var<storage, read> vertexFaces: array<u32>;
// [R] mesh vertex of each render vertex.
@group(0) @binding(2) var<storage, read> renderVertices: array<u32>;
@group(0) @binding(3) var<uniform> params: NormalsParams;

// Group 1: [V,3] mesh vertex positions, tightly packed; [F,4] area-weighted face normals.
@group(1) @binding(0) var<storage, read> positions: array<f32>;
@group(1) @binding(1) var<storage, read> faceNormals: array<vec4<f32>>;

// Group 2: [R,3] render positions and [R,3] unit normals, tightly packed: the vertex buffers drawn.
@group(2) @binding(0) var<storage, read_write> outPositions: array<f32>;
@group(2) @binding(1) var<storage, read_write> outNormals: array<f32>;

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
  let r = gid.x;
  if (r >= params.renderCount) {
    return;
  }
  let v = renderVertices[r];
  var n = vec3<f32>(0.0);
  for (var k = faceOffsets[v]; k < faceOffsets[v + 1u]; k++) {
    n += faceNormals[vertexFaces[k]].xyz;
  }
  let len = length(n);
  // An isolated or degenerate vertex gets +Y rather than NaN.
  let unit = select(vec3<f32>(0.0, 1.0, 0.0), n / len, len > 1e-20);
  outPositions[3u * r] = positions[3u * v];
  outPositions[3u * r + 1u] = positions[3u * v + 1u];
  outPositions[3u * r + 2u] = positions[3u * v + 2u];
  outNormals[3u * r] = unit.x;
  outNormals[3u * r + 1u] = unit.y;
  outNormals[3u * r + 2u] = unit.z;
}
