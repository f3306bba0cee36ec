//! Benchmark cases shared by the native binary (`examples/bench_native.rs`) and the wasm benchmark
//! (`bench/kinematics.ts`, through the `atlas_synthetic_*` exports of the `synthetic` build), so both
//! time the same work on the same synthetic bodies.

use crate::keypoints::KeypointSet;
use crate::mesh::{Mesh, Stages};
use crate::rig::{Rig, RigBuffer};
use crate::skeleton::Skeleton;
use crate::synthetic::{self, Lcg};

/// Surface components and expressions of the benchmark meshes (the issue's `base` goal).
pub const SHAPES: usize = 64;
/// Expression components.
pub const EXPRESSIONS: usize = 52;
/// Vertices of the base level (the default model's); `high` and `ultra` subdivide it ×4 and ×16.
pub const BASE_VERTICES: usize = 13524;
/// Level names, coarse to fine.
pub const LEVELS: [&str; 3] = ["base", "high", "ultra"];

/// The synthetic rig in a random pose with random skeleton coefficients and attribute offsets.
pub fn rig(seed: u64) -> Rig {
    let s = synthetic::skeleton(seed);
    let mut rig = Rig::new(Skeleton::new(&s.desc()).expect("valid skeleton")).expect("valid rest pose");
    let mut rng = Lcg(seed ^ 0x9e37_79b9);
    for id in [
        RigBuffer::Rotations,
        RigBuffer::SkeletonCoefficients,
        RigBuffer::AttributeOffsets,
    ] {
        let scale = if id == RigBuffer::Rotations { 0.6 } else { 0.3 };
        for x in rig.buffer_mut(id) {
            *x = rng.symmetric(scale);
        }
    }
    rig.buffer_mut(RigBuffer::Translation)
        .copy_from_slice(&[0.1, -0.2, 0.3]);
    rig.update().expect("finite inputs, no limits");
    rig
}

/// A synthetic base mesh skinned to `rig`'s joints, every coefficient non-zero (nothing is skipped).
pub fn mesh(rig: &Rig, vertices: usize, shapes: usize, expressions: usize, seed: u64) -> Mesh {
    let m = base_data(rig, vertices, shapes, expressions, seed);
    let mut mesh = m.to_mesh();
    let mut rng = Lcg(seed ^ 0x5151);
    for x in mesh.surface_mut() {
        *x = rng.symmetric(1.0) + 2.0;
    }
    for x in mesh.expression_mut() {
        *x = rng.next_f32() + 0.1;
    }
    mesh.validate().expect("the synthetic mesh is valid");
    mesh
}

fn base_data(
    rig: &Rig,
    vertices: usize,
    shapes: usize,
    expressions: usize,
    seed: u64,
) -> synthetic::SyntheticMesh {
    synthetic::mesh(
        rig.buffer(RigBuffer::JointPositions),
        &rig.skeleton().parents,
        vertices,
        shapes,
        expressions,
        seed,
    )
}

/// Levels base ..= `level` on `rig`: the base with [`SHAPES`] and [`EXPRESSIONS`], then subdivisions.
pub fn levels(rig: &Rig, level: usize, seed: u64) -> Vec<Mesh> {
    let mut data = base_data(rig, BASE_VERTICES, SHAPES, EXPRESSIONS, seed);
    let mut out = vec![mesh(rig, BASE_VERTICES, SHAPES, EXPRESSIONS, seed)];
    for l in 1..=level {
        data = synthetic::subdivided(&data, seed + l as u64);
        let m = data.to_mesh();
        m.validate().expect("the synthetic level is valid");
        out.push(m);
    }
    out
}

/// Keypoints on every joint (so the Jacobian covers the whole skeleton).
pub fn joint_keypoints(rig: &Rig) -> KeypointSet {
    let j = rig.skeleton().joint_count() as u32;
    let indptr: Vec<u32> = (0..=j).collect();
    let indices: Vec<u32> = (0..j).collect();
    KeypointSet::new(rig, &indptr, &indices, &vec![1.0; j as usize], None).expect("valid keypoints")
}

/// One benchmark configuration.
#[derive(Debug, Clone, Copy)]
pub enum Case {
    /// `Rig::update`: ℓ, limits, FK, skinning transforms, pose features.
    Fk,
    /// `Rig::update` plus the joints' positions and `[J,3,P]` Jacobian.
    Jacobian,
    /// `Rig::update` plus a full evaluation of level `level` (0 base, 1 high, 2 ultra) with normals.
    Mesh {
        /// Index into [`LEVELS`].
        level: usize,
    },
}

impl Case {
    /// The row label (the wasm benchmark uses the same words).
    pub fn label(&self) -> String {
        match self {
            Case::Fk => "FK + skinning transforms, 79 joints".into(),
            Case::Jacobian => "FK + joint Jacobian [79,3,332]".into(),
            Case::Mesh { level } => format!("CPU evaluator, {}", LEVELS[*level]),
        }
    }
    /// Vertices of the evaluated level, for mesh cases.
    pub fn vertices(&self) -> Option<usize> {
        match self {
            Case::Mesh { level } => Some(BASE_VERTICES << (2 * level)),
            _ => None,
        }
    }
    /// Repetitions to take the median over.
    pub fn runs(&self) -> usize {
        match self {
            Case::Mesh { level: 2 } => 15,
            _ => 30,
        }
    }
}

/// Every case, in the order the tables print them.
pub fn cases() -> Vec<Case> {
    let mut c = vec![Case::Fk, Case::Jacobian];
    c.extend((0..LEVELS.len()).map(|level| Case::Mesh { level }));
    c
}

/// A prepared case.
pub struct Run {
    case: Case,
    rig: Rig,
    keypoints: KeypointSet,
    levels: Vec<Mesh>,
}

/// Builds the data of `case`.
pub fn prepare(case: &Case) -> Run {
    let rig = rig(1);
    let keypoints = joint_keypoints(&rig);
    let levels = match case {
        Case::Mesh { level } => levels(&rig, *level, 2),
        _ => vec![],
    };
    Run {
        case: *case,
        rig,
        keypoints,
        levels,
    }
}

/// One full evaluation of the finest of `levels`: blend at the base, subdivide, skin and normals at
/// the top (the coarser levels only pass X̃ on).
pub fn evaluate_levels(levels: &mut [Mesh], rig: &Rig) -> Result<(), crate::KinematicsError> {
    let top = levels.len() - 1;
    for l in 0..levels.len() {
        let stages = if l == top { Stages::ALL } else { Stages::REST };
        let (done, rest) = levels.split_at_mut(l);
        rest[0].evaluate(rig, done.last(), stages)?;
    }
    Ok(())
}

impl Run {
    /// One timed batch for repetition `r`, each call with a fresh pose; returns the number of calls.
    pub fn step(&mut self, r: usize) -> usize {
        let calls = match self.case {
            Case::Fk => 2000,
            Case::Jacobian => 200,
            Case::Mesh { .. } => 1,
        };
        for c in 0..calls {
            self.rig.buffer_mut(RigBuffer::Rotations)[0] = ((r * calls + c) % 1000) as f32 * 1e-3;
            self.rig.update().expect("valid inputs");
            match self.case {
                Case::Fk => {}
                Case::Jacobian => self.keypoints.evaluate(&self.rig, true).expect("same rig"),
                Case::Mesh { .. } => {
                    self.levels[0].surface_mut()[0] = r as f32 * 1e-3;
                    evaluate_levels(&mut self.levels, &self.rig).expect("valid levels");
                }
            }
        }
        calls
    }
}
