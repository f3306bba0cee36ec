"""Golden fixtures of the learned parts (tests/fixtures/learned/), from Python onnxruntime and the
numpy reference: ONNX inputs and outputs for the onnxruntime-web test, and poses with the reference's
corrective offsets for the CPU evaluator's test."""
import hashlib
import json
from pathlib import Path

import numpy as np

from tools.atlas_ref import forward as fw

from . import onnx_export as ox
from . import prior
from .nn import pose_features

REPO = Path(__file__).resolve().parents[2]
OUT = REPO / "tests" / "fixtures" / "learned"
AGREE = 1e-5  # numpy (float64) and onnxruntime (float32) outputs must agree to this


def reference_mlp(tensors, features):
    """[N,G,C] every group's h from the exported tensors (the wasm layout), literally."""
    js, gj = tensors["poseCorrectives.groupJointStart"].astype(np.int64), tensors["poseCorrectives.groupJoints"]
    b1, w2, b2 = (tensors[f"poseCorrectives.{k}"].astype(np.float64) for k in ("b1", "w2", "b2"))
    hidden = b1.shape[1]
    out = np.zeros((len(features), len(b1), w2.shape[1]))
    for g in range(len(b1)):
        x = features[:, gj[js[g]:js[g + 1]]].reshape(len(features), -1)
        w1 = tensors["poseCorrectives.w1"][hidden * 6 * js[g]: hidden * 6 * js[g + 1]].astype(np.float64).reshape(hidden, -1)
        out[:, g] = np.maximum(x @ w1.T + b1[g], 0) @ w2[g].T + b2[g]
    return out


def _check(name, got, want):
    err = float(np.abs(np.asarray(got, np.float64) - want).max())
    if not err < AGREE:
        raise AssertionError(f"{name}: onnxruntime and numpy differ by {err}")
    return err


def write_fixtures(model, graphs, tensors, vae, joints, rng):
    """Writes onnx.json and correctives.json; checks ONNX against numpy on the way."""
    OUT.mkdir(parents=True, exist_ok=True)
    lower, upper = tensors["jointLimits.lower"].astype(np.float64), tensors["jointLimits.upper"].astype(np.float64)
    theta = rng.uniform(0.5 * lower, 0.5 * upper, (4,) + lower.shape)
    feats = pose_features(theta).astype(np.float32)
    h = ox.run(graphs["pose_correctives.onnx"], {"poseFeatures": feats})["h"]
    errs = {"pose_correctives.onnx": _check("correctives", h, reference_mlp(tensors, feats.astype(np.float64)))}
    x = pose_features(theta[:, joints]).reshape(4, -1).astype(np.float32)
    enc = ox.run(graphs["pose_prior_encoder.onnx"], {"features": x})
    mu, lv, _ = prior.encode(vae, x.astype(np.float64))
    errs["pose_prior_encoder.onnx"] = max(_check("encoder mean", enc["mean"], mu), _check("encoder logVariance", enc["logVariance"], lv))
    z = rng.normal(size=(4, prior.LATENT)).astype(np.float32)
    dec = ox.run(graphs["pose_prior_decoder.onnx"], {"latent": z})
    xd, _ = prior.decode(vae, z.astype(np.float64))
    from .nn import matrices_from_6d
    errs["pose_prior_decoder.onnx"] = max(_check("decoder features", dec["features"], xd),
                                          _check("decoder rotations", dec["rotations"], matrices_from_6d(xd.reshape(4, len(joints), 6))))
    files = {name: info["sha256"] for name, info in model.meta["files"].items()}
    header = {"generator": "tools/atlas_learn/fixtures.py", "model": "public/models/default", "modelFiles": files}
    onnx_fixture = {**header, "numpyAgreement": errs, "cases": [
        {"file": "pose_correctives.onnx", "inputs": {"poseFeatures": {"dims": list(feats.shape), "data": feats.ravel().tolist()}},
         "outputs": {"h": {"dims": list(h.shape), "data": np.asarray(h).ravel().tolist()}}},
        {"file": "pose_prior_encoder.onnx", "inputs": {"features": {"dims": list(x.shape), "data": x.ravel().tolist()}},
         "outputs": {k: {"dims": list(v.shape), "data": np.asarray(v).ravel().tolist()} for k, v in enc.items()}},
        {"file": "pose_prior_decoder.onnx", "inputs": {"latent": {"dims": list(z.shape), "data": z.ravel().tolist()}},
         "outputs": {k: {"dims": list(v.shape), "data": np.asarray(v).ravel().tolist()} for k, v in dec.items()}},
    ]}
    cases = []
    for k in range(len(theta)):
        offsets = fw.pose_correctives(model, theta[k])
        moved = np.flatnonzero(np.any(offsets != 0, axis=1))
        pick = np.unique(np.concatenate([moved[:: max(1, len(moved) // 200)], np.arange(0, len(offsets), 997)]))
        p = fw.identity_params(model)
        p["rotations"] = theta[k]
        posed = fw.forward(model, p)["vertices"]
        cases.append({"rotations": theta[k].tolist(), "vertexIndices": pick.tolist(),
                      "offsets": offsets[pick].tolist(), "vertices": posed[pick].tolist(),
                      "largestOffset": float(np.linalg.norm(offsets, axis=1).max())})
    corr_fixture = {**header, "note": "rest-space corrective offsets B^p(θ) and posed vertices, float64 numpy reference",
                    "cases": cases}
    for name, data in (("onnx.json", onnx_fixture), ("correctives.json", corr_fixture)):
        text = json.dumps(data, separators=(",", ":")) + "\n"
        (OUT / name).write_text(text)
        print(f"{OUT / name}: {len(text):,} bytes, sha256 {hashlib.sha256(text.encode()).hexdigest()[:16]}")
    return errs
