"""What storing a tensor as IEEE float16 costs in vertex position, measured on bodies from the prior.

``python -m tools.atlas_check.precision [--model DIR] [--bodies 200] [--seed 0]`` measures a model
folder whose bases are still float32 (a version-1 model such as the committed one before the v2
rebuild, or any float32 build): for each candidate tensor, the largest and the mean per-vertex distance
(mm) between the body evaluated with the float32 tensor and with its float16 rounding. The build
(tools/atlas_build/writer.py) and the learned step (tools/atlas_learn/output.py) call the same
functions on the float32 values they are about to round, and record the figures in model.json
(``statistics.float16`` and ``learned.poseCorrectives.float16``), so every shipped model carries its own.

Bodies: surface coefficients β^s ~ N(0,1) (the bases are scaled so), expression coefficients uniform in
[0,1] all at once (the sliders' range; a larger sum than any real face), pose angles uniform inside the
joint limits (the root left at rest: it moves no corrective).
"""
import argparse
import json
from pathlib import Path

import numpy as np

from tools.atlas_ref import forward as fw
from tools.atlas_ref.io import Model

REPO = Path(__file__).resolve().parents[2]
DEFAULT_MODEL = REPO / "public" / "models" / "default"
BODIES = 200
SEED = 0


def half(a):
    """``a`` rounded to float16 (round to nearest even) and back to float64: the values a reader sees."""
    return np.asarray(a, dtype=np.float32).astype(np.float16).astype(np.float64)


def _distances_mm(offsets):
    """[N,V*3] offset errors (m) -> max and mean per-vertex distance (mm)."""
    d = np.linalg.norm(offsets.reshape(len(offsets), -1, 3), axis=2) * 1000.0
    return {"maxMm": float(d.max()), "meanMm": float(d.mean())}


def basis_error_mm(basis, coefficients):
    """Vertex error of float16 storage of a blend basis.

    basis: [C,R,3] float32 values as built; coefficients: [N,C] one body per row.
    Returns {maxMm, meanMm} of |Σ_c β_c (half(B_c) − B_c)| over the N bodies and R rows."""
    b = np.asarray(basis, dtype=np.float32).astype(np.float64).reshape(len(basis), -1)
    return _distances_mm(np.asarray(coefficients, dtype=np.float64) @ (half(b) - b))


def surface_coefficients(count, components, seed=SEED):
    """[N,S] surface coefficients from the prior, N(0,1)."""
    return np.random.default_rng(seed).standard_normal((count, components))


def expression_coefficients(count, expressions, seed=SEED):
    """[N,E] expression coefficients, uniform in [0,1] (every expression at once)."""
    return np.random.default_rng(seed + 1).uniform(0.0, 1.0, (count, expressions))


def limit_poses(lower, upper, count, seed=SEED):
    """[N,J,3] pose angles uniform inside [lower, upper] ([J,3] radians); the root at rest."""
    u = np.random.default_rng(seed + 2).uniform(0.0, 1.0, (count, *np.shape(lower)))
    poses = np.asarray(lower) + u * (np.asarray(upper) - np.asarray(lower))
    poses[:, 0] = 0.0
    return poses


def corrective_error_mm(model, p, poses):
    """Vertex error of float16 storage of the correctives' P.

    model: a Model with the ``poseCorrectives.*`` tensors; p: [E,3,C] float32 P as trained; poses:
    [N,J,3]. B^p is linear in P, so the error is B^p evaluated with P := half(P) − P."""
    p32 = np.asarray(p, dtype=np.float32).astype(np.float64)
    diff = Model(model.meta, {**model.t, "poseCorrectives.P": half(p32) - p32})
    offsets = np.stack([fw.pose_correctives(diff, theta) for theta in poses])
    return _distances_mm(offsets.reshape(len(poses), -1))


def measure(model, bodies=BODIES, seed=SEED):
    """Figures for every float16 candidate the model holds as float32 (or float64)."""
    t, out = model.t, {"bodies": bodies, "seed": seed}
    out["shape.basis"] = basis_error_mm(t["shape.basis"], surface_coefficients(bodies, len(t["shape.basis"]), seed))
    out["expression.basis"] = basis_error_mm(
        t["expression.basis"], expression_coefficients(bodies, len(t["expression.basis"]), seed))
    if "poseCorrectives.P" in t and "jointLimits.lower" in t:
        poses = limit_poses(t["jointLimits.lower"], t["jointLimits.upper"], bodies, seed)
        out["poseCorrectives.P"] = corrective_error_mm(model, t["poseCorrectives.P"], poses)
    return out


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python -m tools.atlas_check.precision", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--model", type=Path, default=DEFAULT_MODEL, help="model folder with float32 tensors")
    parser.add_argument("--bodies", type=int, default=BODIES, help="random bodies / poses per tensor")
    parser.add_argument("--seed", type=int, default=SEED)
    args = parser.parse_args(argv)
    from tools.atlas_ref.io import load_model

    model = load_model(args.model)
    stored = {n: w["dtype"] for n, w in model.meta["tensors"].items()}
    already = [n for n in ("shape.basis", "expression.basis", "poseCorrectives.P") if stored.get(n) == "F16"]
    if already:
        raise SystemExit(f"{args.model}: {', '.join(already)} already float16; measure a float32 build")
    print(json.dumps(measure(model, args.bodies, args.seed), indent=1))


if __name__ == "__main__":
    main()
