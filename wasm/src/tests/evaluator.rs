//! The mesh evaluator against the literal eq. 1–2, correctives and bad data. Bounds are ~10x the
//! largest difference measured on the synthetic bodies (native build, `cargo test`).
//!
//! The decoupling property (the surface never moves a joint) holds by construction, not by
//! measurement: the joints come from `Rig::update`, which reads only the rig's own inputs (the
//! template skeleton of `Rig::new`, the skeletal coefficients and attribute offsets, the pose), and a
//! mesh evaluation borrows the rig read-only. The signatures below are that proof: a surface input to
//! the joints would have to change one of them, and this module would stop compiling.

use super::literal::{self, Inputs};
use super::{max_diff, randomize, synthetic_rig};
use crate::correctives::{Activation, CorrectiveBuffer, CorrectiveSizes, Correctives};
use crate::error::KinematicsError;
use crate::mesh::{BufferMut, Mesh, MeshBuffer, Stages};
use crate::rig::{Rig, RigBuffer};
use crate::skeleton::Skeleton;
use crate::synthetic::{self, Lcg};

const _: fn(Skeleton) -> Result<Rig, KinematicsError> = Rig::new;
const _: fn(&mut Rig) -> Result<usize, KinematicsError> = Rig::update;
const _: fn(&mut Mesh, &Rig, Option<&Mesh>, Stages) -> Result<(), KinematicsError> = Mesh::evaluate;

fn close(a: &[f32], b: &[f64], tol: f64) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (f64::from(*x) - y).abs() < tol)
}

#[test]
fn evaluation_matches_the_literal_model() {
    let (s, mut rig) = synthetic_rig(31);
    let mut rng = Lcg(32);
    randomize(&mut rig, RigBuffer::Rotations, 1.0, &mut rng);
    randomize(&mut rig, RigBuffer::SkeletonCoefficients, 1.0, &mut rng);
    randomize(&mut rig, RigBuffer::AttributeOffsets, 0.2, &mut rng);
    rig.update().unwrap();
    let m = synthetic::mesh(rig.buffer(RigBuffer::JointPositions), &s.parents, 3001, 7, 5, 33);
    let mut mesh = m.to_mesh();
    mesh.validate().unwrap();
    let surface: Vec<f32> = (0..7)
        .map(|i| if i == 3 { 0.0 } else { rng.symmetric(3.0) })
        .collect();
    let expression: Vec<f32> = (0..5).map(|_| rng.next_f32()).collect();
    mesh.surface_mut().copy_from_slice(&surface);
    mesh.expression_mut().copy_from_slice(&expression);
    mesh.evaluate(&rig, None, Stages::ALL).unwrap();

    let x = Inputs {
        rotations: rig.buffer(RigBuffer::Rotations),
        translation: [0.0; 3],
        coefficients: rig.buffer(RigBuffer::SkeletonCoefficients),
        offsets: rig.buffer(RigBuffer::AttributeOffsets),
    };
    let rest = literal::rest_vertices(&m, &surface, &expression);
    let posed = literal::lbs(&m, &literal::skinning(&s, &x), &rest);
    let normals = literal::normals(&posed, &m.faces);
    // Measured 2.9e-7 m, 4.2e-7 m and 6.4e-6 (f32 against f64).
    assert!(close(mesh.rest_vertices(), &rest, 1e-6));
    assert!(close(mesh.positions(), &posed, 4e-6));
    assert!(close(mesh.normals(), &normals, 6e-5));
}

#[test]
fn zero_parameters_give_the_template() {
    let (s, rig) = synthetic_rig(34);
    let m = synthetic::mesh(rig.buffer(RigBuffer::JointPositions), &s.parents, 500, 4, 3, 35);
    let mut mesh = m.to_mesh();
    mesh.evaluate(&rig, None, Stages::SKIN).unwrap();
    // Measured 2.4e-7 m: Σ w = 1 only to f32 rounding.
    assert!(
        max_diff(mesh.positions(), &m.template) < 1e-6,
        "zero pose, attributes, coefficients"
    );
}

#[test]
fn a_scale_scales_the_skin_of_its_subtree() {
    let (s, mut rig) = synthetic_rig(37);
    let m = synthetic::mesh(rig.buffer(RigBuffer::JointPositions), &s.parents, 2000, 0, 0, 38);
    let mut mesh = m.to_mesh();
    let hand = s.joint("wrist.L");
    let a = (0..s.attribute_kinds.len())
        .find(|&a| s.attribute_kinds[a] == 0 && s.attribute_joints[a] as usize == hand)
        .unwrap();
    mesh.evaluate(&rig, None, Stages::SKIN).unwrap();
    let before = mesh.positions().to_vec();
    rig.buffer_mut(RigBuffer::AttributeOffsets)[a] = 0.5;
    rig.update().unwrap();
    mesh.evaluate(&rig, None, Stages::SKIN).unwrap();
    let pivot = &rig.buffer(RigBuffer::JointPositions)[hand * 3..hand * 3 + 3];
    let mut checked = 0;
    for v in 0..2000 {
        let joints = &m.skin_joints[v * 8..v * 8 + 8];
        let weights = &m.skin_weights[v * 8..v * 8 + 8];
        let used = || {
            joints
                .iter()
                .zip(weights)
                .filter(|(_, &w)| w > 0.0)
                .map(|(&j, _)| usize::from(j))
        };
        if used().all(|j| rig.skeleton().is_in_subtree(j, hand)) {
            checked += 1;
            for c in 0..3 {
                let want = pivot[c] + (before[v * 3 + c] - pivot[c]) * 0.5f32.exp2();
                // Measured 1.8e-7 m.
                assert!((mesh.positions()[v * 3 + c] - want).abs() < 2e-6);
            }
        } else if used().all(|j| !rig.skeleton().is_in_subtree(j, hand)) {
            assert_eq!(&mesh.positions()[v * 3..v * 3 + 3], &before[v * 3..v * 3 + 3]);
        }
    }
    assert!(checked > 0);
}

fn fill_f32(c: &mut Correctives, id: CorrectiveBuffer, v: &[f32]) {
    let BufferMut::F32(b) = c.buffer_mut(id) else {
        panic!("{id:?} is not f32")
    };
    b.copy_from_slice(v);
}

fn fill_u32(c: &mut Correctives, id: CorrectiveBuffer, v: &[u32]) {
    let BufferMut::U32(b) = c.buffer_mut(id) else {
        panic!("{id:?} is not u32")
    };
    b.copy_from_slice(v);
}

#[test]
fn correctives_follow_the_sparse_mlp_formula() {
    let (s, mut rig) = synthetic_rig(39);
    let m = synthetic::mesh(rig.buffer(RigBuffer::JointPositions), &s.parents, 50, 0, 0, 40);
    let sizes = CorrectiveSizes {
        group_count: 1,
        neighbour_count: 1,
        hidden_width: 2,
        output_width: 1,
        vertex_entry_count: 1,
    };
    let mut c = Correctives::new(sizes, Activation::Relu);
    use CorrectiveBuffer::*;
    fill_u32(&mut c, GroupJointStart, &[0, 1]);
    fill_u32(&mut c, GroupJoints, &[5]);
    // Hidden unit 0 reads feature 0 (R00 - 1), unit 1 feature 4 (R11 - 1), both negated so they are ≥ 0.
    let mut w1 = [0.0; 12];
    (w1[0], w1[6 + 4]) = (-1.0, -1.0);
    fill_f32(&mut c, W1, &w1);
    fill_f32(&mut c, B1, &[0.0, -0.01]);
    fill_f32(&mut c, W2, &[2.0, 3.0]);
    fill_f32(&mut c, B2, &[0.5]);
    fill_u32(&mut c, GroupVertexStart, &[0, 1]);
    fill_u32(&mut c, GroupVertices, &[7]);
    fill_f32(&mut c, P, &[1.0, 0.0, -2.0]);
    let mut mesh = m.to_mesh();
    mesh.correctives = Some(c);
    rig.buffer_mut(RigBuffer::Rotations)[5 * 3 + 2] = 0.3;
    rig.update().unwrap();
    mesh.evaluate(&rig, None, Stages::SKIN).unwrap();
    let f = &rig.buffer(RigBuffer::PoseFeatures)[30..36];
    let h = [(-f[0]).max(0.0), (-f[4] - 0.01).max(0.0)];
    let out = 2.0 * h[0] + 3.0 * h[1] + 0.5;
    let want = [m.template[21] + out, m.template[22], m.template[23] - 2.0 * out];
    // Measured 0 (the same f32 operations); 5e-7 m is 4 f32 steps at 1 m, room for another order.
    assert!(max_diff(&mesh.rest_vertices()[21..24], &want) < 5e-7);
    assert!(
        max_diff(&mesh.rest_vertices()[24..], &m.template[24..]) == 0.0,
        "other vertices untouched"
    );

    if let Some(c) = mesh.correctives.as_mut() {
        fill_u32(c, GroupVertices, &[50]);
    }
    assert_eq!(
        mesh.evaluate(&rig, None, Stages::SKIN),
        Err(KinematicsError::IndexOutOfRange)
    );
}

#[test]
fn bad_mesh_data_gives_errors_not_crashes() {
    let (s, mut rig) = synthetic_rig(41);
    let m = synthetic::mesh(rig.buffer(RigBuffer::JointPositions), &s.parents, 300, 2, 2, 42);
    let mut mesh = m.to_mesh();
    mesh.evaluate(&rig, None, Stages::ALL).unwrap();
    let good = mesh.positions().to_vec();
    mesh.surface_mut()[1] = f32::NAN;
    assert_eq!(
        mesh.evaluate(&rig, None, Stages::ALL),
        Err(KinematicsError::NonFinite)
    );
    mesh.surface_mut()[1] = 0.0;
    let set = |mesh: &mut crate::mesh::Mesh, id, i: usize, v: u32| match mesh.buffer_mut(id) {
        BufferMut::U32(b) => b[i] = v,
        BufferMut::U8(b) => b[i] = v as u8,
        BufferMut::F32(b) => b[i] = v as f32,
    };
    set(&mut mesh, MeshBuffer::Faces, 5, 300);
    assert_eq!(
        mesh.evaluate(&rig, None, Stages::ALL),
        Err(KinematicsError::IndexOutOfRange)
    );
    set(&mut mesh, MeshBuffer::Faces, 5, 3);
    set(&mut mesh, MeshBuffer::ExpressionIndices, 0, 1000);
    assert_eq!(
        mesh.evaluate(&rig, None, Stages::ALL),
        Err(KinematicsError::IndexOutOfRange)
    );
    set(&mut mesh, MeshBuffer::ExpressionIndices, 0, 0);
    set(&mut mesh, MeshBuffer::SkinJoints, 9, 79);
    assert_eq!(
        mesh.evaluate(&rig, None, Stages::ALL),
        Err(KinematicsError::JointIndexOutOfRange)
    );
    assert_eq!(mesh.positions(), &good[..], "failed evaluations change nothing");
    set(&mut mesh, MeshBuffer::SkinJoints, 9, 0);
    set(&mut mesh, MeshBuffer::Template, 0, u32::MAX);
    assert!(mesh.validate().is_ok(), "large is finite");
    if let BufferMut::F32(b) = mesh.buffer_mut(MeshBuffer::SurfaceBasis) {
        b[3] = f32::INFINITY;
    }
    assert_eq!(mesh.validate(), Err(KinematicsError::NonFinite));
    rig.buffer_mut(RigBuffer::Rotations)[0] = 0.1;
    rig.update().unwrap();
}

#[test]
fn finer_levels_subdivide_the_blended_base_then_skin() {
    let (s, mut rig) = synthetic_rig(43);
    let mut rng = Lcg(44);
    randomize(&mut rig, RigBuffer::Rotations, 1.0, &mut rng);
    rig.update().unwrap();
    let base = synthetic::mesh(rig.buffer(RigBuffer::JointPositions), &s.parents, 700, 3, 2, 45);
    let high = synthetic::subdivided(&base, 46);
    let (mut base_mesh, mut high_mesh) = (base.to_mesh(), high.to_mesh());
    high_mesh.validate().unwrap();
    base_mesh.surface_mut().copy_from_slice(&[1.0, -2.0, 0.5]);
    base_mesh.expression_mut().copy_from_slice(&[0.3, 0.7]);
    assert_eq!(
        high_mesh.evaluate(&rig, None, Stages::ALL),
        Err(KinematicsError::InvalidArgument),
        "a finer level needs the level below"
    );
    base_mesh.evaluate(&rig, None, Stages::REST).unwrap();
    high_mesh.evaluate(&rig, Some(&base_mesh), Stages::ALL).unwrap();

    let x = Inputs {
        rotations: rig.buffer(RigBuffer::Rotations),
        translation: [0.0; 3],
        coefficients: rig.buffer(RigBuffer::SkeletonCoefficients),
        offsets: rig.buffer(RigBuffer::AttributeOffsets),
    };
    let rest = literal::subdivide(
        &high,
        &literal::rest_vertices(&base, &[1.0, -2.0, 0.5], &[0.3, 0.7]),
    );
    let posed = literal::lbs(&high, &literal::skinning(&s, &x), &rest);
    // Measured 1.9e-7 m, 5.3e-7 m and 1.5e-5 (f32 against f64).
    assert!(close(high_mesh.rest_vertices(), &rest, 1e-6));
    assert!(close(high_mesh.positions(), &posed, 5e-6));
    assert!(close(
        high_mesh.normals(),
        &literal::normals(&posed, &high.faces),
        1e-4
    ));

    let small = synthetic::mesh(rig.buffer(RigBuffer::JointPositions), &s.parents, 100, 0, 0, 47).to_mesh();
    assert_eq!(
        high_mesh.evaluate(&rig, Some(&small), Stages::ALL),
        Err(KinematicsError::IndexOutOfRange),
        "the stencil names vertices the source lacks"
    );
}

#[test]
fn keeping_the_rest_shape_after_a_skeleton_edit_skins_what_a_full_evaluation_does() {
    let (s, mut rig) = synthetic_rig(41);
    let m = synthetic::mesh(rig.buffer(RigBuffer::JointPositions), &s.parents, 800, 6, 3, 42);
    let mut mesh = m.to_mesh();
    let mut rng = Lcg(43);
    let surface: Vec<f32> = (0..6).map(|_| rng.symmetric(2.0)).collect();
    mesh.surface_mut().copy_from_slice(&surface);
    mesh.evaluate(&rig, None, Stages::ALL).unwrap();
    randomize(&mut rig, RigBuffer::AttributeOffsets, 0.2, &mut rng);
    rig.update().unwrap();
    let keep = Stages {
        keep_rest: true,
        ..Stages::ALL
    };
    mesh.evaluate(&rig, None, keep).unwrap();
    let kept = (mesh.positions().to_vec(), mesh.normals().to_vec());
    mesh.evaluate(&rig, None, Stages::ALL).unwrap();
    assert_eq!(kept.0, mesh.positions());
    assert_eq!(kept.1, mesh.normals());
    // The blend shapes are skipped: a surface change is not seen until X̃ is recomputed.
    let rest = mesh.rest_vertices().to_vec();
    mesh.surface_mut()[0] += 1.0;
    mesh.evaluate(&rig, None, keep).unwrap();
    assert_eq!(rest, mesh.rest_vertices());
    mesh.evaluate(&rig, None, Stages::ALL).unwrap();
    assert_ne!(rest, mesh.rest_vertices());
}
