"""Bony landmarks that soft tissue must not move (issue 11): the crotch, the acromions and the fingertips.

Removing the skeleton's span from the residuals (``decouple.SkeletonSpan``) leaves the crotch height and
the shoulder width free: thicker thighs lower the lowest point between the legs, a larger deltoid
widens the shoulders. Both are skeletal measures (inseam, biacromial width), so the surface basis must
keep them. So is the arm span, fingertip to fingertip: the span's smooth removal (``decouple``) leaves
the fingertips free by up to 3 mm at ±2.5σ (300 + 50 bodies; 0.05 mm with them held). Each landmark coordinate is held by a smooth correction instead of by fixing the coordinate
(which would leave a step as large as the neighbours' displacement at the patch's edge): a residual r
becomes r − Σ_i c_i g_i, where g_i is a compactly supported bump (Wendland C², radius ``RADIUS``) along
the landmark's axis centred on it, taken orthogonal to the span, and c solves "every landmark
coordinate of the result is 0". The result stays orthogonal to the span and changes only near the
landmarks.

The landmarks are picked on the mean body by the same anatomical definitions as the independent
measurements of ``tools/atlas_check/measures.py`` (implemented again here, so that the check does not
measure the build with the build's own code):
- crotch: the midline body vertices (their own mirror twin) within ``CROTCH_BAND`` above the lowest one,
  height only (the inseam is the lowest midline vertex's height);
- acromion: on each side the highest body vertex within ``ACROMION_RADIUS`` (in x and z) of the vertical
  line through the glenohumeral joint (upperarm01), all three coordinates;
- fingertip: on each side the body vertex farthest from the wrist joint among those whose largest skin
  weight is on the middle finger's last joint (finger3-3), all three coordinates (the check takes the
  vertex of the middle_finger_tip keypoint instead).
"""
from dataclasses import dataclass

import numpy as np

CROTCH_BAND = 0.01
ACROMION_RADIUS = 0.015
# Support of each correction bump [m]: wider than the landmark patches so that the correction fades over
# several rings of the base mesh (its edges around the crotch and shoulder are ~1-2 cm long).
RADIUS = 0.08
# Relative singular value below which the landmark system is treated as rank deficient (crotch-band
# vertices a few millimetres apart have nearly equal bumps).
RCOND = 1e-8


def wendland(r):
    """Wendland's C² function (1 − r)⁴(4r + 1) for r < 1, else 0: smooth, compactly supported, positive definite."""
    r = np.minimum(np.asarray(r, dtype=np.float64), 1.0)
    return (1.0 - r) ** 4 * (4.0 * r + 1.0)


def crotch_vertices(template, mirror, body_vertices, band=CROTCH_BAND):
    """Indices of the midline body vertices within ``band`` [m] above the lowest midline vertex of
    ``template`` [V,3] (``mirror`` [V]: each vertex's twin)."""
    midline = np.flatnonzero(mirror[:body_vertices] == np.arange(body_vertices))
    y = template[midline, 1]
    return midline[y < y.min() + band]


def acromion_vertex(template, joint, body_vertices, radius=ACROMION_RADIUS):
    """Index of the highest body vertex of ``template`` [V,3] within ``radius`` in x and z of the vertical
    line through ``joint`` [3] and above it."""
    x = template[:body_vertices]
    near = np.flatnonzero((np.abs(x[:, 0] - joint[0]) < radius) & (np.abs(x[:, 2] - joint[2]) < radius)
                          & (x[:, 1] > joint[1]))
    if len(near) == 0:
        raise ValueError("no body vertex above the shoulder joint within the acromion radius")
    return int(near[np.argmax(x[near, 1])])


def fingertip_vertex(template, dominant, fingertip_joint, wrist, body_vertices):
    """Index of the body vertex of ``template`` [V,3] farthest from ``wrist`` [3] among those whose
    ``dominant`` [V] skin joint is ``fingertip_joint``."""
    near = np.flatnonzero(dominant[:body_vertices] == fingertip_joint)
    if len(near) == 0:
        raise ValueError("no body vertex is skinned mostly to the fingertip joint")
    return int(near[np.argmax(np.linalg.norm(template[near] - wrist, axis=1))])


def landmark_coordinates(template, mirror, body_vertices, shoulder_joints, fingertips=()):
    """[(vertex, axis)] the held coordinates: the crotch band's heights, then x, y, z of the acromions and
    of the ``fingertips`` (vertex indices). ``shoulder_joints``: the rest positions [3] of upperarm01.L
    and upperarm01.R."""
    held = [(int(v), 1) for v in crotch_vertices(template, mirror, body_vertices)]
    points = [acromion_vertex(template, joint, body_vertices) for joint in shoulder_joints] + [int(v) for v in fingertips]
    for v in points:
        held += [(v, axis) for axis in range(3)]
    return held


@dataclass(frozen=True)
class LandmarkHold:
    """Smooth corrections that zero the coordinates ``index`` [k] (flat V·3 indices) of a residual:
    ``fields`` [k, V·3] the bumps (orthogonal to the span they were built with) and ``solve`` [k, k] the
    pseudo-inverse of their values at the held coordinates."""

    index: np.ndarray
    fields: np.ndarray
    solve: np.ndarray

    @classmethod
    def of(cls, template, held, body_vertices, span=None, radius=RADIUS):
        """Bumps for the coordinates ``held`` [(vertex, axis)] of ``template`` [V,3] over its body vertices,
        made orthogonal to ``span`` (a ``decouple.SkeletonSpan``; None: not)."""
        count = len(template)
        fields = np.zeros((len(held), count, 3))
        for i, (v, axis) in enumerate(held):
            r = np.linalg.norm(template[:body_vertices] - template[v], axis=1) / radius
            fields[i, :body_vertices, axis] = wendland(r)
        fields = fields.reshape(len(held), -1)
        if span is not None:
            fields = span.remove(fields)
        index = np.array([3 * v + axis for v, axis in held], dtype=np.int64)
        return cls(index, fields, np.linalg.pinv(fields[:, index].T, rcond=RCOND))

    def remove(self, residuals):
        """[N, V·3] residuals [N, V·3] with their held coordinates brought to 0 by the bumps."""
        residuals = np.asarray(residuals, dtype=np.float64)
        return residuals - (residuals[:, self.index] @ self.solve.T) @ self.fields
