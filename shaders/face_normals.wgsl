// Area-weighted quad normals, the first half of the normals stage: a_f = (p_c − p_a) × (p_d − p_b),
// twice the quad's vector area. Computing it once per face (rather than once per face corner in the
// vertex gather) reads each position a quarter as often. One invocation per quad.

struct FaceNormalsParams {
  faceCount: u32,
  _pad0: u32,
  _pad1: u32,
  _pad2: u32,
};

// Group 0: topology, uploaded once per level of detail.
// [F,4] vertex indices of each quad, counter-clockwise seen from outside.
@group(0) @binding(0) var<storage, read> quads: array<vec4<u32>>;
@group(0) @binding(1) var<uniform> params: FaceNormalsParams;

// Group 1: [V,3] mesh vertex positions, tightly packed.
@group(1) @binding(0) var<storage, read> positions: array<f32>;

// Group 2: [F,4] area-weighted face normals (xyz, w unused: 16-byte rows load in one read).
@group(2) @binding(0) var<storage, read_write> faceNormals: array<vec4<f32>>;

fn position(i: u32) -> vec3<f32> {
  return vec3<f32>(positions[3u * i], positions[3u * i + 1u], positions[3u * i + 2u]);
}

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
  let f = gid.x;
  if (f >= params.faceCount) {
    return;
  }
  let q = quads[f];
  faceNormals[f] = vec4<f32>(cross(position(q.z) - position(q.x), position(q.w) - position(q.y)), 0.0);
}
