"""Mirror-symmetric export of the trained correctives, so that a mirrored pose gives exactly the mirrored
body (the base model's invariant, docs/model-format.md "Skeleton").

With θ' the mirror pose (θ'_a = (θx, −θy, −θz) of the twin m(a)), the pose features obey
f_a(θ') = s ⊙ f_{m(a)}(θ) with s = (1, −1, −1, −1, 1, 1). Each shipped group g (joint j, twin group g' of
m(j), g' = g on the midline) evaluates both trained networks, h = [h_g(x_g); h_g'(x̃)] with x̃ the twin's
input at θ' (a signed permutation of x_g, folded into W1), and
    B_g(θ)_v = ½ [P_g,v h_g(x_g) + M P_g',mirror(v) h_g'(x̃)],   M = diag(−1, 1, 1),
on the union of g's mask and the mirror of g''s. Summed over groups, B(θ')_mirror(v) = M B(θ)_v exactly.
Hidden and output widths double (2H, 2C)."""
import numpy as np

from .correctives import MM, pack_tensors

SIGNS = np.array([1.0, -1.0, -1.0, -1.0, 1.0, 1.0])


def _folded(p, verts, output):
    """{vertex: [3,C]} of one trained group, mask folded in, metres; only φ(A) > 0."""
    keep = p["a"] > 0
    rows = np.maximum(p["a"], 0)[:, None, None] * p["P"].reshape(len(verts), 3, output) / MM
    return dict(zip(verts[keep].tolist(), rows[keep]))


def symmetric_export(params, groups, masks, hidden, output, joint_mirror, vertex_mirror):
    """The wasm/ONNX layout (wasm/src/correctives.rs) of the symmetrised groups, widths 2H and 2C."""
    index = {j: g for g, (j, _) in enumerate(groups)}
    gjs, gj, w1, b1, w2, b2, gvs, gv, pp = [0], [], [], [], [], [], [0], [], []
    flip = np.array([-1.0, 1.0, 1.0])[:, None]
    for g, (j, nb) in enumerate(groups):
        t = index[int(joint_mirror[j])]
        p, q = params[g], params[t]
        twin_nb = groups[t][1]
        w1_twin = np.zeros((hidden, 6 * len(nb)))
        for l, b in enumerate(twin_nb):
            k = nb.index(int(joint_mirror[b]))
            w1_twin[:, 6 * k:6 * k + 6] = q["W1"][:, 6 * l:6 * l + 6] * SIGNS
        gj += nb
        gjs.append(len(gj))
        w1.append(np.concatenate([p["W1"], w1_twin]).reshape(-1))
        b1.append(np.concatenate([p["b1"], q["b1"]]))
        block = np.zeros((2 * output, 2 * hidden))
        block[:output, :hidden], block[output:, hidden:] = p["W2"], q["W2"]
        w2.append(block)
        b2.append(np.concatenate([-p["W2"] @ np.maximum(p["b1"], 0), -q["W2"] @ np.maximum(q["b1"], 0)]))
        own, twin = _folded(p, masks[g][0], output), _folded(q, masks[t][0], output)
        mirrored = {int(vertex_mirror[u]): flip * rows for u, rows in twin.items()}
        verts = sorted(set(own) | set(mirrored))
        rows = np.zeros((len(verts), 3, 2 * output))
        for r, v in enumerate(verts):
            if v in own:
                rows[r, :, :output] = 0.5 * own[v]
            if v in mirrored:
                rows[r, :, output:] = 0.5 * mirrored[v]
        gv += verts
        gvs.append(len(gv))
        pp.append(rows)
    return pack_tensors(gjs, gj, w1, b1, w2, b2, gvs, gv, pp)
