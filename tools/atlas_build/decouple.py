"""A surface basis of soft tissue only (issue 11): what the skeleton explains is removed from the
inverse-LBS residuals before the surface PCA (the default build since format version 2; ``python -m
tools.atlas_build --keep-skeleton-in-surface`` builds without it).

The joint fit sees MakeHuman's rig joints only, so a body's residual (its rest shape on the template
skeleton minus the template) still holds changes a skeletal attribute would make: a head that grows
more than its joints say, a neck or spine that the mesh lengthens further than the joints do. A surface
component made of them moves the body as a skeleton edit would.

The skeleton's vertex fields are D_a = ∂x/∂ℓ_a at ℓ = 0, θ = 0, x the template skinned by the build's
kinematics (``kinematics.skinning_transforms``; central differences of G(ℓ): exact to rounding for
lengths, which act linearly, O(ε²) for scales, which act through 2^σ). Each residual loses its part in
span{D_a}, along smooth directions (``SkeletonSpan.remove`` after ``smoothed``, below), so that it ends
exactly orthogonal to the span; the template (the mean residual) is kept.

Choices, each measured on a 300 + 50 body build (seed 20250613):
- The fields are the mean body's. The basis is one linear space and can be orthogonal to one subspace:
  the one a skeleton edit of the mean body spans, which ``tools.atlas_check`` measures. Length fields do
  not depend on the body at all (a length translates its subtree's blended transforms); scale fields
  do, linearly in x. After removing the mean body's span, 1.5 % of a body's residual energy (largest
  4.0 %, 30 bodies) lies in its own fields' span: per-body fields would change little.
- The metric is the plain sum over vertex coordinates, the one the goal is stated in: the basis then
  lies in the complement exactly. An area-weighted projection (``vertex_areas``) keeps the face and
  hands, where the mesh is dense, from deciding the coefficients, but leaves 7.9 % of the basis in the
  span as measured.
- Stature is the skeleton's too, and the fields do not hold it: a residual orthogonal to them still
  raises the crown or lowers a sole (a component of 13 mm at ±2.5σ). The heights of the vertices within
  ``EXTENT_BAND`` of the crown and of the floor (``extent_mask``) are removed with the fields.
- Fitting skeleton and surface jointly (Gauss-Newton on the mesh's in-span part with the joints held
  to the joint fit by a weight, then keeping the orthogonal part) was tried and not kept: the span holds
  a direction the joints hardly see (joint/vertex motion 0.11; 27 % of the residuals' energy): a body
  scale with the head, hand and foot scales and the lengths compensating, i.e. uniform thickening, body
  weight. The skeleton carries it only through large cancelling attribute changes that the non-linear
  skinning does not reproduce (without the joint weight the iteration does not converge); with it, the joints
  leave MakeHuman's by 4-9 mm on average (up to 179 mm) while 9-40 % of the residuals stays in the span.
- Inseam and shoulder width are not in the span either (a thicker thigh lowers the crotch, a deltoid
  widens the shoulders: 14.1 and 15.6 mm at ±2.5σ after the projection alone, 300 + 50 bodies):
  ``landmarks.LandmarkHold`` holds the crotch and acromion coordinates with smooth bumps orthogonal to
  the span (0.00 mm for both after it, the span's share stays 0).
- The removal is smooth. The orthogonal projection r − QQᵀr subtracts combinations of the fields
  themselves, and a length field is a step across its joint's skin-weight blend (the subtree
  translates, the rest does not); for smooth MakeHuman residuals it put steps at the elbows and knees
  of the first component at −3σ (the weights smoothed for the span alone, 10 rounds, did not remove
  them). ``SkeletonSpan.smoothed`` subtracts along A·U instead, A = (I + μL)⁻¹ with L the mesh's edge
  Laplacian and U = [Q, the fixed unit vectors]: r' = r − AU (UᵀAU)⁻¹ Uᵀ r is still exactly orthogonal
  to the span (Uᵀr' = 0) and the part removed is the one of least ‖δ‖² + μ Σ_edges |δ_i − δ_j|², so a
  smooth residual stays smooth. ``SMOOTHING`` μ = 300 (radius ~√μ ≈ 17 edge rings), chosen on the
  300 + 50 body build by the Dirichlet energy per unit norm of the first 16 components: 0.146
  (orthogonal), 0.135 (μ = 30), 0.118 (μ = 300), 0.109 (μ = 3000); the steps are gone from μ = 30,
  a crease under the ribcage of the first component at −3σ stays at every μ.
- Cost: held-out residuals are reconstructed to 5.15 mm instead of 0.46 mm with the skeleton the joint
  fit gave them (their part outside the span: 0.44 mm). What is lost lies in the skeleton's span, so a
  fit with all 76 attributes free gets it back (0.51 mm, linearised), the 16-component skeleton prior
  of joint-fitted attributes does not (3.18 mm).
"""
from dataclasses import dataclass, replace

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from .kinematics import skinning_transforms

FIELD_STEP = 1e-4
# Singular values below this fraction of the largest are rank deficiency (two attributes that move the
# same vertices the same way), not directions of the span.
RANK_TOLERANCE = 1e-9
# Vertices this close [m] to the crown or to the floor hold the body's stature (``extent_mask``): the
# band is wider than a component moves any other vertex up past the crown (measured: 0.0 mm of
# stature change at 10 mm, 2.0 mm at 5 mm).
EXTENT_BAND = 0.01
CHUNK = 256
# μ of the smooth removal (``SkeletonSpan.smoothed``), in edge rings squared.
SMOOTHING = 300.0


def transform_derivatives(rig, step=FIELD_STEP):
    """[A,J,4,4] ∂G_j/∂ℓ_a at ℓ = 0, θ = 0, τ = 0 by central differences of the build's kinematics."""
    count, joints = rig.attr_is_scale.size, rig.joint_count
    delta = np.concatenate([np.eye(count), -np.eye(count)]) * step
    g = skinning_transforms(rig, delta, np.zeros((2 * count, joints, 3)), np.zeros((2 * count, 3)))
    return (g[:count] - g[count:]) / (2 * step)


def attribute_fields(dg, skin_idx, skin_w, rest):
    """[A,V,3] D_a(x) = Σ_k w_k ∂G_{j_k}/∂ℓ_a [x; 1] for rest vertices ``rest`` [V,3], from ``dg`` [A,J,4,4]."""
    idx = skin_idx.astype(np.int64)
    out = np.empty((len(dg),) + rest.shape)
    for a, d in enumerate(dg):  # one attribute at a time: [V,8,4,4] for all at once would be ~1 GB
        blended = np.einsum("vk,vkij->vij", skin_w, d[idx])
        out[a] = np.einsum("vij,vj->vi", blended[:, :3, :3], rest) + blended[:, :3, 3]
    return out


def template_fields(rig, skin_idx, skin_w, template):
    """[A,V,3] the attributes' vertex fields on the template (the mean body)."""
    return attribute_fields(transform_derivatives(rig), skin_idx, skin_w, template)


def extent_mask(template, body_vertices, band=EXTENT_BAND):
    """[V,3] bool: the heights (y) of the body vertices within ``band`` [m] of the crown or of the floor of
    ``template`` [V,3] (its first ``body_vertices`` rows are the body). The scalp and the heel pad are thin,
    so a surface that raises the crown or lowers a sole grows the body."""
    y = template[:body_vertices, 1]
    mask = np.zeros(template.shape, dtype=bool)
    mask[np.flatnonzero((y > y.max() - band) | (y < y.min() + band)), 1] = True
    return mask


def vertex_areas(faces, vertices):
    """[V] lumped area [m²]: each polygon's area (a fan of triangles) split equally over its corners."""
    faces = np.asarray(faces, dtype=np.int64)
    p = vertices[faces]
    area = np.zeros(len(faces))
    for k in range(1, faces.shape[1] - 1):
        area += 0.5 * np.linalg.norm(np.cross(p[:, k] - p[:, 0], p[:, k + 1] - p[:, 0]), axis=1)
    out = np.zeros(len(vertices))
    np.add.at(out, faces.ravel(), np.repeat(area / faces.shape[1], faces.shape[1]))
    return out


def edge_laplacian(faces, count):
    """[V,V] sparse combinatorial Laplacian (degree − adjacency) of the edges of polygons ``faces`` [F,k]."""
    faces = np.asarray(faces, dtype=np.int64)
    rows = np.concatenate([faces[:, k] for k in range(faces.shape[1])])
    cols = np.concatenate([faces[:, (k + 1) % faces.shape[1]] for k in range(faces.shape[1])])
    adjacency = sp.coo_matrix((np.ones(len(rows)), (rows, cols)), shape=(count, count)).tocsr()
    adjacency = ((adjacency + adjacency.T) > 0).astype(np.float64)
    return sp.diags(np.asarray(adjacency.sum(axis=1)).ravel()) - adjacency


@dataclass(frozen=True)
class SkeletonSpan:
    """The span of fields D [A, V·3] and of the unit vectors of the coordinates ``fixed`` [V·3] bool, in the
    metric Σ_v m_v |r_v|². Its complement is {r : r_fixed = 0, r ⊥ D'} with D' the fields without the
    fixed coordinates, so ``q`` [V·3, r] are orthonormal columns spanning √m D' (r its numerical rank),
    ``sqrt_m`` [V·3] is √m_v per coordinate, and ``to_coefficients`` [A, r] maps whitened in-span
    coordinates qᵀ √m r to the minimum-norm least-squares coefficients c (D' c ≈ r off the fixed ones).
    ``along`` [V·3, r + f] and ``solve`` [r + f, r + f] (f fixed coordinates), set by ``smoothed``, make
    ``remove`` subtract along smooth directions instead of orthogonally; None: orthogonally."""

    q: np.ndarray
    sqrt_m: np.ndarray
    fixed: np.ndarray
    to_coefficients: np.ndarray
    along: np.ndarray = None
    solve: np.ndarray = None

    @classmethod
    def of(cls, fields, weights=None, fixed=None, tolerance=RANK_TOLERANCE):
        """Span of ``fields`` [A,V,3] (or [A, V·3]) and of the coordinates ``fixed`` ([V,3] or [V·3] bool,
        None: none), with per-vertex weights ``weights`` [V] (None: all 1)."""
        fields = np.asarray(fields, dtype=np.float64).reshape(len(fields), -1)
        fixed = np.zeros(fields.shape[1], dtype=bool) if fixed is None else np.asarray(fixed, dtype=bool).reshape(-1)
        w = np.ones(fields.shape[1] // 3) if weights is None else np.asarray(weights, dtype=np.float64)
        sqrt_m = np.repeat(np.sqrt(w / w.mean()), 3)
        u, s, vt = np.linalg.svd(np.where(fixed, 0.0, fields * sqrt_m).T, full_matrices=False)
        keep = s > tolerance * s[0]
        return cls(u[:, keep], sqrt_m, fixed, vt[keep].T / s[keep])

    @property
    def rank(self):
        return self.q.shape[1] + int(self.fixed.sum())

    def smoothed(self, laplacian, smoothing=SMOOTHING):
        """This span with a smooth removal: ``remove`` subtracts along A·U, A = (I + μL)⁻¹ for the vertex
        Laplacian ``laplacian`` [V,V] and μ = ``smoothing``, U [V·3, r + f] = [q, the fixed unit vectors]."""
        u = self._in_span_basis()
        count = u.shape[0] // 3
        factor = spla.splu((sp.identity(count, format="csc") + smoothing * laplacian).tocsc())
        along = factor.solve(u.reshape(count, -1)).reshape(u.shape)
        return replace(self, along=along, solve=np.linalg.inv(u.T @ along))

    def _in_span_basis(self):
        """[V·3, r + f] orthonormal columns: q, then one unit vector per fixed coordinate."""
        fixed = np.flatnonzero(self.fixed)
        units = np.zeros((len(self.fixed), len(fixed)))
        units[fixed, np.arange(len(fixed))] = 1.0
        return np.concatenate([self.q, units], axis=1)

    def _white(self, residuals):
        return np.asarray(residuals, dtype=np.float64).reshape(len(residuals), -1) * self.sqrt_m

    def coefficients(self, residuals):
        """[N,A] the least-squares coefficients c of residuals [N, V·3] in the fields, off the fixed coordinates."""
        return np.where(self.fixed, 0.0, self._white(residuals)) @ self.q @ self.to_coefficients.T

    def remove(self, residuals):
        """[N, V·3] the residuals with their part in the span removed: their part orthogonal (in the metric)
        to it, or, when ``smoothed``, the residuals less the smoothest field with the same span part."""
        white = self._white(residuals)
        if self.along is None:
            white = np.where(self.fixed, 0.0, white)
            return (white - (white @ self.q) @ self.q.T) / self.sqrt_m
        inside = np.concatenate([white @ self.q, white[:, self.fixed]], axis=1)
        return (white - (inside @ self.solve.T) @ self.along.T) / self.sqrt_m

    def energy(self, residuals):
        """(inside, total): the residuals' summed squared (metric) norm in the span, and in all."""
        white = self._white(residuals)
        inside = (white[:, self.fixed] ** 2).sum() + ((np.where(self.fixed, 0.0, white) @ self.q) ** 2).sum()
        return float(inside), float((white ** 2).sum())


def skeleton_span(rig, skin_idx, skin_w, template, body_vertices, faces):
    """The span ``soft_tissue_only`` removes: the attribute fields and the stature extents of ``template``,
    removed smoothly over the mesh ``faces`` [F,4]."""
    span = SkeletonSpan.of(template_fields(rig, skin_idx, skin_w, template), fixed=extent_mask(template, body_vertices))
    return span.smoothed(edge_laplacian(faces, len(template)))


def soft_tissue_only(rows, span, hold=None):
    """Rest shapes ``rows`` [N, V·3] (float64) with their deviation from the mean replaced, in place, by
    its part outside ``span``, then with the landmark coordinates of ``hold`` (a
    ``landmarks.LandmarkHold`` built with the same span, or None) brought back to the mean's; the mean
    is kept. Returns (rows, share of the deviations' energy removed by the span)."""
    mean = rows.mean(axis=0)
    inside = total = 0.0
    for i in range(0, len(rows), CHUNK):
        deviation = rows[i : i + CHUNK] - mean
        a, t = span.energy(deviation)
        inside, total = inside + a, total + t
        kept = span.remove(deviation)
        rows[i : i + CHUNK] = mean + (kept if hold is None else hold.remove(kept))
    return rows, inside / total if total > 0 else 0.0


def reconstruction_error(template, basis, rest, body_vertices):
    """Mean distance [m] over the body vertices between rest shapes ``rest`` [N,V,3] and their
    least-squares reconstruction ``template`` [V,3] + coefficients · ``basis`` [K,V,3]."""
    flat = basis.reshape(len(basis), -1)
    deviation = rest.reshape(len(rest), -1) - template.reshape(-1)
    coefficients = np.linalg.solve(flat @ flat.T, flat @ deviation.T).T
    error = (deviation - coefficients @ flat).reshape(rest.shape)
    return float(np.linalg.norm(error[:, :body_vertices], axis=-1).mean())
