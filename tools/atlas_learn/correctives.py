"""Sparse pose correctives (paper §3.3) trained on rest-space targets, in numpy with analytic gradients.

Non-linear (ours): per group g (joint j, neighbours n(j)), h_g = W2 (relu(W1 x_g + b1) − relu(b1)) with
x_g the pose features of n(j); the subtraction makes h_g(0) = 0, so the rest pose gets no offset, and
is exported as b2 = −W2 relu(b1). Offsets δ_g = φ(A_j) ⊙ (P_j h_g), φ = ReLU, P_j and A_j only on the
vertices of the initial mask. Linear (the STAR-style baseline): δ_g = φ(A_j) ⊙ (P_j x_g), same mask.
Loss: Σ_v ‖Σ_g δ_g − δ*‖² in mm² (mean over the batch) + λ Σ φ(A), with A clipped to ≤ 1 so that the
L1 penalty cannot be dodged by scaling P up.

Training works on *units* (one parameter set: W1, b1, W2, P, A) and *applications* (one evaluation of a
unit). An application gathers its unit's inputs from ``joints``, optionally mirrored (x̃ = s ⊙ f, the
mirror of a pose feature, nn.MIRROR_SIGNS), and adds its offsets at ``verts``, optionally mirrored
(x component negated). symmetry.tie builds them so that a left/right pair shares one unit (the twin's
application mirrored) and a midline joint is evaluated on the pose and on its mirror; ``untied`` gives
one unit and one plain application per group.
"""
from typing import NamedTuple

import numpy as np

from .nn import MIRROR_SIGNS, Adam, glorot

MM = 1000.0  # targets are trained in millimetres


class App(NamedTuple):
    """One evaluation of unit ``unit``: inputs from ``joints`` [n] (mirrored by MIRROR_SIGNS if ``signed``),
    offsets added at ``verts`` [V_u] (the unit's mask rows, in order), x negated if ``flip``."""
    unit: int
    joints: np.ndarray
    signed: bool
    verts: np.ndarray
    flip: bool


def untied(groups, masks):
    """(units [(neighbours, verts [V_g], values [V_g])], apps): one unit, one plain application per group."""
    units = [(nb, verts, value) for (_, nb), (verts, value) in zip(groups, masks)]
    apps = [App(k, np.asarray(nb), False, verts, False) for k, (nb, verts, _) in enumerate(units)]
    return units, apps


def init_params(units, hidden, output, linear, rng):
    """Parameters per unit: list of dicts (a [V_u], P [3V_u, C or 6n], W1 [H,6n], b1 [H], W2 [C,H])."""
    out = []
    for nb, verts, value in units:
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


def app_inputs(app, features):
    """[B,6n] the application's inputs from features [B,J,6]."""
    x = features[:, app.joints]
    if app.signed:
        x = x * MIRROR_SIGNS
    return x.reshape(len(features), -1)


def app_raw(p, app, h):
    """[B,V_u,3] P h of one application (before the mask), x negated for a mirrored one."""
    raw = (h @ p["P"].T).reshape(len(h), len(app.verts), 3)
    if app.flip:
        raw = raw * np.array([-1.0, 1.0, 1.0])
    return raw


def predict(params, apps, features, vertex_count):
    """[B,V,3] offsets (training units: mm) for features [B,J,6]."""
    out = np.zeros((len(features), vertex_count, 3))
    for app in apps:
        p = params[app.unit]
        h, _ = group_forward(p, app_inputs(app, features))
        out[:, app.verts] += np.maximum(p["a"], 0)[None, :, None] * app_raw(p, app, h)
    return out


def loss_and_grads(params, apps, features, targets, l1):
    """Loss (mm² per sample + λ Σ φ(A) per application) and per-unit gradients for one batch."""
    b = len(features)
    cache, pred = [], np.zeros(targets.shape)
    for app in apps:
        p = params[app.unit]
        x = app_inputs(app, features)
        h, c = group_forward(p, x)
        raw = app_raw(p, app, h)
        m = np.maximum(p["a"], 0)
        pred[:, app.verts] += m[None, :, None] * raw
        cache.append((x, h, c, raw, m))
    r = pred - targets
    data = float(np.sum(r * r) / b)
    reg = l1 * float(sum(np.maximum(params[app.unit]["a"], 0).sum() for app in apps))
    grads = [{k: np.zeros_like(v) for k, v in p.items()} for p in params]
    for app, (x, h, c, raw, m) in zip(apps, cache):
        p, g = params[app.unit], grads[app.unit]
        dpred = 2.0 * r[:, app.verts] / b
        g["a"] += np.sum(dpred * raw, axis=(0, 2)) * (p["a"] > 0) + l1 * (p["a"] > 0)
        draw = dpred * m[None, :, None]
        if app.flip:  # raw = F (P h) with F = diag(−1, 1, 1), so d(P h) = F d(raw)
            draw = draw * np.array([-1.0, 1.0, 1.0])
        draw = draw.reshape(b, -1)
        g["P"] += draw.T @ h
        if c is not None:
            z1, a1 = c
            dh = draw @ p["P"]
            g["W2"] += dh.T @ a1
            da1 = dh @ p["W2"]
            g["W1"] += (da1 * (z1 > 0)).T @ x
            g["b1"] += np.sum(da1 * ((z1 > 0).astype(float) - (p["b1"] > 0)), axis=0)
    return data + reg, data, grads


def train(units, apps, features, targets, hidden, output, linear, epochs, batch, lr, l1, seed, log=print):
    """Trained parameters (list of dicts, one per unit) on features [N,J,6] and targets [N,V,3] in metres."""
    rng = np.random.default_rng(seed)
    params = init_params(units, hidden, output, linear, rng)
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
            _, data, grads = loss_and_grads(params, apps, features[idx], targets[idx] * MM, l1)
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
    """The wasm/ONNX layout (wasm/src/correctives.rs) of untied groups (one unit each, ``untied``): metres,
    mask folded into P, only φ(A) > 0."""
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
