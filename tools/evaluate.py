"""Measure the built default model and write docs/model-card.md and docs/img/model/*.png.

Usage: ``tools/.venv/bin/python -m tools.evaluate [--eval-bodies N] [--reuse-prior]``. Reads the
committed model and the build's samples (tools/.cache/build/samples.npz, written by the build).

Every fit is regularised (tools/atlas_build/evaluation.py). The prior's weights are chosen on
validation bodies, the last ``--validation-bodies`` of the build's held-out bodies, disjoint from
the first ``--eval-bodies`` that the card's tables fit; ``--reuse-prior`` takes the weights that
docs/model-figures.json recorded instead of searching the grid again."""
import argparse
import itertools
import json
import time
from pathlib import Path

import numpy as np

from tools.atlas_build import evaluation as ev
from tools.atlas_build.fitting import residual_weights
from tools.atlas_build.figures import component_picture, keypoint_picture, template_picture
from tools.atlas_build.kinematics import rig_from_model, skin as lbs, skinning_transforms
from tools.atlas_build.pca import pca
from tools.atlas_build.sources import CACHE_DIR
from tools.atlas_ref import forward as fw
from tools.atlas_ref.io import load_model
from tools.model_card import FIGURES, biome_format, write_card

REPO = Path(__file__).resolve().parent.parent
MODEL_DIR = REPO / "public" / "models" / "default"
IMG_DIR = REPO / "docs" / "img" / "model"
BUDGETS = [4, 8, 16, 32, 64, 128]
FIT_STRIDE = 8
BODY = 13380
# λ_s, λ_k, λ_θ each from these (per mm² of mean squared vertex distance; see evaluation.py).
GRID = (0.0, 0.001, 0.003, 0.01, 0.03)
# The stature-only body of the card: the training bodies' mean skeleton for this much more stature.
STATURE_GAIN = 0.10


def v2v_mm(x, target):
    return float(np.linalg.norm(x[:BODY] - target[:BODY], axis=1).mean() * 1e3)


def configurations(model):
    """The decoupling table's rows: (surface, skeleton) components free."""
    s, k = model.meta["shapeComponents"], model.meta["skeletonComponents"]
    return {"surface only": (s, 0), "skeleton only": (0, k), "both": (s, k)}


def fit_errors(models, skin, targets, fit_vertices, prior):
    """Mean v2v (mm) over ``targets`` for each named model."""
    return {name: float(np.mean([v2v_mm(ev.fit(m, skin, t, fit_vertices, prior)[1], t) for t in targets]))
            for name, m in models.items()}


def fit_report(fitted, skin, bodies, fit_vertices, prior, joint_weights, names):
    """v2v and joint error (mm, means) and the largest latents used, fitting ``fitted`` (an
    OursModel) to each (mesh, rig joints) of ``bodies`` under ``prior``."""
    v2v, joint, used = [], [], []
    for target, joints in bodies:
        p, x = ev.fit(fitted, skin, target, fit_vertices, prior)
        v2v.append(v2v_mm(x, target))
        joint.append(ev.joint_error_mm(fitted, p, joints, joint_weights))
        used.append(ev.latent_extremes(fitted, p, names))
    return {"v2v": float(np.mean(v2v)), "joint": float(np.mean(joint)),
            "largest": {k: max(u[k] for u in used) for k in used[0]}}


def decoupling(model, rig, skin, bodies, posed_joints, fit_vertices, prior, joint_weights):
    """Each row of the table with the chosen prior and without one."""
    out = {}
    for name, (s, k) in configurations(model).items():
        fitted = ev.OursModel(model, rig, s, k, posed_joints)
        out[name] = {"prior": fit_report(fitted, skin, bodies, fit_vertices, prior, joint_weights, model.joint_names),
                     "none": fit_report(fitted, skin, bodies, fit_vertices, ev.Prior(), joint_weights, model.joint_names)}
        print(f"  {name}: {json.dumps(out[name])}", flush=True)
    return out


def select_prior(model, rig, skin, bodies, posed_joints, fit_vertices, pose_sigma, joint_weights):
    """Grid search of (λ_s, λ_k, λ_θ) over GRID on validation ``bodies``. The criterion is what
    a fitter wants back, the body's surface and its skeleton: v2v + joint error (mm), averaged
    over the table's three fits. A row's fit depends only on the weights of its free latents,
    so each is run once per distinct value of those."""
    cache = {}
    rows = []
    for weights in itertools.product(GRID, repeat=3):
        errors = {}
        for name, (s, k) in configurations(model).items():
            key = (name, weights[0] if s else None, weights[1] if k else None, weights[2])
            if key not in cache:
                prior = ev.Prior(key[1] or 0.0, key[2] or 0.0, weights[2], pose_sigma)
                report = fit_report(ev.OursModel(model, rig, s, k, posed_joints), skin, bodies, fit_vertices, prior,
                                    joint_weights, model.joint_names)
                cache[key] = report
            errors[name] = cache[key]
        score = float(np.mean([e["v2v"] + e["joint"] for e in errors.values()]))
        rows.append({"surface": weights[0], "skeleton": weights[1], "pose": weights[2], "criterion": score, "fits": errors})
        print(f"  λ = {weights}: {score:.3f} mm", flush=True)
    best = min(rows, key=lambda r: r["criterion"])
    return {"grid": list(GRID), "rows": rows, "chosen": {k: best[k] for k in ("surface", "skeleton", "pose")}}


def stature_body(model, rig, samples):
    """Posed vertices [V,3] of the template on the mean skeleton of a body STATURE_GAIN taller:
    the attributes' least-squares slope on stature over the training bodies, times the gain."""
    bodies = int(samples["bodies"])
    stature = np.ptp(samples["posed"][:bodies, :BODY, 1].astype(np.float64), axis=1)
    ell = samples["train_ell"]
    slope = (ell - ell.mean(0)).T @ (stature - stature.mean()) / np.sum((stature - stature.mean()) ** 2)
    zero = np.zeros((1, rig.joint_count, 3))
    g = skinning_transforms(rig, (STATURE_GAIN * slope)[None], zero, np.zeros((1, 3)))
    return lbs(model.t["skin.indices"], model.t["skin.weights"], g, model.t["template.vertices"])[0]


def stature_fits(model, rig, skin, target, posed_joints, fit_vertices, prior):
    """The largest latents a surface-only fit of the stature-only body uses, without and with the prior."""
    fitted = ev.OursModel(model, rig, model.meta["shapeComponents"], 0, posed_joints)
    out = {"gain": STATURE_GAIN}
    for name, used in (("none", ev.Prior()), ("prior", prior)):
        p, x = ev.fit(fitted, skin, target, fit_vertices, used)
        out[name] = {**ev.latent_extremes(fitted, p, model.joint_names), "v2v": v2v_mm(x, target)}
    return out


def components_curve(model, rig, skin, targets, baseline, posed_joints, fit_vertices, prior):
    rows = []
    for n in BUDGETS:
        k = min(model.meta["skeletonComponents"], n // 2)
        ours = ev.OursModel(model, rig, n - k, k, posed_joints)
        base = ev.BaselineModel(*baseline, n, posed_joints)
        errors = fit_errors({"ours": ours, "baseline": base}, skin, targets, fit_vertices, prior)
        rows.append({"components": n, "surface": n - k, "skeleton": k, **errors})
        print(f"  {n:4d} components: ours {errors['ours']:.2f} mm, baseline {errors['baseline']:.2f} mm", flush=True)
    return rows


def build_baseline(model, samples, components):
    """The SMPL recipe on the same training bodies: PCA of raw meshes + joint regressor."""
    train = samples["posed"][: int(samples["bodies"])].astype(np.float64)
    mean, basis, _ = pca(train.reshape(len(train), -1), components)
    regressor = ev.joint_regressor(train, samples["heads"][: int(samples["bodies"])])
    return mean.reshape(-1, 3), basis.reshape(len(basis), -1, 3), regressor, model.parents


def skeleton_asymmetry(model):
    world = fw.forward(model, fw.identity_params(model))["world"]
    mirror = np.array([j["mirror"] for j in model.meta["joints"]])
    return float(np.abs(world[mirror, :3, 3] * [-1, 1, 1] - world[:, :3, 3]).max())


def previous_prior():
    """The prior selection docs/model-figures.json recorded (``--reuse-prior``)."""
    recorded = json.loads(FIGURES.read_text()).get("prior") if FIGURES.exists() else None
    if not recorded:
        raise SystemExit(f"{FIGURES} records no prior selection: run without --reuse-prior")
    return recorded


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--eval-bodies", type=int, default=12, help="held-out bodies fitted for the tables")
    parser.add_argument("--validation-bodies", type=int, default=6, help="held-out bodies the prior's weights are chosen on")
    parser.add_argument("--reuse-prior", action="store_true", help="take the weights docs/model-figures.json recorded")
    parser.add_argument("--samples", type=Path, default=CACHE_DIR / "build" / "samples.npz", help="the build's samples")
    args = parser.parse_args()
    start = time.time()
    model = load_model(MODEL_DIR)
    samples = np.load(args.samples)
    bodies = int(samples["bodies"])
    held_out = len(samples["posed"]) - bodies
    if args.eval_bodies + args.validation_bodies > held_out:
        raise SystemExit(f"{args.eval_bodies} + {args.validation_bodies} bodies asked for, the build holds out {held_out}")
    test = np.arange(bodies, bodies + args.eval_bodies)
    validation = np.arange(bodies + held_out - args.validation_bodies, bodies + held_out)
    as_bodies = lambda idx: [(samples["posed"][i].astype(np.float64), samples["heads"][i]) for i in idx]
    targets = [t for t, _ in as_bodies(test)]
    rig = rig_from_model(model)
    skin = np.zeros((len(model.t["template.vertices"]), len(model.parents)))
    np.put_along_axis(skin, model.t["skin.indices"].astype(np.int64), model.t["skin.weights"], axis=1)
    posed_joints = ev.pose_joints(model.joint_names, model.parents)
    fit_vertices = np.arange(0, BODY, FIT_STRIDE)
    joint_weights = residual_weights(model.joint_names)
    pose_sigma = ev.rest_pose_sigma(samples["train_theta"], posed_joints)
    if args.reuse_prior:
        selection = previous_prior()
    else:
        print(f"prior weights on {len(validation)} validation bodies ...", flush=True)
        selection = select_prior(model, rig, skin, as_bodies(validation), posed_joints, fit_vertices, pose_sigma, joint_weights)
        selection["validationBodies"] = [int(i - bodies) for i in validation]
    chosen = selection["chosen"]
    prior = ev.Prior(chosen["surface"], chosen["skeleton"], chosen["pose"], pose_sigma)
    print(f"prior {chosen}; decoupling table ...", flush=True)
    table = decoupling(model, rig, skin, as_bodies(test), posed_joints, fit_vertices, prior, joint_weights)
    stature = stature_fits(model, rig, skin, stature_body(model, rig, samples), posed_joints, fit_vertices, prior)
    print(json.dumps(stature), flush=True)
    print("components curve ...", flush=True)
    baseline = build_baseline(model, samples, max(BUDGETS))
    curve = components_curve(model, rig, skin, targets, baseline, posed_joints, fit_vertices, prior)
    IMG_DIR.mkdir(parents=True, exist_ok=True)
    template_picture(model, IMG_DIR / "template.png")
    keypoint_picture(model, IMG_DIR / "keypoints.png")
    for c in range(4):
        component_picture(model, "skeleton", c, IMG_DIR / f"skeleton-{c + 1}.png")
        component_picture(model, "surface", c, IMG_DIR / f"surface-{c + 1}.png")
    fitted = residual_weights(model.joint_names) > 0
    figures = {
        "evalBodies": len(targets), "fitStride": FIT_STRIDE, "prior": selection,
        "poseSigmaFloorDeg": float(np.degrees(ev.POSE_SIGMA_FLOOR)), "decoupling": table, "statureBody": stature,
        "curve": curve,
        "skeletonAsymmetry": skeleton_asymmetry(model),
        "rawRigAsymmetry": float(np.abs(samples["heads"][:bodies].mean(0)[np.array([j["mirror"] for j in model.meta["joints"]])] * [-1, 1, 1]
                                        - samples["heads"][:bodies].mean(0)).max()),
        "skinLost": {"max": float(samples["skin_lost"].max()), "mean": float(samples["skin_lost"].mean()),
                     "total": float(samples["skin_lost"].sum())},
        "jointResidual": {k: {"mean": float(samples[f"{k}_residual"][:, fitted].mean() * 1e3),
                              "max": float(samples[f"{k}_residual"][:, fitted].max() * 1e3)} for k in ("train", "test")},
        "files": {p.name: p.stat().st_size for p in sorted(MODEL_DIR.iterdir()) if p.is_file()},
        "seconds": round(time.time() - start),
        "buildSeconds": round(float(samples["build_seconds"])),
    }
    FIGURES.write_text(json.dumps(figures, indent=1) + "\n")
    biome_format(FIGURES)
    write_card(model, figures)
    print(json.dumps({k: v for k, v in figures.items() if k not in ("curve", "prior")}, indent=1))


if __name__ == "__main__":
    main()
