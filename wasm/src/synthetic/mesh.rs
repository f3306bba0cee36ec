//! Synthetic meshes: a base level scattered around the skeleton's joints and finer levels made by a
//! stencil, with the real model's sizes but not its geometry.

use super::Lcg;
use crate::mesh::{BufferMut, Mesh, MeshBuffer, MeshSizes};
use crate::skin::MAX_INFLUENCES;

/// An owned synthetic mesh.
#[derive(Debug, Clone)]
pub struct SyntheticMesh {
    /// Sizes.
    pub sizes: MeshSizes,
    /// `[V,3]` (empty for a subdivided level)
    pub template: Vec<f32>,
    /// `[S,V,3]`
    pub surface_basis: Vec<f32>,
    /// `[E,Ve,3]`
    pub expression_basis: Vec<f32>,
    /// `[Ve]`
    pub expression_indices: Vec<u32>,
    /// `[V,8]`
    pub skin_joints: Vec<u8>,
    /// `[V,8]`
    pub skin_weights: Vec<f32>,
    /// `[F,4]`
    pub faces: Vec<u32>,
    /// `[V+1]` stencil rows of a subdivided level (empty at the base)
    pub stencil_row_offsets: Vec<u32>,
    /// `[nnz]`
    pub stencil_cols: Vec<u32>,
    /// `[nnz]`
    pub stencil_weights: Vec<f32>,
}

/// Quads of a strip of rows `row` vertices wide over `v` vertices (about one quad per vertex, with
/// nearby indices, so memory access resembles a real mesh's).
fn strip_quads(v: usize) -> Vec<u32> {
    let row = 64.min(v.saturating_sub(2)).max(1);
    (0..v.saturating_sub(row + 1))
        .flat_map(|i| [i, i + 1, i + row + 1, i + row].map(|x| x as u32))
        .collect()
}

/// A base mesh of `vertex_count` points scattered around `joint_positions` (`[J,3]`), each skinned to
/// its own joint by construction, its parent and up to six random others, with `shapes` surface
/// components and `expressions` components on the last tenth of the vertices.
pub fn mesh(
    joint_positions: &[f32],
    parents: &[i32],
    vertex_count: usize,
    shapes: usize,
    expressions: usize,
    seed: u64,
) -> SyntheticMesh {
    let mut rng = Lcg(seed);
    let j_count = parents.len();
    let v = vertex_count;
    let mut template = Vec::with_capacity(v * 3);
    let mut skin_joints = vec![0u8; v * MAX_INFLUENCES];
    let mut skin_weights = vec![0.0f32; v * MAX_INFLUENCES];
    for i in 0..v {
        let j = i * j_count / v;
        for c in 0..3 {
            template.push(joint_positions[j * 3 + c] + rng.symmetric(0.05));
        }
        let p = usize::try_from(parents[j]).unwrap_or(j);
        let used = 2 + (rng.next_f32() * 7.0) as usize;
        let mut sum = 0.0;
        for k in 0..used.min(MAX_INFLUENCES) {
            let joint = match k {
                0 => j,
                1 => p,
                _ => (rng.next_f32() * j_count as f32) as usize % j_count,
            };
            let w = if k == 0 { 1.0 } else { rng.next_f32() * 0.5 };
            skin_joints[i * MAX_INFLUENCES + k] = joint as u8;
            skin_weights[i * MAX_INFLUENCES + k] = w;
            sum += w;
        }
        for w in &mut skin_weights[i * MAX_INFLUENCES..(i + 1) * MAX_INFLUENCES] {
            *w /= sum;
        }
    }
    let surface_basis = (0..shapes * v * 3).map(|_| rng.symmetric(0.002)).collect();
    let ve = v / 10;
    let expression_indices: Vec<u32> = (0..ve).map(|i| (v - ve + i) as u32).collect();
    let expression_basis = (0..expressions * ve * 3).map(|_| rng.symmetric(0.001)).collect();
    let faces = strip_quads(v);
    SyntheticMesh {
        sizes: MeshSizes {
            vertex_count: v,
            surface_count: shapes,
            expression_count: expressions,
            expression_vertex_count: ve,
            face_count: faces.len() / 4,
            stencil_entry_count: 0,
        },
        template,
        surface_basis,
        expression_basis,
        expression_indices,
        skin_joints,
        skin_weights,
        faces,
        stencil_row_offsets: vec![],
        stencil_cols: vec![],
        stencil_weights: vec![],
    }
}

/// A level about four times finer than `coarse`, as one Catmull–Clark step makes it: each fine vertex
/// a convex blend of 4–9 nearby coarse ones (Catmull–Clark's face, edge and vertex points), skinned
/// like its nearest coarse vertex.
pub fn subdivided(coarse: &SyntheticMesh, seed: u64) -> SyntheticMesh {
    let mut rng = Lcg(seed);
    let vc = coarse.sizes.vertex_count;
    let v = vc * 4;
    let mut rows = vec![0u32];
    let (mut cols, mut weights) = (Vec::new(), Vec::new());
    let mut skin_joints = vec![0u8; v * MAX_INFLUENCES];
    let mut skin_weights = vec![0.0f32; v * MAX_INFLUENCES];
    for r in 0..v {
        let c = r / 4;
        let n = [4, 6, 9][r % 3];
        let w: Vec<f32> = (0..n).map(|_| 0.2 + rng.next_f32()).collect();
        let total: f32 = w.iter().sum();
        for (k, wk) in w.iter().enumerate() {
            cols.push(((c + k * 31) % vc) as u32);
            weights.push(wk / total);
        }
        rows.push(cols.len() as u32);
        let (src, dst) = (
            c * MAX_INFLUENCES..(c + 1) * MAX_INFLUENCES,
            r * MAX_INFLUENCES..(r + 1) * MAX_INFLUENCES,
        );
        skin_joints[dst.clone()].copy_from_slice(&coarse.skin_joints[src.clone()]);
        skin_weights[dst].copy_from_slice(&coarse.skin_weights[src]);
    }
    let faces = strip_quads(v);
    SyntheticMesh {
        sizes: MeshSizes {
            vertex_count: v,
            surface_count: 0,
            expression_count: 0,
            expression_vertex_count: 0,
            face_count: faces.len() / 4,
            stencil_entry_count: cols.len(),
        },
        template: vec![],
        surface_basis: vec![],
        expression_basis: vec![],
        expression_indices: vec![],
        skin_joints,
        skin_weights,
        faces,
        stencil_row_offsets: rows,
        stencil_cols: cols,
        stencil_weights: weights,
    }
}

impl SyntheticMesh {
    /// A [`Mesh`] holding this data.
    pub fn to_mesh(&self) -> Mesh {
        let mut mesh = Mesh::new(self.sizes);
        for (id, data) in [
            (MeshBuffer::Template, &self.template),
            (MeshBuffer::SurfaceBasis, &self.surface_basis),
            (MeshBuffer::ExpressionBasis, &self.expression_basis),
            (MeshBuffer::SkinWeights, &self.skin_weights),
            (MeshBuffer::StencilWeights, &self.stencil_weights),
        ] {
            if let BufferMut::F32(b) = mesh.buffer_mut(id) {
                b.copy_from_slice(data);
            }
        }
        for (id, data) in [
            (MeshBuffer::ExpressionIndices, &self.expression_indices),
            (MeshBuffer::Faces, &self.faces),
            (MeshBuffer::StencilRowOffsets, &self.stencil_row_offsets),
            (MeshBuffer::StencilCols, &self.stencil_cols),
        ] {
            if let BufferMut::U32(b) = mesh.buffer_mut(id) {
                b.copy_from_slice(data);
            }
        }
        if let BufferMut::U8(b) = mesh.buffer_mut(MeshBuffer::SkinJoints) {
            b.copy_from_slice(&self.skin_joints);
        }
        mesh
    }
}
