"""Measure the built default model and write docs/model-card.md and docs/img/model/*.png.

Usage: ``tools/.venv/bin/python -m tools.evaluate [--eval-bodies N]``. Reads the committed
model and the build's samples (tools/.cache/build/samples.npz, written by the build)."""
import argparse
import json
import time
from pathlib import Path

import numpy as np

from tools.atlas_build import evaluation as ev
from tools.atlas_build.fitting import residual_weights
from tools.atlas_build.figures import component_picture, keypoint_picture, template_picture
from tools.atlas_build.kinematics import Rig
from tools.atlas_build.pca import pca
from tools.atlas_build.sources import CACHE_DIR
from tools.atlas_ref import forward as fw
from tools.atlas_ref.io import load_model
from tools.model_card import FIGURES, write_card

REPO = Path(__file__).resolve().parent.parent
MODEL_DIR = REPO / "public" / "models" / "default"
IMG_DIR = REPO / "docs" / "img" / "model"
BUDGETS = [4, 8, 16, 32, 64, 128]
FIT_STRIDE = 8
BODY = 13380


def rig_of(model):
    t = model.t
    return Rig(model.parents, t["skeleton.restRotations"], t["skeleton.restOffsets"], t["attributes.joint"].astype(int),
               np.array([a["kind"] == "scale" for a in model.meta["skeletalAttributes"]]), t["attributes.directions"])


def v2v_mm(x, target):
    return float(np.linalg.norm(x[:BODY] - target[:BODY], axis=1).mean() * 1e3)


def fit_errors(models, skin, targets, fit_vertices):
    """Mean v2v (mm) over ``targets`` for each named model."""
    return {name: float(np.mean([v2v_mm(ev.fit(m, skin, t, fit_vertices)[1], t) for t in targets])) for name, m in models.items()}


def decoupling(model, rig, skin, targets, posed_joints, fit_vertices):
    s, k = model.meta["shapeComponents"], model.meta["skeletonComponents"]
    models = {"surface only": ev.OursModel(model, rig, s, 0, posed_joints),
              "skeleton only": ev.OursModel(model, rig, 0, k, posed_joints),
              "both": ev.OursModel(model, rig, s, k, posed_joints)}
    return fit_errors(models, skin, targets, fit_vertices)


def components_curve(model, rig, skin, targets, baseline, posed_joints, fit_vertices):
    rows = []
    for n in BUDGETS:
        k = min(model.meta["skeletonComponents"], n // 2)
        ours = ev.OursModel(model, rig, n - k, k, posed_joints)
        base = ev.BaselineModel(*baseline, n, posed_joints)
        errors = fit_errors({"ours": ours, "baseline": base}, skin, targets, fit_vertices)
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


def float16_error(model):
    """What storing shape.basis as float16 would cost: max vertex error at |β| = 3 on all."""
    s = model.t["shape.basis"]
    q = s.astype(np.float16).astype(np.float64)
    return float(np.abs(s - q).max()), float(np.linalg.norm(3.0 * np.abs(s - q).sum(axis=0), axis=1).max())


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--eval-bodies", type=int, default=12, help="held-out bodies fitted (12: about 14 min on one core)")
    args = parser.parse_args()
    start = time.time()
    model = load_model(MODEL_DIR)
    samples = np.load(CACHE_DIR / "build" / "samples.npz")
    bodies = int(samples["bodies"])
    targets = samples["posed"][bodies : bodies + args.eval_bodies].astype(np.float64)
    rig = rig_of(model)
    skin = np.zeros((len(model.t["template.vertices"]), len(model.parents)))
    np.put_along_axis(skin, model.t["skin.indices"].astype(np.int64), model.t["skin.weights"], axis=1)
    posed_joints = ev.pose_joints(model.joint_names, model.parents)
    fit_vertices = np.arange(0, BODY, FIT_STRIDE)
    print("decoupling table ...", flush=True)
    table = decoupling(model, rig, skin, targets, posed_joints, fit_vertices)
    print(json.dumps(table), flush=True)
    print("components curve ...", flush=True)
    baseline = build_baseline(model, samples, max(BUDGETS))
    curve = components_curve(model, rig, skin, targets, baseline, posed_joints, fit_vertices)
    IMG_DIR.mkdir(parents=True, exist_ok=True)
    template_picture(model, IMG_DIR / "template.png")
    keypoint_picture(model, IMG_DIR / "keypoints.png")
    for c in range(4):
        component_picture(model, "skeleton", c, IMG_DIR / f"skeleton-{c + 1}.png")
        component_picture(model, "shape", c, IMG_DIR / f"surface-{c + 1}.png")
    fitted = residual_weights(model.joint_names) > 0
    figures = {
        "evalBodies": len(targets), "fitStride": FIT_STRIDE, "decoupling": table, "curve": curve,
        "skeletonAsymmetry": skeleton_asymmetry(model),
        "rawRigAsymmetry": float(np.abs(samples["heads"][:bodies].mean(0)[np.array([j["mirror"] for j in model.meta["joints"]])] * [-1, 1, 1]
                                        - samples["heads"][:bodies].mean(0)).max()),
        "skinLost": {"max": float(samples["skin_lost"].max()), "mean": float(samples["skin_lost"].mean()),
                     "total": float(samples["skin_lost"].sum())},
        "jointResidual": {k: {"mean": float(samples[f"{k}_residual"][:, fitted].mean() * 1e3),
                              "max": float(samples[f"{k}_residual"][:, fitted].max() * 1e3)} for k in ("train", "test")},
        "float16": float16_error(model),
        "files": {p.name: p.stat().st_size for p in sorted(MODEL_DIR.iterdir()) if p.is_file()},
        "seconds": round(time.time() - start),
        "buildSeconds": round(float(samples["build_seconds"])),
    }
    FIGURES.write_text(json.dumps(figures, indent=1) + "\n")
    write_card(model, figures)
    print(json.dumps({k: v for k, v in figures.items() if k != "curve"}, indent=1))


if __name__ == "__main__":
    main()
