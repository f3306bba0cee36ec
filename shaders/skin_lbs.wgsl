// Linear blend skinning with 8 influences per vertex (supplement §C, eq. for x_i):
// x_i = Σ_k ω_ik G_{j(i,k)} x̃_i. One invocation per vertex.

struct SkinParams {
  vertexCount: u32,
  jointCount: u32,
  _pad0: u32,
  _pad1: u32,
};

// Group 0: skin weights, uploaded once per model and level of detail.
// [V,8] joint index per influence, one byte each: .x holds influences 0..3, .y 4..7, low byte first.
@group(0) @binding(0) var<storage, read> influenceJoints: array<vec2<u32>>;
// [V,8] weights as [V,2] vec4: influences 0..3, then 4..7; largest magnitude first, zeros last.
@group(0) @binding(1) var<storage, read> influenceWeights: array<vec4<f32>>;
@group(0) @binding(2) var<uniform> params: SkinParams;

// Group 1: one body. [V,3] rest positions x̃ (tightly packed, no vec3 padding), changed by a surface,
// expression and correctives; [J] skinning transforms G_j, column-major, changed by skeleton, pose and translation.
@group(1) @binding(0) var<storage, read> restPositions: array<f32>;
@group(1) @binding(1) var<storage, read> skinTransforms: array<mat4x4<f32>>;

// Group 2: output. [V,3] skinned positions, tightly packed, read by the renderer as a vertex buffer.
@group(2) @binding(0) var<storage, read_write> skinnedPositions: array<f32>;

fn jointAt(packed: u32, k: u32) -> u32 {
  return min((packed >> (8u * k)) & 0xffu, params.jointCount - 1u);
}

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
  let i = gid.x;
  if (i >= params.vertexCount) {
    return;
  }
  let joints = influenceJoints[i];
  // Blend the matrices, then transform once. Influences are stored largest weight first with the
  // zero weights last (SkinningPass.uploadInfluences), and most vertices have one to three, so
  // the loop stops at the first zero weight.
  var g = mat4x4<f32>();
  for (var k = 0u; k < 8u; k++) {
    let w = influenceWeights[2u * i + k / 4u][k % 4u];
    if (w == 0.0) {
      break;
    }
    g += skinTransforms[jointAt(select(joints.y, joints.x, k < 4u), k % 4u)] * w;
  }
  let p = vec4<f32>(restPositions[3u * i], restPositions[3u * i + 1u], restPositions[3u * i + 2u], 1.0);
  let x = g * p;
  skinnedPositions[3u * i] = x.x;
  skinnedPositions[3u * i + 1u] = x.y;
  skinnedPositions[3u * i + 2u] = x.z;
}
