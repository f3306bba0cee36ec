"""VAE pose prior (paper §3.4, supplement §E): 32-dim latent over the pose features R_6d(θ) − R_6d(0)
of the body joints (PRIOR_EXCLUDED are left out: the root's global orientation, the face, the hands).

Encoder x → LeakyReLU(256) → LeakyReLU(256) → (μ, log σ²); decoder z → LeakyReLU(256) → LeakyReLU(256)
→ x̂, numpy with analytic gradients, Adam. Loss per sample: Σ (x̂ − x)² + β KL(q(z|x) ‖ N(0, I)). The
paper also uses an angle-difference loss; the 6D squared error is its smooth stand-in here.
"""
import numpy as np

from .nn import Adam, glorot

LATENT = 32
WIDTH = 256
SLOPE = 0.2
PRIOR_EXCLUDED_PREFIXES = ("root", "eye.", "jaw", "finger", "metacarpal")


def body_joints(names):
    """Indices of the joints the prior covers."""
    return [j for j, n in enumerate(names) if not n.startswith(PRIOR_EXCLUDED_PREFIXES)]


def init(rng, inputs):
    shapes = {"e1": (WIDTH, inputs), "e2": (WIDTH, WIDTH), "emu": (LATENT, WIDTH), "elv": (LATENT, WIDTH),
              "d1": (WIDTH, LATENT), "d2": (WIDTH, WIDTH), "d3": (inputs, WIDTH)}
    p = {}
    for k, (r, c) in shapes.items():
        p[k + ".W"] = glorot(rng, r, c, 0.5 if k in ("elv",) else 1.0)
        p[k + ".b"] = np.zeros(r)
    return p


def _lin(p, k, x):
    return x @ p[k + ".W"].T + p[k + ".b"]


def _act(z):
    return np.where(z > 0, z, SLOPE * z)


def encode(p, x):
    """μ [B,32], log σ² [B,32] and the cache."""
    z1 = _lin(p, "e1", x)
    h1 = _act(z1)
    z2 = _lin(p, "e2", h1)
    h2 = _act(z2)
    return _lin(p, "emu", h2), _lin(p, "elv", h2), (x, z1, h1, z2, h2)


def decode(p, z):
    """x̂ [B,n] and the cache."""
    y1 = _lin(p, "d1", z)
    g1 = _act(y1)
    y2 = _lin(p, "d2", g1)
    g2 = _act(y2)
    return _lin(p, "d3", g2), (z, y1, g1, y2, g2)


def _back_lin(p, k, x, dout, grads):
    grads[k + ".W"] = dout.T @ x
    grads[k + ".b"] = dout.sum(axis=0)
    return dout @ p[k + ".W"]


def _dact(z):
    return np.where(z > 0, 1.0, SLOPE)


def loss_and_grads(p, x, eps, beta):
    """Loss (mean per sample), its reconstruction part, and gradients, with noise ``eps`` [B,32]."""
    b = len(x)
    mu, lv, (x0, z1, h1, z2, h2) = encode(p, x)
    z = mu + np.exp(0.5 * lv) * eps
    xh, (zz, y1, g1, y2, g2) = decode(p, z)
    rec = np.sum((xh - x) ** 2) / b
    kl = 0.5 * np.sum(np.exp(lv) + mu**2 - 1 - lv) / b
    grads = {}
    d = 2 * (xh - x) / b
    d = _back_lin(p, "d3", g2, d, grads) * _dact(y2)
    d = _back_lin(p, "d2", g1, d, grads) * _dact(y1)
    dz = _back_lin(p, "d1", zz, d, grads)
    dmu = dz + beta * mu / b
    dlv = dz * eps * 0.5 * np.exp(0.5 * lv) + beta * 0.5 * (np.exp(lv) - 1) / b
    dh2 = dmu @ p["emu.W"]
    grads["emu.W"], grads["emu.b"] = dmu.T @ h2, dmu.sum(axis=0)
    grads["elv.W"], grads["elv.b"] = dlv.T @ h2, dlv.sum(axis=0)
    dh2 = dh2 + dlv @ p["elv.W"]
    d = dh2 * _dact(z2)
    d = _back_lin(p, "e2", h1, d, grads) * _dact(z1)
    _back_lin(p, "e1", x0, d, grads)
    return rec + beta * kl, rec, grads


def train(x, epochs, batch, lr, beta, seed, log=print):
    """Trained VAE parameters on features [N,n]."""
    rng = np.random.default_rng(seed)
    p = init(rng, x.shape[1])
    opt = Adam(p, lr)
    steps, step = epochs * max(1, len(x) // batch), 0
    for epoch in range(epochs):
        order = rng.permutation(len(x))
        rec_sum = 0.0
        for s in range(max(1, len(x) // batch)):
            xb = x[order[s * batch:(s + 1) * batch]]
            _, rec, grads = loss_and_grads(p, xb, rng.normal(size=(len(xb), LATENT)), beta)
            opt.step(grads, lr * 0.5 * (1 + np.cos(np.pi * step / steps)))
            rec_sum += rec
            step += 1
        if epoch % 5 == 4 or epoch == epochs - 1:
            log(f"    prior epoch {epoch + 1}/{epochs}: reconstruction {rec_sum / max(1, len(x) // batch):.4f}")
    return p
