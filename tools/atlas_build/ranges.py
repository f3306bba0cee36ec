"""Attribute ranges capped where a single edit would fold the skin (issue 11, item 2).

At θ = 0 every attribute moves the rest surface along one vertex field: a bone length ℓ exactly
linearly, x(ℓ) = x + ℓ D (its transforms are translations of the subtrees), a scale σ through
g(σ) = (2^σ − 1)/ln 2, x = x + g D (a scale of the subtree about its joint). D = ∂x/∂ℓ_a at 0 is
``decouple.attribute_fields``. So whether an attribute alone folds a face is a polynomial question.
For a corner triangle (p_{c-1}, p_c, p_{c+1}) of a quad, e1 = p_{c+1} − p_c, e2 = p_{c-1} − p_c and
the same differences d1, d2 of D, the edited normal is n(g) = (e1 + g d1) × (e2 + g d2), and

    n(g) · n(0) = |n|² + g (e1 × d2 + d1 × e2) · n + g² (d1 × d2) · n,

the quantity ``tools/atlas_check/folds.py`` tests for ≤ 0 (its corner definition: a quad is inverted
when any of its four corners turns). The roots nearest 0 over every corner of a level bound the
values of g the attribute may take alone without inverting anything there.

The build first smooths the skin weights where a range reaches a fold (``smooth_where_folding``: only
the folding quads' vertices, their one-ring and mirror images, a few rounds), then caps each slider
range at ``MARGIN`` times the bound, at the base level and at ``ultra`` (the viewer's finest level,
whose weights are the subdivided ones), keeping the smaller. Both act only where a range reaches a
fold; the other ranges stay as the writer sets them (±max(4σ, floor)). The bound is per attribute:
several attributes edited together (all at their minimum, the skeleton prior's bodies) can still fold
(tools/atlas_check measures them); ``combined_fold_free_ranges`` (on by default; the build's ``--per-attribute-fold-caps-only`` turns it off)
also caps families and pairs of attributes edited together.
"""
import numpy as np
import scipy.sparse as sp

from tools.atlas_ref import subdivision as sd

from .decouple import attribute_fields, transform_derivatives
from .writer import rounded_inwards

# Fraction of the fold-free interval a range may use: room for the mean body's neighbours (the bound
# is computed on the template) and for the correctives at θ = 0 (learned after the build).
MARGIN = 0.8
# Smoothing aims at ranges fold-free up to 1/SMOOTHING_MARGIN of their width (1: the range itself);
# measured on the committed weights, 0.5 moved up to 64 % of a vertex's weight over 40 % of the mesh
# without reaching its aim, 1.0 moved weights on 19 % of the vertices.
SMOOTHING_MARGIN = 1.0
LEVELS = (0, 2)
# Weight smoothing where a range would fold (``smooth_where_folding``): step size, rounds per attribute
# and sweeps over the attributes.
SMOOTHING_ALPHA = 0.5
SMOOTHING_ROUNDS = 20
SMOOTHING_PASSES = 1


def corner_polynomials(rest, quads, field):
    """(a0, a1, a2) [F·4] each: n(g)·n(0) = a0 + a1 g + a2 g² for every corner of ``quads`` [F,4] on
    ``rest`` [V,3] moved by g·``field`` [V,3] (corner c of quad f at row 4f + c)."""
    p, d = rest[quads], field[quads]
    e1, e2 = np.roll(p, -1, axis=1) - p, np.roll(p, 1, axis=1) - p
    d1, d2 = np.roll(d, -1, axis=1) - d, np.roll(d, 1, axis=1) - d
    n = np.cross(e1, e2)
    a0 = np.einsum("fci,fci->fc", n, n).ravel()
    a1 = np.einsum("fci,fci->fc", np.cross(e1, d2) + np.cross(d1, e2), n).ravel()
    a2 = np.einsum("fci,fci->fc", np.cross(d1, d2), n).ravel()
    return a0, a1, a2


def first_roots(a0, a1, a2):
    """(lowest, highest) [F·4]: per corner, the largest negative and the smallest positive root of
    a0 + a1 g + a2 g² (a0 > 0), −inf / +inf where there is none."""
    linear = np.abs(a2) <= 1e-12 * (np.abs(a1) + a0)
    with np.errstate(divide="ignore", invalid="ignore"):
        disc = a1 ** 2 - 4 * a2 * a0
        root = np.sqrt(np.where(disc >= 0, disc, np.nan))
        roots = np.stack([np.where(linear & (a1 != 0), -a0 / a1, np.nan),
                          np.where(~linear, (-a1 - root) / (2 * a2), np.nan),
                          np.where(~linear, (-a1 + root) / (2 * a2), np.nan)])
    lowest = np.where(roots < 0, roots, -np.inf).max(axis=0)
    highest = np.where(roots > 0, roots, np.inf).min(axis=0)
    return lowest, highest


def corner_roots(rest, quads, field):
    """(lowest, highest): the largest negative and the smallest positive g [scalars] at which a corner
    of ``quads`` [F,4] on ``rest`` [V,3] moved by g·``field`` [V,3] turns against its rest normal
    (−inf / +inf when none does)."""
    lowest, highest = first_roots(*corner_polynomials(rest, quads, field))
    return lowest.max(), highest.min()


def to_field(value, is_scale):
    """The field coefficient g of attribute value ``value`` (inverse of ``to_attribute``)."""
    return (2.0 ** value - 1.0) / np.log(2.0) if is_scale else value


def to_attribute(g, is_scale):
    """The attribute value [log2 for scales, m for lengths] whose field coefficient is ``g``."""
    if not is_scale:
        return g
    return np.log2(1.0 + np.log(2.0) * g) if 1.0 + np.log(2.0) * g > 0 else -np.inf


def level_meshes(template, quads, skin_idx, skin_w, joints, levels=LEVELS):
    """[(rest [V_l,3], quads [F_l,4], skin indices [V_l,8], weights [V_l,8])] of the template at ``levels``
    (Catmull-Clark steps; the weights of a level as the viewer derives them)."""
    out = []
    for steps in levels:
        stencil, faces = sd.lod_stencil(quads, len(template), steps)
        indices, weights = sd.lod_levels_skin(quads, len(template), steps, skin_idx, skin_w, joints)
        out.append((stencil @ template, faces, indices, weights))
    return out


def fold_free_ranges(rig, template, quads, skin_idx, skin_w, lo, hi, margin=MARGIN, levels=LEVELS):
    """(lo', hi', bound_lo, bound_hi) [A]: the ranges ``lo``, ``hi`` [A] capped at ``margin`` times each
    attribute's fold-free interval at every level, and those intervals (in attribute units)."""
    dg = transform_derivatives(rig)
    count = len(lo)
    bound_lo, bound_hi = np.full(count, -np.inf), np.full(count, np.inf)
    for rest, faces, indices, weights in level_meshes(template, quads, skin_idx, skin_w, rig.joint_count, levels):
        for a in range(count):
            field = attribute_fields(dg[a : a + 1], indices, weights, rest)[0]
            g_lo, g_hi = corner_roots(rest, faces, field)
            bound_lo[a] = max(bound_lo[a], to_attribute(g_lo, rig.attr_is_scale[a]))
            bound_hi[a] = min(bound_hi[a], to_attribute(g_hi, rig.attr_is_scale[a]))
    capped_lo = np.where(margin * bound_lo > lo, rounded_inwards(margin * bound_lo), lo)
    capped_hi = np.where(margin * bound_hi < hi, rounded_inwards(margin * bound_hi), hi)
    return capped_lo, capped_hi, bound_lo, bound_hi


def neighbour_mean(quads, count):
    """[V,V] sparse: row v averages v's edge neighbours in ``quads`` [F,4]."""
    rows = np.concatenate([quads[:, k] for k in range(4)])
    cols = np.concatenate([quads[:, (k + 1) % 4] for k in range(4)])
    adjacency = sp.coo_matrix((np.ones(len(rows)), (rows, cols)), shape=(count, count)).tocsr()
    adjacency = ((adjacency + adjacency.T) > 0).astype(np.float64)
    degree = np.asarray(adjacency.sum(axis=1)).ravel()
    return sp.diags(1.0 / np.maximum(degree, 1.0)) @ adjacency


def dense_fields(dg, weights, rest):
    """[V,3] D(x) = Σ_j W_vj ∂G_j/∂ℓ [x; 1] for one attribute's ``dg`` [J,4,4] and dense ``weights`` [V,J]."""
    linear = (weights @ dg[:, :3, :3].reshape(len(dg), 9)).reshape(-1, 3, 3)
    return np.einsum("vij,vj->vi", linear, rest) + weights @ dg[:, :3, 3]


def smooth_where_folding(rig, template, quads, dense, vertex_mirror, body_vertices, lo, hi, margin=SMOOTHING_MARGIN,
                         rounds=SMOOTHING_ROUNDS, passes=SMOOTHING_PASSES):
    """Dense skin weights [V,J] smoothed only where an attribute alone, inside its range ``lo``..``hi`` [A]
    widened by 1/``margin``, would fold a corner of the template: the vertices of those quads and their
    one-ring (and the mirror images, so the weights stay symmetric) take the mean of themselves and their
    neighbours, ``SMOOTHING_ALPHA`` of the way, until the attribute folds nothing there or ``rounds`` are
    spent; ``passes`` sweeps over the attributes (smoothing for one can move another's bound). Returns
    (weights, per-attribute rounds used [A])."""
    weights = np.array(dense, dtype=np.float64)
    mean = neighbour_mean(quads, len(template))
    dg = transform_derivatives(rig)
    used = np.zeros(len(lo), dtype=np.int64)
    body = np.arange(len(template)) < body_vertices
    for _ in range(passes):
        for a in range(len(lo)):
            g_lo = to_field(lo[a] / margin, rig.attr_is_scale[a])
            g_hi = to_field(hi[a] / margin, rig.attr_is_scale[a])
            for _ in range(rounds):
                lowest, highest = first_roots(*corner_polynomials(template, quads, dense_fields(dg[a], weights, template)))
                folding = np.flatnonzero(((lowest > g_lo) | (highest < g_hi)).reshape(-1, 4).any(axis=1))
                if len(folding) == 0:
                    break
                region = np.zeros(len(template), dtype=bool)
                region[quads[folding].ravel()] = True
                region |= (mean @ region.astype(np.float64)) > 0
                region |= region[vertex_mirror]
                region &= body
                weights[region] += SMOOTHING_ALPHA * ((mean @ weights)[region] - weights[region])
                used[a] += 1
    return weights, used



# A quad is in an attribute's transition zone where the blended transform derivative Σ_k w_k ∂G_k/∂ℓ_a
# (a [3,4] matrix per vertex) differs between its corners by more than this: elsewhere the attribute moves
# the quad by one affine map, a translation or a scale of the subtree, which cannot fold it, so two
# attributes can only fold a quad together where both zones meet.
TRANSITION = 1e-3
COMBINED_PASSES = 2


def attribute_family(name):
    """The family of an attribute name: its first two dot-separated parts (``length.neck.lower`` →
    ``length.neck``, ``length.hip.width.L`` → ``length.hip``): the attributes of one body segment and its twin."""
    return ".".join(name.split(".")[:2])


def transition_quads(dg, skin_idx, skin_w, quads):
    """[A,F] bool: the quads [F,4] whose corners' blended transform derivatives differ, per attribute
    (``dg`` [A,J,4,4], skin [V,8])."""
    idx = skin_idx.astype(np.int64)
    out = np.empty((len(dg), len(quads)), dtype=bool)
    for a, d in enumerate(dg):
        blended = np.einsum("vk,vkij->vij", skin_w, d[idx][:, :, :3, :]).reshape(len(idx), 12)
        out[a] = np.ptp(blended[quads], axis=1).max(axis=-1) > TRANSITION
    return out


class CombinedFolds:
    """Fold-free factors of edits of several attributes at once, on the levels of ``level_meshes``.

    An edit u [A] (attribute units) moves the rest surface along F(u) = Σ_a g_a(u_a) D_a, exactly for
    lengths (translations of subtrees add) and to first order for scales (a scale's g multiplies its
    children's lengths); ``factor(u)`` is the smallest positive t at which t·F(u) turns a corner (module
    docstring), +inf when none does. The build's result is checked exactly by tools/atlas_check."""

    def __init__(self, dg, is_scale, meshes):
        self.is_scale = np.asarray(is_scale, dtype=bool)
        self.levels = [(rest, faces, attribute_fields(dg, indices, weights, rest), transition_quads(dg, indices, weights, faces))
                       for rest, faces, indices, weights in meshes]
        self.support = self.levels[0][3]

    def field_coefficients(self, u):
        """[A] g_a(u_a): the field coefficients of the edit ``u`` [A]."""
        return np.where(self.is_scale, (2.0 ** u - 1.0) / np.log(2.0), u)

    def corner_factors(self, u):
        """[(quads, [Q·4] factors)] per level: for the quads in the transition zones of ``u``'s attributes
        (elsewhere t·F(u) moves a quad by a translation or a positive scale and cannot turn it), per corner
        the smallest positive t at which t·F(u) turns it."""
        g = self.field_coefficients(u)
        active = np.flatnonzero(g)
        out = []
        for rest, faces, fields, support in self.levels:
            quads = np.flatnonzero(support[active].any(axis=0))
            field = np.tensordot(g[active], fields[active], axes=1)
            out.append((quads, first_roots(*corner_polynomials(rest, faces[quads], field))[1]))
        return out

    def factor(self, u):
        """The smallest positive t at which t·u folds a corner at any level (+inf when none)."""
        return min((f.min() if len(f) else np.inf) for _, f in self.corner_factors(u))


def overlapping_pairs(support, families):
    """[(a, b)]: attribute pairs of different families whose transition zones share a quad (support [A,F])."""
    s = support.astype(np.float64)
    shared = (s @ s.T) > 0
    return [(a, b) for a in range(len(families)) for b in range(a + 1, len(families))
            if shared[a, b] and families[a] != families[b]]


def combined_fold_free_ranges(dg, is_scale, names, meshes, lo, hi, margin=MARGIN, passes=COMBINED_PASSES):
    """(lo', hi', caps): the ranges ``lo``, ``hi`` [A] further capped where attributes edited together fold
    a quad, and the list of caps made [(label, attribute names, factor t*)].

    Edits tried, in this order and repeated up to ``passes`` times until none caps: each family
    (``attribute_family``) all at its minimum and all at its maximum (a neck's four lengths at their minimum
    add up to a neck shorter than it is), then each pair of attributes of different families whose
    transition zones meet, at the four corners of their ranges (a short upper arm with a narrow shoulder).
    An edit u that folds at t* < 1/``margin`` caps the extremes it uses to ``margin``·t*·u (in field
    coefficients, as ``fold_free_ranges`` caps one attribute).

    Measured on the committed model (format 2; tools/atlas_check's counts): every clamped skeleton-prior
    body fold-free (1,000 at base, the first 200 at ultra), all at min 298 → 12 quads at base, 3,782 → 98 at ultra. Not tried
    here: every attribute at its minimum at once. Shrinking the attributes that meet where that body folds
    until it folds nothing was tried and dropped: it took scale.head's minimum from −0.5 to −0.22 and the
    thigh's from −11.4 to −5.9 cm; a fold-free "all at min" needs limits on sums along a chain (the rig
    clamps each attribute alone)."""
    lo, hi = np.array(lo, dtype=np.float64), np.array(hi, dtype=np.float64)
    folds = CombinedFolds(dg, is_scale, meshes)
    families = [attribute_family(n) for n in names]
    pairs = overlapping_pairs(folds.support, families)
    caps = []

    def cap(label, u, members):
        t = folds.factor(u)
        if not t < 1.0 / margin:
            return False
        g = margin * t * folds.field_coefficients(u)
        for a in np.flatnonzero(members):
            value = float(rounded_inwards(to_attribute(g[a], is_scale[a])))
            if u[a] < 0:
                lo[a] = max(lo[a], value)
            else:
                hi[a] = min(hi[a], value)
        caps.append((label, [names[a] for a in np.flatnonzero(members)], float(t)))
        return True

    def edit(members, sides):
        u = np.zeros(len(lo))
        u[members] = np.where(sides, hi[members], lo[members])
        return u

    for _ in range(passes):
        changed = False
        for family in dict.fromkeys(families):
            members = np.array([f == family for f in families])
            for side in (False, True):
                u = edit(members, np.full(members.sum(), side))
                changed |= cap(f"{family} all {'max' if side else 'min'}", u, members)
        for a, b in pairs:
            for sides in ((False, False), (False, True), (True, False), (True, True)):
                members = np.zeros(len(lo), dtype=bool)
                members[[a, b]] = True
                u = edit(members, np.array(sides))
                changed |= cap(f"{names[a]} {'max' if sides[0] else 'min'}, {names[b]} {'max' if sides[1] else 'min'}",
                               u, members)
        if not changed:
            break
    return lo, hi, caps
