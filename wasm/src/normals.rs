//! Area-weighted vertex normals of a quad mesh, as the GPU pass `shaders/quad_normals.wgsl` computes
//! them: n_v = normalize(Σ_{f ∋ v} (p_c − p_a) × (p_d − p_b)). The cross product of a quad's diagonals
//! is twice its vector area, so the sum weights faces by area; a triangle is the quad (a, b, c, c).

/// Normals of `positions` (`[V,3]`) over `quads` (`[F,4]`, counter-clockwise seen from outside) into
/// `out` (`[V,3]`, unit length; +Y for a vertex no face of positive area touches, as on the GPU).
/// Indices must be below V (the caller checks).
pub fn vertex_normals(positions: &[f32], quads: &[u32], out: &mut [f32]) {
    out.fill(0.0);
    let p = |i: u32| {
        let i = i as usize * 3;
        [positions[i], positions[i + 1], positions[i + 2]]
    };
    for q in quads.chunks_exact(4) {
        let (a, b, c, d) = (p(q[0]), p(q[1]), p(q[2]), p(q[3]));
        let u = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
        let v = [d[0] - b[0], d[1] - b[1], d[2] - b[2]];
        let n = [
            u[1] * v[2] - u[2] * v[1],
            u[2] * v[0] - u[0] * v[2],
            u[0] * v[1] - u[1] * v[0],
        ];
        for &corner in q {
            let o = corner as usize * 3;
            out[o] += n[0];
            out[o + 1] += n[1];
            out[o + 2] += n[2];
        }
    }
    for n in out.chunks_exact_mut(3) {
        let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        if len > 1e-20 {
            let inv = 1.0 / len;
            n.iter_mut().for_each(|x| *x *= inv);
        } else {
            n.copy_from_slice(&[0.0, 1.0, 0.0]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weights_faces_by_area() {
        // Vertex 0 is shared by a unit square in the xy plane (normal +z) and a triangle of area 3 in
        // the xz plane (normal +y, as the quad (0, 3, 4, 4)); its normal leans 3:1 towards +y.
        let positions = [
            0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 3.0, 2.0, 0.0, 0.0,
        ];
        let quads = [0, 1, 2, 3, 0, 4, 5, 5];
        let mut out = [0.0; 18];
        vertex_normals(&positions, &quads, &mut out);
        let want = [0.0, 3.0 / 10f32.sqrt(), 1.0 / 10f32.sqrt()];
        // Measured 0; 2e-7 is ~2 f32 steps at 1.
        for c in 0..3 {
            assert!((out[c] - want[c]).abs() < 2e-7, "{:?}", &out[..3]);
        }
        assert_eq!(&out[3..6], &[0.0, 0.0, 1.0]);
        assert_eq!(&out[12..15], &[0.0, 1.0, 0.0]);
    }

    #[test]
    fn isolated_vertices_get_plus_y() {
        let mut out = [0.5; 6];
        vertex_normals(&[0.0; 6], &[], &mut out);
        assert_eq!(out, [0.0, 1.0, 0.0, 0.0, 1.0, 0.0]);
    }
}
