//! Deterministic synthetic bodies for tests and benchmarks (feature `synthetic`; never in the app's
//! module). The skeleton has the real model's shape — 79 joints (spine, neck, head, jaw, eyes, arms with
//! thumbs and four 4-bone fingers, legs), 16 scales and 60 bone lengths, a 16-component PCA — with
//! random rest frames, mirrored exactly left to right so mirror properties can be tested. As in format
//! version 2, the four lengths that end past a twist joint (forearm, lower arm, thigh, shin) spread
//! over both bones of their segment; every other length has one entry. The mesh has realistic sizes,
//! not a body's geometry.

use crate::affine::DVec3;
use crate::skeleton::SkeletonDesc;

mod mesh;
pub use mesh::{mesh, subdivided, SyntheticMesh};

/// Small deterministic generator (PCG-like LCG) so tests and benchmarks need no crates.
#[derive(Debug, Clone)]
pub struct Lcg(pub u64);

impl Lcg {
    /// Uniform in [0, 1).
    pub fn next_f32(&mut self) -> f32 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 40) as f32) / ((1u64 << 24) as f32)
    }
    /// Uniform in [-a, a).
    pub fn symmetric(&mut self, a: f32) -> f32 {
        (self.next_f32() * 2.0 - 1.0) * a
    }
}

/// An owned skeleton description plus its mirror tables.
#[derive(Debug, Clone)]
pub struct SyntheticSkeleton {
    /// Joint names (`.L`/`.R` suffixes on paired joints).
    pub names: Vec<String>,
    /// `[J]`
    pub parents: Vec<i32>,
    /// `[J,3]`
    pub rest_rotations: Vec<f32>,
    /// `[J,3]`
    pub rest_offsets: Vec<f32>,
    /// `[A]`
    pub attribute_kinds: Vec<u32>,
    /// `[A]`
    pub attribute_joints: Vec<u32>,
    /// `[A+1]` CSR starts of the length entries.
    pub length_start: Vec<u32>,
    /// `[E]`
    pub length_joints: Vec<u32>,
    /// `[E,3]`
    pub length_directions: Vec<f32>,
    /// `[K,A]`
    pub basis: Vec<f32>,
    /// `[A]`
    pub mean: Vec<f32>,
    /// `[J]` the mirror twin of each joint (itself on the midline).
    pub joint_mirror: Vec<usize>,
    /// `[A]` the mirror twin of each attribute.
    pub attribute_mirror: Vec<usize>,
}

impl SyntheticSkeleton {
    /// The description to build a [`crate::skeleton::Skeleton`] from.
    pub fn desc(&self) -> SkeletonDesc<'_> {
        SkeletonDesc {
            parents: &self.parents,
            rest_rotations: &self.rest_rotations,
            rest_offsets: &self.rest_offsets,
            attribute_kinds: &self.attribute_kinds,
            attribute_joints: &self.attribute_joints,
            length_start: &self.length_start,
            length_joints: &self.length_joints,
            length_directions: &self.length_directions,
            component_count: self.basis.len() / self.attribute_kinds.len().max(1),
            basis: &self.basis,
            mean: &self.mean,
        }
    }
    /// Index of the joint called `name`.
    pub fn joint(&self, name: &str) -> usize {
        self.names
            .iter()
            .position(|n| n == name)
            .unwrap_or_else(|| panic!("no joint {name}"))
    }
}

struct Builder {
    s: SyntheticSkeleton,
    rng: Lcg,
}

impl Builder {
    /// Adds a midline joint, or a left/right pair when `paired` (the right one mirrored in x).
    fn add(&mut self, name: &str, parent: &str, offset: [f32; 3], paired: bool) {
        let mut rot = [
            self.rng.symmetric(0.4),
            self.rng.symmetric(0.4),
            self.rng.symmetric(0.4),
        ];
        let mut jitter = [0, 1, 2].map(|_| self.rng.symmetric(0.01));
        if !paired {
            // A midline joint is its own mirror image: no sideways offset, rest rotation about x only.
            (rot[1], rot[2], jitter[0]) = (0.0, 0.0, 0.0);
        }
        let t = [
            offset[0] + jitter[0],
            offset[1] + jitter[1],
            offset[2] + jitter[2],
        ];
        let sides: &[(&str, f32)] = if paired {
            &[(".L", 1.0), (".R", -1.0)]
        } else {
            &[("", 1.0)]
        };
        let first = self.s.names.len();
        for &(suffix, m) in sides {
            let parent_name = if paired && parent.ends_with('*') {
                format!("{}{suffix}", parent.trim_end_matches('*'))
            } else {
                parent.to_string()
            };
            let p = self
                .s
                .names
                .iter()
                .position(|n| *n == parent_name)
                .map_or(-1, |p| p as i32);
            self.s.names.push(format!("{name}{suffix}"));
            self.s.parents.push(p);
            // Mirroring across x = 0: offsets (-x, y, z), Euler XYZ angles (x, -y, -z).
            self.s.rest_offsets.extend([m * t[0], t[1], t[2]]);
            self.s.rest_rotations.extend([rot[0], m * rot[1], m * rot[2]]);
        }
        let j = self.s.joint_mirror.len();
        if paired {
            self.s.joint_mirror.extend([first + 1, first]);
        } else {
            self.s.joint_mirror.push(j);
        }
    }

    /// Adds an attribute (a pair for paired joints). A length with `axis` None acts along t̄, spread
    /// over the segment when the joint's parent is a twist joint (a name ending in 02).
    fn attribute(&mut self, kind: u32, joint: &str, axis: Option<[f32; 3]>, paired: bool) {
        let sides: &[(&str, f32)] = if paired {
            &[(".L", 1.0), (".R", -1.0)]
        } else {
            &[("", 1.0)]
        };
        let first = self.s.attribute_kinds.len();
        for &(suffix, m) in sides {
            let j = self.s.joint(&format!("{joint}{suffix}"));
            let entries: Vec<(usize, [f32; 3])> = match (kind, axis) {
                (0, _) => vec![],
                (_, Some(a)) => vec![(j, [m * a[0], a[1], a[2]])],
                (_, None) => self.spread(j),
            };
            self.s.attribute_kinds.push(kind);
            self.s.attribute_joints.push(j as u32);
            for (entry_joint, d) in entries {
                self.s.length_joints.push(entry_joint as u32);
                self.s.length_directions.extend(d);
            }
            self.s.length_start.push(self.s.length_joints.len() as u32);
        }
        if paired {
            self.s.attribute_mirror.extend([first + 1, first]);
        } else {
            self.s.attribute_mirror.push(first);
        }
    }

    /// A length's entries along the rest offsets: `[(j, unit t̄_j)]`, or past a twist joint w
    /// `[(w, s_w unit t̄_w), (j, s_j unit t̄_j)]` with s = |t̄| / (|t̄_w| + |t̄_j|).
    fn spread(&self, j: usize) -> Vec<(usize, [f32; 3])> {
        let offset = |k: usize| DVec3::from_slice(&self.s.rest_offsets[k * 3..]);
        let along = |k: usize, share: f64| {
            let d = offset(k) * (share / offset(k).length());
            (k, [d.x as f32, d.y as f32, d.z as f32])
        };
        let w = self.s.parents[j] as usize;
        let twist = self.s.names[w].trim_end_matches(".L").trim_end_matches(".R");
        if !TWIST_JOINTS.contains(&twist) {
            return vec![along(j, 1.0)];
        }
        let total = offset(w).length() + offset(j).length();
        vec![
            along(w, offset(w).length() / total),
            along(j, offset(j).length() / total),
        ]
    }
}

/// The twist joints in the middle of a length's segment (spread.md: the names ending in 02).
const TWIST_JOINTS: [&str; 4] = ["upperarm02", "lowerarm02", "upperleg02", "lowerleg02"];

/// The 79-joint, 76-attribute synthetic skeleton with K = 16 (deterministic for a `seed`).
pub fn skeleton(seed: u64) -> SyntheticSkeleton {
    let empty = SyntheticSkeleton {
        names: vec![],
        parents: vec![],
        rest_rotations: vec![],
        rest_offsets: vec![],
        attribute_kinds: vec![],
        attribute_joints: vec![],
        length_start: vec![0],
        length_joints: vec![],
        length_directions: vec![],
        basis: vec![],
        mean: vec![],
        joint_mirror: vec![],
        attribute_mirror: vec![],
    };
    let mut b = Builder {
        s: empty,
        rng: Lcg(seed),
    };
    b.add("root", "", [0.0, 0.95, 0.0], false);
    let spine = [
        "spine05", "spine04", "spine03", "spine02", "spine01", "neck01", "neck02", "neck03", "head",
    ];
    let mut parent = "root";
    for name in spine {
        b.add(name, parent, [0.0, 0.08, 0.005], false);
        parent = name;
    }
    b.add("jaw", "head", [0.0, -0.03, 0.06], false);
    b.add("eye", "head", [0.03, 0.05, 0.08], true);
    let arm = [
        ("clavicle", [0.03, 0.05, 0.0]),
        ("shoulder01", [0.12, 0.0, 0.0]),
        ("upperarm01", [0.06, -0.02, 0.0]),
        ("upperarm02", [0.13, -0.05, 0.0]),
        ("lowerarm01", [0.13, -0.05, 0.0]),
        ("lowerarm02", [0.12, -0.05, 0.0]),
        ("wrist", [0.12, -0.05, 0.0]),
    ];
    let mut parent = "spine01".to_string();
    for (name, t) in arm {
        b.add(name, &parent, t, true);
        parent = format!("{name}*");
    }
    let fingers = ["thumb", "index", "middle", "ring", "pinky"];
    for (f, finger) in fingers.iter().enumerate() {
        let bones = if f == 0 { 3 } else { 4 };
        let mut parent = "wrist*".to_string();
        for k in 0..bones {
            let name = format!("{finger}{k}");
            b.add(
                &name,
                &parent,
                [0.03, -0.01, 0.02 * (f as f32 - 2.0) / (k as f32 + 1.0)],
                true,
            );
            parent = format!("{name}*");
        }
    }
    let leg = [
        ("pelvis", [0.06, -0.05, 0.0]),
        ("upperleg01", [0.04, -0.05, 0.0]),
        ("upperleg02", [0.0, -0.2, 0.01]),
        ("lowerleg01", [0.0, -0.2, 0.0]),
        ("lowerleg02", [0.0, -0.2, -0.01]),
        ("foot", [0.0, -0.2, 0.0]),
        ("toes", [0.0, -0.05, 0.12]),
    ];
    let mut parent = "root".to_string();
    for (name, t) in leg {
        b.add(name, &parent, t, true);
        parent = format!("{name}*");
    }
    b.attribute(0, "root", None, false);
    b.attribute(0, "head", None, false);
    b.attribute(0, "wrist", None, true);
    b.attribute(0, "foot", None, true);
    // As in the real model: the thumb's scale sits on its first bone, the others' past the metacarpal.
    for (f, finger) in fingers.iter().enumerate() {
        b.attribute(0, &format!("{finger}{}", usize::from(f > 0)), None, true);
    }
    for joint in [
        "spine04", "spine03", "spine02", "spine01", "neck01", "neck02", "neck03", "head",
    ] {
        b.attribute(1, joint, None, false);
    }
    for joint in ["clavicle", "shoulder01", "upperarm01", "lowerarm01", "wrist"] {
        b.attribute(1, joint, None, true);
    }
    for axis in [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]] {
        b.attribute(1, "upperleg01", Some(axis), true);
    }
    for joint in ["lowerleg01", "foot", "toes"] {
        b.attribute(1, joint, None, true);
    }
    for (f, finger) in fingers.iter().enumerate() {
        let bones = if f == 0 { 0..3 } else { 1..4 };
        for k in bones {
            b.attribute(1, &format!("{finger}{k}"), None, true);
        }
    }
    let a = b.s.attribute_kinds.len();
    let k = 16;
    let mut basis = Vec::with_capacity(k * a);
    for _ in 0..k {
        // Each component moves mirrored attributes alike, as a PCA over symmetric bodies would.
        let row: Vec<f32> = (0..a).map(|_| b.rng.symmetric(0.05)).collect();
        basis.extend((0..a).map(|i| row[i.min(b.s.attribute_mirror[i])]));
    }
    b.s.basis = basis;
    b.s.mean = vec![0.0; a];
    b.s
}
