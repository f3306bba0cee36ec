"""Mirror symmetry of the pose correctives by tying parameters (docs/training.md, "Symmetry"), so that a
mirrored pose gives exactly the mirrored body (the base model's invariant, docs/model-format.md
"Skeleton") and no joint's offsets reach the other side through the symmetrisation.

With θ' the mirror pose (θ'_a = (θx, −θy, −θz) of the twin m(a)), the pose features obey
f_a(θ') = s ⊙ f_{m(a)}(θ) with s = nn.MIRROR_SIGNS, and a vertex offset mirrors as M δ_{mirror(v)},
M = diag(−1, 1, 1). A left/right pair (j, m(j)) has one unit (W1, b1, W2, P, A) on j's mask: j evaluates
it on x_j, and m(j) evaluates it on x̃ = s ⊙ f_{m(n(j))}(θ) (what j would see at the mirror pose) and adds
M P_v h at mirror(v). A midline joint (m(j) = j) is its own twin: its unit is evaluated on both x and x̃,
B_j(θ)_v = P_v h(x) + M P_mirror(v) h(x̃), which is mirror-equivariant by construction. Summed over
joints, B(θ')_mirror(v) = M B(θ)_v exactly, during training and in the shipped tensors alike.

The shipped layout stays one group per joint (docs/model-format.md, ``poseCorrectives.*``) with hidden
and output widths 2H and 2C: a midline group holds [h(x); h(x̃)], a lateral group its one network in the
first H and C rows and zeros in the rest (the evaluators need no change)."""
import numpy as np

from .correctives import MM, App, pack_tensors
from .nn import MIRROR_SIGNS

FLIP = np.array([-1.0, 1.0, 1.0])


def tie(groups, masks, joint_mirror, vertex_mirror):
    """(units [(neighbours, verts [V_u], values [V_u])], apps [App], unit [G] of each group): one unit per
    midline group and per left/right pair (on the lower-indexed twin's neighbours and mask), two
    applications each (the plain one, and the mirrored one on the twin's joints and mirror vertices)."""
    index = {j: g for g, (j, _) in enumerate(groups)}
    units, apps, unit_of = [], [], np.full(len(groups), -1)
    for g, (j, nb) in enumerate(groups):
        twin = index[int(joint_mirror[j])]
        if twin < g:
            unit_of[g] = unit_of[twin]
            continue
        k = len(units)
        verts, value = masks[g]
        units.append((list(nb), verts, value))
        apps.append(App(k, np.asarray(nb), False, verts, False))
        apps.append(App(k, np.asarray(joint_mirror)[nb], True, np.asarray(vertex_mirror)[verts], True))
        unit_of[g] = k
    return units, apps, unit_of


def _block_w1(w1, nb_from, nb_to, mirrored, joint_mirror):
    """[H,6 len(nb_to)] W1 [H,6 len(nb_from)] re-indexed onto nb_to's inputs; ``mirrored``: the unit
    evaluated on x̃ (block of joint b moved to m(b)'s place, columns scaled by s)."""
    out = np.zeros((len(w1), 6 * len(nb_to)))
    for l, b in enumerate(nb_from):
        k = nb_to.index(int(joint_mirror[b]) if mirrored else int(b))
        out[:, 6 * k:6 * k + 6] = w1[:, 6 * l:6 * l + 6] * (MIRROR_SIGNS if mirrored else 1.0)
    return out


def tied_export(params, units, unit_of, groups, hidden, output, joint_mirror, vertex_mirror):
    """The wasm/ONNX layout (wasm/src/correctives.rs) of the tied groups, one per joint of ``groups``,
    widths 2H and 2C; metres, mask folded into P, only φ(A) > 0."""
    gjs, gj, w1, b1, w2, b2, gvs, gv, pp = [0], [], [], [], [], [], [0], [], []
    joint_mirror, vertex_mirror = np.asarray(joint_mirror), np.asarray(vertex_mirror)
    for g, (j, _) in enumerate(groups):
        p = params[unit_of[g]]
        nb_u, verts_u, _ = units[unit_of[g]]
        keep = p["a"] > 0
        fold = (np.maximum(p["a"], 0)[:, None, None] * p["P"].reshape(len(verts_u), 3, output))[keep] / MM
        own = verts_u[keep]
        net_w1, net_b1, net_b2 = p["W1"], p["b1"], -p["W2"] @ np.maximum(p["b1"], 0)
        block = np.zeros((2 * output, 2 * hidden))
        block[:output, :hidden] = p["W2"]
        if joint_mirror[j] == j:  # midline: [h(x); h(x̃)] on own ∪ mirror(own)
            nb = list(nb_u)
            first = _block_w1(net_w1, nb_u, nb, False, joint_mirror)
            second = _block_w1(net_w1, nb_u, nb, True, joint_mirror)
            block[output:, hidden:] = p["W2"]
            biases, outs = np.concatenate([net_b1, net_b1]), np.concatenate([net_b2, net_b2])
            rows = {int(v): np.zeros((3, 2 * output)) for v in np.concatenate([own, vertex_mirror[own]])}
            for v, r in zip(own, fold):
                rows[int(v)][:, :output] += r
            for v, r in zip(vertex_mirror[own], fold):
                rows[int(v)][:, output:] += FLIP[:, None] * r
        else:  # lateral: one network (mirrored for the twin), zero-padded to 2H, 2C
            mirrored = nb_u[0] != j
            nb = [int(joint_mirror[b]) for b in nb_u] if mirrored else list(nb_u)
            first = _block_w1(net_w1, nb_u, nb, mirrored, joint_mirror)
            second = np.zeros_like(first)
            biases, outs = np.concatenate([net_b1, np.zeros(hidden)]), np.concatenate([net_b2, np.zeros(output)])
            at = vertex_mirror[own] if mirrored else own
            rows = {int(v): np.concatenate([(FLIP[:, None] if mirrored else 1.0) * r, np.zeros((3, output))], axis=1)
                    for v, r in zip(at, fold)}
        gj += nb
        gjs.append(len(gj))
        w1.append(np.concatenate([first, second]).reshape(-1))
        b1.append(biases)
        w2.append(block)
        b2.append(outs)
        order = sorted(rows)
        gv += order
        gvs.append(len(gv))
        pp.append(np.stack([rows[v] for v in order]) if order else np.zeros((0, 3, 2 * output)))
    return pack_tensors(gjs, gj, w1, b1, w2, b2, gvs, gv, pp)
