"""Sparse pose correctives (paper §3.3) trained on rest-space targets, in numpy with analytic gradients.

Non-linear (ours): per group g (joint j, neighbours n(j)), h_g = W2 (relu(W1 x_g + b1) − relu(b1)) with
x_g the pose features of n(j); the subtraction makes h_g(0) = 0, so the rest pose gets no offset, and
is exported as b2 = −W2 relu(b1). Offsets δ_g = φ(A_j) ⊙ (P_j h_g), φ = ReLU, P_j and A_j only on the
vertices of the initial mask. Linear (the STAR-style baseline): δ_g = φ(A_j) ⊙ (P_j x_g), same mask.
Loss: Σ_v ‖Σ_g δ_g − δ*‖² in mm² (mean over the batch) + λ Σ φ(A), with A clipped to ≤ 1 so that the
L1 penalty cannot be dodged by scaling P up.
"""
import numpy as np

from .nn import Adam, glorot

MM = 1000.0  # targets are trained in millimetres


def init_params(groups, masks, hidden, output, linear, rng):
    """Parameters per group: list of dicts."""
    out = []
    for (j, nb), (verts, value) in zip(groups, masks):
        fin = 6 * len(nb)
        width = fin if linear else output
        p = {"a": value.astype(np.float64).copy(), "P": np.zeros((len(verts) * 3, width))}
        if not linear:
            p["W1"] = glorot(rng, hidden, fin, 2.0)
            p["b1"] = rng.normal(0.0, 0.1, hidden)
            p["W2"] = glorot(rng, output, hidden)
        out.append(p)
    return out


def group_forward(p, x):
    """h [B,C] of one group from its features x [B,6n] (x itself for the linear form) and the cache."""
    if "W1" not in p:
        return x, None
    z1 = x @ p["W1"].T + p["b1"]
    a1 = np.maximum(z1, 0) - np.maximum(p["b1"], 0)
    return a1 @ p["W2"].T, (z1, a1)


def predict(params, groups, masks, features, vertex_count):
    """[B,V,3] offsets (training units: mm) for features [B,J,6]."""
    out = np.zeros((len(features), vertex_count, 3))
    for p, (j, nb), (verts, _) in zip(params, groups, masks):
        h, _ = group_forward(p, features[:, nb].reshape(len(features), -1))
        raw = (h @ p["P"].T).reshape(len(features), len(verts), 3)
        out[:, verts] += np.maximum(p["a"], 0)[None, :, None] * raw
    return out


def loss_and_grads(params, groups, masks, features, targets, l1):
    """Loss (mm² per sample + λ Σφ(A)) and per-group gradients for one batch."""
    b = len(features)
    cache, pred = [], np.zeros(targets.shape)
    for p, (j, nb), (verts, _) in zip(params, groups, masks):
        x = features[:, nb].reshape(b, -1)
        h, c = group_forward(p, x)
        raw = (h @ p["P"].T).reshape(b, len(verts), 3)
        m = np.maximum(p["a"], 0)
        pred[:, verts] += m[None, :, None] * raw
        cache.append((x, h, c, raw, m))
    r = pred - targets
    data = float(np.sum(r * r) / b)
    reg = l1 * float(sum(np.maximum(p["a"], 0).sum() for p in params))
    grads = []
    for p, (j, nb), (verts, _), (x, h, c, raw, m) in zip(params, groups, masks, cache):
        dpred = 2.0 * r[:, verts] / b
        g = {"a": np.sum(dpred * raw, axis=(0, 2)) * (p["a"] > 0) + l1 * (p["a"] > 0)}
        draw = (dpred * m[None, :, None]).reshape(b, -1)
        g["P"] = draw.T @ h
        if c is not None:
            z1, a1 = c
            dh = draw @ p["P"]
            g["W2"] = dh.T @ a1
            da1 = dh @ p["W2"]
            g["W1"] = (da1 * (z1 > 0)).T @ x
            g["b1"] = np.sum(da1 * ((z1 > 0).astype(float) - (p["b1"] > 0)), axis=0)
        grads.append(g)
    return data + reg, data, grads


def train(groups, masks, features, targets, hidden, output, linear, epochs, batch, lr, l1, seed, log=print):
    """Trained parameters (list of dicts) on features [N,J,6] and targets [N,V,3] in metres."""
    rng = np.random.default_rng(seed)
    params = init_params(groups, masks, hidden, output, linear, rng)
    flat = {f"{g}.{k}": v for g, p in enumerate(params) for k, v in p.items()}
    opt = Adam(flat, lr)
    n = len(features)
    steps = epochs * max(1, n // batch)
    step = 0
    for epoch in range(epochs):
        order = rng.permutation(n)
        total = 0.0
        for s in range(max(1, n // batch)):
            idx = np.sort(order[s * batch:(s + 1) * batch])
            _, data, grads = loss_and_grads(params, groups, masks, features[idx], targets[idx] * MM, l1)
            lr_now = lr * 0.5 * (1 + np.cos(np.pi * step / steps))
            opt.step({f"{g}.{k}": v for g, gr in enumerate(grads) for k, v in gr.items()}, lr_now)
            for p in params:
                np.minimum(p["a"], 1.0, out=p["a"])
            total += data
            step += 1
        kept = sum(int((p["a"] > 0).sum()) for p in params)
        log(f"    {'linear' if linear else 'non-linear'} epoch {epoch + 1}/{epochs}: "
            f"{total / max(1, n // batch) / targets.shape[1]:.4f} mm² per vertex, {kept} mask entries")
    return params


def export(params, groups, masks, hidden, output):
    """The wasm/ONNX layout (wasm/src/correctives.rs): metres, mask folded into P, only φ(A) > 0."""
    gjs, gj, w1, b1, w2, b2, gvs, gv, pp = [0], [], [], [], [], [], [0], [], []
    for p, (j, nb), (verts, _) in zip(params, groups, masks):
        keep = p["a"] > 0
        gj += nb
        gjs.append(len(gj))
        w1.append(p["W1"].reshape(-1))
        b1.append(p["b1"])
        w2.append(p["W2"])
        b2.append(-p["W2"] @ np.maximum(p["b1"], 0))
        folded = (np.maximum(p["a"], 0)[:, None, None] * p["P"].reshape(len(verts), 3, output))[keep] / MM
        gv += verts[keep].tolist()
        gvs.append(len(gv))
        pp.append(folded)
    return pack_tensors(gjs, gj, w1, b1, w2, b2, gvs, gv, pp)


def pack_tensors(gjs, gj, w1, b1, w2, b2, gvs, gv, pp):
    """Per-group lists -> the model's ``poseCorrectives.*`` tensors (layout in docs/model-format.md)."""
    return {
        "poseCorrectives.groupJointStart": np.array(gjs, np.uint32),
        "poseCorrectives.groupJoints": np.array(gj, np.uint32),
        "poseCorrectives.w1": np.concatenate(w1).astype(np.float32),
        "poseCorrectives.b1": np.stack(b1).astype(np.float32),
        "poseCorrectives.w2": np.stack(w2).astype(np.float32),
        "poseCorrectives.b2": np.stack(b2).astype(np.float32),
        "poseCorrectives.groupVertexStart": np.array(gvs, np.uint32),
        "poseCorrectives.groupVertices": np.array(gv, np.uint32),
        "poseCorrectives.P": np.concatenate(pp).astype(np.float32),
    }
