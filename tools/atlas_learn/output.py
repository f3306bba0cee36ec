"""Write the learned parts into the model folder: ``learned.safetensors``, the ONNX graphs, the
``learned`` section and ``tensors``/``files`` entries of model.json, provenance, LICENSE.md; the base
files and tensors are left as they are (re-running replaces only what this step wrote)."""
import hashlib
import json
from pathlib import Path

import numpy as np
import onnx
from safetensors.numpy import load_file, save_file

from tools.atlas_ref.io import _NUMPY_DTYPE, Model

LEARNED_FILE = "learned.safetensors"
ONNX_FILES = ("pose_correctives.onnx", "pose_prior_encoder.onnx", "pose_prior_decoder.onnx")
CODES = {np.dtype("float32"): "F32", np.dtype("float16"): "F16", np.dtype("uint32"): "U32", np.dtype("int32"): "I32"}
# Stored as IEEE float16 (round to nearest): the corrective basis P, 86 % of learned.safetensors. Its
# vertex error is measured by ``python -m tools.atlas_check.precision`` (docs/model-format.md,
# "Precision"); the networks' weights and everything else stay float32.
HALF_TENSORS = ("poseCorrectives.P",)
LICENSE_BEGIN = "<!-- learned parts: written by tools/atlas_learn -->"
LICENSE_END = "<!-- end of learned parts -->"
CMU_SOURCE = {
    "what": "28 motion-capture clips of subjects 01-03 (ASF/AMC), retargeted to the skeleton as training data "
            "for the pose prior, the joint-limit check and the corrective poses; no clip is shipped",
    "from": "../shared/data/cmu-mocap/ (CMU Graphics Lab Motion Capture Database, mocap.cs.cmu.edu)",
    "origin": "Carnegie Mellon University Graphics Lab; the database was created with funding from NSF EIA-0196217",
    "license": "CMU terms: free for research; may be included in commercially-sold products but not resold "
               "directly, even in converted form",
}


def base_model(directory):
    """The model without anything this step wrote (so a re-run starts from the base build)."""
    directory = Path(directory)
    meta = json.loads((directory / "model.json").read_text())
    meta["tensors"] = {k: v for k, v in meta["tensors"].items() if v["file"] != LEARNED_FILE}
    meta["files"] = {k: v for k, v in meta["files"].items() if k != LEARNED_FILE and k not in ONNX_FILES}
    meta["learned"] = {"poseCorrectives": None, "posePrior": None, "handPoseSpace": None, "jointLimits": None}
    meta["provenance"]["sources"] = [s for s in meta["provenance"]["sources"] if s["what"] != CMU_SOURCE["what"]]
    meta["provenance"].pop("learned", None)
    tensors, files = {}, {}
    for name, where in meta["tensors"].items():
        if where["file"] not in files:
            files[where["file"]] = load_file(str(directory / where["file"]))
        array = files[where["file"]][name]
        assert str(array.dtype) == _NUMPY_DTYPE[where["dtype"]]
        tensors[name] = array.astype(np.float64) if array.dtype.kind == "f" else array
    return Model(meta, tensors)


def float16_errors(directory, tensors):
    """Vertex error (mm) of a float16 ``poseCorrectives.P`` against its float32 values, over random poses
    inside the joint limits (tools/atlas_check/precision.py): ``{bodies, seed, maxMm, meanMm}``.
    ``tensors``: the learned tensors as trained, before the rounding."""
    from tools.atlas_check import precision as pr

    base = base_model(directory)
    model = Model(base.meta, {**base.t, **{k: np.asarray(v, np.float64) if v.dtype.kind == "f" else v
                                            for k, v in tensors.items()}})
    poses = pr.limit_poses(tensors["jointLimits.lower"], tensors["jointLimits.upper"], pr.BODIES, pr.SEED)
    return {"bodies": pr.BODIES, "seed": pr.SEED,
            **pr.corrective_error_mm(model, tensors["poseCorrectives.P"], poses)}


def _digest(path):
    data = path.read_bytes()
    return {"bytes": len(data), "sha256": hashlib.sha256(data).hexdigest()}


def write(directory, meta, tensors, graphs, learned, provenance):
    """Writes the files and returns the new model.json dict. ``tensors``: name -> array for
    learned.safetensors; ``graphs``: file name -> onnx.ModelProto; ``learned``: the section."""
    directory = Path(directory)
    if learned.get("poseCorrectives") and {"poseCorrectives.P", "jointLimits.lower"} <= tensors.keys():
        pc = {**learned["poseCorrectives"], "float16": float16_errors(directory, tensors)}
        learned = {**learned, "poseCorrectives": pc}
    # Through float32 (the values version 1 stored), so that the recorded error is against those.
    tensors = {k: np.ascontiguousarray(v, dtype=np.float32 if k in HALF_TENSORS else v.dtype).astype(
        np.float16 if k in HALF_TENSORS else v.dtype) for k, v in tensors.items()}
    save_file(tensors, str(directory / LEARNED_FILE),
              metadata={"format": "atlas-web-model", "part": "learned"})
    for name, graph in graphs.items():
        onnx.save(graph, str(directory / name))
    meta = json.loads(json.dumps(meta))
    meta["learned"] = learned
    for name, a in tensors.items():
        meta["tensors"][name] = {"file": LEARNED_FILE, "dtype": CODES[a.dtype], "shape": list(a.shape)}
    for name in (LEARNED_FILE, *graphs):
        (directory / name).chmod(0o644)
        meta["files"][name] = _digest(directory / name)
    meta["provenance"]["sources"].append(CMU_SOURCE)
    meta["provenance"]["learned"] = provenance
    (directory / "model.json").write_text(json.dumps(meta, indent=1) + "\n")
    return meta


def license_section():
    """The LICENSE.md paragraph on the learned parts."""
    return f"""{LICENSE_BEGIN}
## Learned parts (`learned.safetensors`, `pose_correctives.onnx`, `pose_prior_encoder.onnx`, `pose_prior_decoder.onnx`)

Written by `tools/.venv/bin/python -m tools.atlas_learn` from the files above and from motion capture:

| Data | Origin | Terms |
|---|---|---|
| 28 clips of CMU subjects 01-03 (ASF/AMC), used as training data only: retargeted poses train the pose prior and part of the corrective poses; no frame is shipped | CMU Graphics Lab Motion Capture Database, mocap.cs.cmu.edu. "The data used in this project was obtained from mocap.cs.cmu.edu. The database was created with funding from NSF EIA-0196217." | "This data is free for use in research projects. You may include this data in commercially-sold products, but you may not resell this data directly, even in converted form." |

The pose correctives are trained on targets computed from the model itself (dual-quaternion skinning of
its own skeleton and weights); the joint limits and the hand pose set are written in the pipeline's
source. What ships is learned weights, which are distributed under CC0 1.0 Universal like the rest of
the model, subject to CMU's terms above for the parts trained on their data (the pose prior, the
correctives): do not resell them as a motion data set.
{LICENSE_END}
"""


def write_license(directory):
    """Adds (or replaces) the learned-parts section of LICENSE.md."""
    path = Path(directory) / "LICENSE.md"
    text = path.read_text()
    if LICENSE_BEGIN in text:
        text = text[: text.index(LICENSE_BEGIN)].rstrip() + "\n"
    path.write_text(text.rstrip() + "\n\n" + license_section())
