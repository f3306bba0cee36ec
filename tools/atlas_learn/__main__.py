"""``tools/.venv/bin/python -m tools.atlas_learn [--quick] [--registrations FILE.npz]``: the learned parts
of the default model, after the base build. Deterministic (fixed seeds). Writes into
public/models/default/ (see output.py), docs/learned-figures.json, docs/img/model/prior-samples.png,
the learned section of docs/model-card.md and tests/fixtures/learned/."""
import argparse
import json
import platform
import time
from pathlib import Path

import numpy as np

from tools.atlas_build.rotations import euler_xyz_to_matrix

from . import correctives as corr
from . import dqs, hands, limits, masks, measure, output, poses, prior, retarget
from . import onnx_export as ox
from . import card
from .fixtures import write_fixtures
from .nn import pose_features
from .symmetry import tie, tied_export
from tools.atlas_ref import forward as fw

REPO = Path(__file__).resolve().parents[2]
MODEL_DIR = REPO / "public" / "models" / "default"
CMU_DIR = REPO.parent / "shared" / "data" / "cmu-mocap"
SEED = 5
CONFIG = {"stride": 4, "trainPoses": 1800, "randomPoses": 600, "heldOutPoses": 300, "heldOutRandom": 100,
          "hidden": 32, "output": 24, "epochs": 20, "batch": 32, "lr": 3e-3, "l1": 0.05,
          "linearEpochs": 20, "priorEpochs": 40, "priorBatch": 512, "priorLr": 5e-3, "priorBeta": 0.02,
          "handComponents": 16, "symmetry": "tied"}  # symmetry: tied pairs, midline inputs (symmetry.py)
QUICK = {"stride": 16, "trainPoses": 200, "randomPoses": 60, "heldOutPoses": 40, "heldOutRandom": 20,
         "epochs": 3, "linearEpochs": 3, "priorEpochs": 5}


def shipped_mm(model, poses_, body):
    """[N,V',3] offsets (mm) of the shipped (symmetrised, float32) correctives, by the reference."""
    return np.stack([fw.pose_correctives(model, theta)[:body] for theta in poses_]) * 1000.0


def stage(name, timings):
    """Context-free timer: call once before a stage, it records the previous one."""
    now = time.time()
    if timings["_last"] is not None:
        timings[timings["_last"][0]] = round(now - timings["_last"][1], 1)
    timings["_last"] = (name, now) if name else None
    if name:
        print(f"== {name}", flush=True)


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--quick", action="store_true", help="a small development run (not for committing)")
    parser.add_argument("--registrations", type=Path, help="registered posed meshes (docs/training.md) "
                        "used as corrective targets instead of the synthetic DQS ones")
    args = parser.parse_args()
    cfg = {**CONFIG, **(QUICK if args.quick else {})}
    start, timings = time.time(), {"_last": None}
    rng = np.random.default_rng(SEED)
    stage("skeleton, limits, retargeting", timings)
    model = output.base_model(MODEL_DIR)
    names, parents = model.joint_names, model.parents
    mirror = np.array([j["mirror"] for j in model.meta["joints"]])
    world = dqs.rest_world(model)
    lower, upper = limits.joint_limits(world, names, parents, mirror)
    hinges = retarget.hinge_axes(world, names, parents, limits)
    rest_rot = euler_xyz_to_matrix(model.t["skeleton.restRotations"])
    clips = retarget.load_clips(CMU_DIR, names, parents, world[:, :3, :3], rest_rot, hinges, cfg["stride"])
    train_frames, held_frames, clamped = poses.split_clips(clips, mirror, lower, upper)
    hand_set = hands.hand_pose_set(names, world, parents, lower, upper, SEED)
    left, right = hands.hand_joints(names, "L"), hands.hand_joints(names, "R")

    stage("corrective poses and DQS targets", timings)
    body = model.meta["mesh"]["parts"][0]["vertexCount"]
    train_poses = np.concatenate([
        poses.with_hands(poses.subsample(train_frames, cfg["trainPoses"], rng), hand_set, left, right, mirror, rng),
        poses.random_poses(cfg["randomPoses"], names, lower, upper, rng)])
    held_poses = np.concatenate([
        poses.with_hands(poses.subsample(held_frames, cfg["heldOutPoses"], rng), hand_set, left, right, mirror, rng),
        poses.random_poses(cfg["heldOutRandom"], names, lower, upper, np.random.default_rng(SEED + 1))])
    if args.registrations:
        reg_poses, reg_targets = dqs.registration_targets(model, args.registrations, body)
        cut = max(1, len(reg_poses) // 10)
        train_poses, train_targets = reg_poses[cut:], reg_targets[cut:]
        held_poses, held_targets = reg_poses[:cut], reg_targets[:cut]
    else:
        train_targets = dqs.dqs_targets(model, train_poses, body)
        held_targets = dqs.dqs_targets(model, held_poses, body)
    group_list = masks.groups(names, parents, mirror)
    faces = model.t["mesh.faces"][: model.meta["mesh"]["parts"][0]["faceCount"]].astype(np.int64)
    init_masks = masks.initial_masks(model.t["template.vertices"][:body], faces,
                                     model.t["skin.indices"][:body].astype(np.int64), model.t["skin.weights"][:body],
                                     world[:, :3, 3], group_list, mirror)
    vertex_mirror = model.t["mesh.mirror"].astype(np.int64)
    units, apps, unit_of = tie(group_list, init_masks, mirror, vertex_mirror)
    f_train, f_held = pose_features(train_poses), pose_features(held_poses)

    stage("sparse non-linear correctives", timings)
    ours = corr.train(units, apps, f_train, train_targets, cfg["hidden"], cfg["output"], False,
                      cfg["epochs"], cfg["batch"], cfg["lr"], cfg["l1"], SEED)
    stage("sparse linear correctives (baseline)", timings)
    linear = corr.train(units, apps, f_train, train_targets, cfg["hidden"], cfg["output"], True,
                        cfg["linearEpochs"], cfg["batch"], cfg["lr"], cfg["l1"], SEED)

    stage("pose prior", timings)
    pj = prior.body_joints(names)
    vae = prior.train(pose_features(train_frames[:, pj]).reshape(len(train_frames), -1), cfg["priorEpochs"],
                      cfg["priorBatch"], cfg["priorLr"], cfg["priorBeta"], SEED)
    stage("hand pose space", timings)
    h_mean, h_comp, h_std, h_ratio = hands.hand_pca(hand_set, left, cfg["handComponents"])

    stage("export", timings)
    tensors = tied_export(ours, units, unit_of, group_list, cfg["hidden"], cfg["output"], mirror, vertex_mirror)
    tensors.update({"jointLimits.lower": lower.astype(np.float32), "jointLimits.upper": upper.astype(np.float32),
                    "handPose.mean": h_mean.astype(np.float32), "handPose.components": h_comp.astype(np.float32),
                    "handPose.std": h_std.astype(np.float32)})
    graphs = {"pose_correctives.onnx": ox.corrective_mlp(tensors, len(names)),
              "pose_prior_encoder.onnx": ox.prior_encoder(vae, 6 * len(pj)),
              "pose_prior_decoder.onnx": ox.prior_decoder(vae, len(pj))}
    learned = {
        "poseCorrectives": {
            "form": "sparse non-linear (paper §3.3)", "activation": "relu", "groups": len(group_list),
            "hiddenWidth": 2 * cfg["hidden"], "outputWidth": 2 * cfg["output"], "symmetrised": True,
            "neighbourEntries": int(len(tensors["poseCorrectives.groupJoints"])),
            "vertexEntries": int(len(tensors["poseCorrectives.groupVertices"])),
            "joints": [int(j) for j, _ in group_list], "mlp": "pose_correctives.onnx",
            "targets": "registered meshes" if args.registrations else "dual-quaternion skinning (docs/training.md)"},
        "posePrior": {"latent": prior.LATENT, "joints": [int(j) for j in pj], "features": "R_6d(θ) − R_6d(0)",
                      "encoder": "pose_prior_encoder.onnx", "decoder": "pose_prior_decoder.onnx",
                      "heldOutClips": list(poses.HELD_OUT_CLIPS)},
        "handPoseSpace": {"joints": [int(j) for j in left], "mirrorJoints": [int(j) for j in right],
                          "components": int(len(h_comp)), "features": "R_6d(θ) − R_6d(0)", "side": "left",
                          "explainedVariance": h_ratio, "poses": int(len(hand_set))},
        "jointLimits": {"lower": "jointLimits.lower", "upper": "jointLimits.upper",
                        "units": "radians, XYZ Euler as skeleton rotations", "rootUnlimited": True},
    }
    seconds_training = round(time.time() - start)
    stage("measurements", timings)
    versions = {"python": platform.python_version(), "numpy": np.__version__, "onnx": __import__("onnx").__version__}
    provenance = {"command": "tools/.venv/bin/python -m tools.atlas_learn" + (" --quick" if args.quick else ""),
                  "seed": SEED, "config": cfg, **versions}
    meta = output.write(MODEL_DIR, model.meta, tensors, graphs, learned, provenance)
    output.write_license(MODEL_DIR)
    from tools.atlas_ref.io import load_model
    full = load_model(MODEL_DIR)
    figures = {
        "config": cfg, "clampedShare": clamped, "trainPoses": len(train_poses), "heldOutPoses": len(held_poses),
        "priorTrainFrames": len(train_frames), "priorHeldFrames": len(held_frames),
        "heldOutError": {
            "none": measure.posed_error_mm(full, held_poses, np.zeros_like(held_targets), held_targets, body),
            "linear": measure.posed_error_mm(full, held_poses, corr.predict(linear, apps, f_held, body),
                                             held_targets, body),
            "nonLinearTrained": measure.posed_error_mm(
                full, held_poses, corr.predict(ours, apps, f_held, body), held_targets, body),
            "nonLinear": measure.posed_error_mm(full, held_poses, shipped_mm(full, held_poses, body), held_targets, body)},
        "trainError": {"nonLinear": measure.posed_error_mm(full, train_poses[:200], shipped_mm(
            full, train_poses[:200], body), train_targets[:200], body)},
        "artefacts": measure.artefacts(full, names, hinges, faces, body),
        "maskCounts": {names[j]: int(n) for (j, _), n in zip(group_list, np.diff(tensors["poseCorrectives.groupVertexStart"]))},
        "maskInitialCounts": {names[j]: int(len(v)) for (j, _), (v, _) in zip(group_list, init_masks)},
        "linearMaskEntries": int(sum((linear[k]["a"] > 0).sum() for k in unit_of)),
        "hands": {"components": int(len(h_comp)), "explained": h_ratio, "poses": int(len(hand_set))},
        "timings": {k: v for k, v in timings.items() if k != "_last"}, "trainingSeconds": seconds_training,
        "cores": 2,
    }
    figures["onnxAgreement"] = write_fixtures(full, graphs, tensors, vae, pj, np.random.default_rng(SEED + 3))
    held_prior = pose_features(held_frames[:, pj]).reshape(len(held_frames), -1)
    figures["prior"] = card.prior_figures(full, vae, pj, held_prior, lower, upper, np.random.default_rng(SEED + 2))
    figures["priorJoints"] = [names[j] for j in pj]
    stage(None, timings)
    figures["seconds"] = round(time.time() - start)
    figures["timings"] = {k: v for k, v in timings.items() if k != "_last"}
    figures["files"] = {p.name: p.stat().st_size for p in sorted(MODEL_DIR.iterdir()) if p.is_file()}
    card.write_figures(figures)
    print(json.dumps({k: v for k, v in figures.items() if k not in ("maskCounts", "maskInitialCounts")}, indent=1))
    print(f"model files: {sum(v['bytes'] for v in meta['files'].values()):,} bytes")


if __name__ == "__main__":
    main()
