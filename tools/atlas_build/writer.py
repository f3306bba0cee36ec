"""Write a build as ``model.json`` + safetensors files (layout: docs/model-format.md)."""
import hashlib
import json
from pathlib import Path

import numpy as np

from . import makehuman as mh
from .keypoints import to_csr
from .skeleton import mirror_name

FORMAT_VERSION = 2
CORE_FILE = "model.safetensors"
BASES_FILE = "bases.safetensors"
_CODES = {np.dtype("float32"): "F32", np.dtype("float16"): "F16", np.dtype("int32"): "I32", np.dtype("uint32"): "U32",
          np.dtype("uint16"): "U16"}
# Stored as IEEE float16 (round to nearest): the two dense bases, 95 % of the bytes. Measured by
# ``python -m tools.atlas_check.precision`` (docs/model-format.md, "Precision"): at most 0.04 mm of vertex
# error over 200 bodies from the prior; the template, skin weights and skeleton stay float32.
HALF_TENSORS = ("shape.basis", "expression.basis")
SCALE_RANGE_FLOOR = 0.5       # log2 units: at least x0.71 .. x1.41 on every scale slider
LENGTH_RANGE_FLOOR = 0.25     # fraction of the rest bone length on every bone-length slider
RANGE_STDS = 4.0


def attribute_ranges(table, rig, ell):
    """Symmetric slider range of each attribute: ±max(4 std over the training bodies, floor)."""
    std = ell.std(axis=0)
    bone = np.linalg.norm(rig.t_bar[rig.attr_joint], axis=1)
    floor = np.where(rig.attr_is_scale, SCALE_RANGE_FLOOR, LENGTH_RANGE_FLOOR * bone)
    half = np.maximum(RANGE_STDS * std, floor)
    return rounded_inwards(-half), rounded_inwards(half)


def rounded_inwards(values, decimals=4):
    """``values`` rounded to ``decimals`` towards 0, so that a rounded range never leaves the unrounded one."""
    scale = 10.0 ** decimals
    return np.trunc(np.asarray(values) * scale) / scale


def fold_free_statistics(b):
    """Per attribute (by name): the interval in which it alone folds no quad of the mean body at base or
    ultra ([lowest, highest], null where unbounded; tools/atlas_build/ranges.py) and whether its range was
    capped to it."""
    bound_lo, bound_hi = b["fold_bounds"]
    wide_lo, wide_hi = b["uncapped_ranges"]
    lo, hi = b["attribute_ranges"]
    finite = lambda v: float(np.round(v, 5)) if np.isfinite(v) else None
    return {row[0]: {"interval": [finite(bound_lo[a]), finite(bound_hi[a])],
                     "capped": bool(lo[a] > wide_lo[a] or hi[a] < wide_hi[a])}
            for a, row in enumerate(b["table"])}


def float16_errors(b):
    """Vertex error (mm) of the float16 bases against their float32 values, on bodies from the prior
    (tools/atlas_check/precision.py): ``{bodies, seed, "shape.basis": {maxMm, meanMm}, ...}``."""
    from tools.atlas_check import precision as pr

    n, seed = pr.BODIES, pr.SEED
    shape, expr = b["surface_basis"], b["expr_basis"]
    return {"bodies": n, "seed": seed,
            "shape.basis": pr.basis_error_mm(shape, pr.surface_coefficients(n, len(shape), seed)),
            "expression.basis": pr.basis_error_mm(expr, pr.expression_coefficients(n, len(expr), seed))}


def tensors_of(b):
    """Name -> (array, file) of every stored tensor."""
    rig = b["rig"]
    core = {
        "template.vertices": b["template"].astype(np.float32),
        "mesh.faces": b["faces"].astype(np.uint32),
        "mesh.uvs": b["uvs"].astype(np.float32),
        "mesh.faceUvs": b["face_uvs"].astype(np.uint32),
        "mesh.mirror": b["vertex_mirror"].astype(np.uint32),
        "skin.indices": b["skin_idx"].astype(np.uint16),
        "skin.weights": b["skin_w"].astype(np.float32),
        "skeleton.parents": b["parents"].astype(np.int32),
        "skeleton.restRotations": rig.theta_bar.astype(np.float32),
        "skeleton.restOffsets": rig.t_bar.astype(np.float32),
        "attributes.joint": rig.attr_joint.astype(np.int32),
        "attributes.lengthStart": rig.length_start.astype(np.uint32),
        "attributes.lengthJoints": rig.length_joints.astype(np.int32),
        "attributes.lengthDirections": rig.length_dirs.astype(np.float32),
        "skeleton.basis": b["skel_basis"].astype(np.float32),
    }
    for name, (_, rows) in b["keypoints"].items():
        indptr, indices, weights = to_csr(rows)
        core[f"keypoints.{name}.indptr"] = indptr
        core[f"keypoints.{name}.indices"] = indices
        core[f"keypoints.{name}.weights"] = weights
    bases = {
        # Through float32 (the values version 1 stored), so that the recorded error is against those.
        "shape.basis": b["surface_basis"].astype(np.float32).astype(np.float16),
        "expression.vertexIndices": b["expr_idx"].astype(np.uint32),
        "expression.basis": b["expr_basis"].astype(np.float32).astype(np.float16),
    }
    assert all(bases[n].dtype == np.float16 for n in HALF_TENSORS)
    return {**{k: (v, CORE_FILE) for k, v in core.items()}, **{k: (v, BASES_FILE) for k, v in bases.items()}}


def model_json(b, tensors, files, provenance, lods):
    lo, hi = b["attribute_ranges"]
    joint_index = {n: i for i, n in enumerate(b["names"])}
    return {
        "format": "atlas-web-model",
        "version": FORMAT_VERSION,
        "name": "default",
        "units": "meters",
        "axes": {"up": "+Y", "forward": "+Z", "left": "+X"},
        "conventions": {
            "matrices": "4x4, column-major, acting on column vectors",
            "euler": "XYZ: R(θ) = Rx(θx)·Ry(θy)·Rz(θz) (three.js 'XYZ'), radians",
            "forwardKinematics": "supplement §C; see docs/model-format.md",
        },
        "mesh": {
            "vertices": int(len(b["template"])), "faces": int(len(b["faces"])), "uvs": int(len(b["uvs"])),
            "parts": [
                {"name": "body", "vertexStart": 0, "vertexCount": mh.BODY_VERTEX_COUNT,
                 "faceStart": 0, "faceCount": int(len(b["base"].group_faces["body"]))},
                {"name": "eyes", "vertexStart": mh.BODY_VERTEX_COUNT, "vertexCount": 2 * b["eye_count"],
                 "faceStart": int(len(b["base"].group_faces["body"])),
                 "faceCount": int(sum(len(b["base"].group_faces[g]) for g in mh.EYE_GROUPS))},
            ],
        },
        "joints": [{"name": n, "parent": int(p), "mirror": joint_index[mirror_name(n)]}
                   for n, p in zip(b["names"], b["parents"])],
        "skeletalAttributes": [
            {"name": name, "kind": kind, "joint": joint_index[joint], "min": float(lo[a]), "max": float(hi[a]),
             "mirror": int(b["attr_mirror"][a]), "units": "log2" if kind == "scale" else "meters"}
            for a, (name, kind, joint, _) in enumerate(b["table"])
        ],
        "shapeComponents": int(len(b["surface_basis"])),
        "skeletonComponents": int(len(b["skel_basis"])),
        "expressions": list(b["expression_names"]),
        "maxInfluences": int(b["skin_idx"].shape[1]),
        "lods": lods,
        "keypoints": {name: {"names": names, "count": len(names)} for name, (names, _) in b["keypoints"].items()},
        "faceMeshIndices": b["face_mesh_index"],
        "learned": {"poseCorrectives": None, "posePrior": None, "handPoseSpace": None, "jointLimits": None},
        "statistics": {
            "shapeExplainedVariance": float(b["surface_ratio"][: len(b["surface_basis"])].sum()),
            "skeletonExplainedVariance": float(b["skel_ratio"][: len(b["skel_basis"])].sum()),
            "skeletonMeanMaxAbs": float(np.abs(b["skel_mean"]).max()),
            "float16": float16_errors(b),
            "foldFree": fold_free_statistics(b),
            **({"combinedFoldCaps": [{"edit": label, "attributes": names, "factor": round(float(t), 4)}
                                     for label, names, t in b["combined_fold_caps"]]}
               if b.get("combined_fold_caps") else {}),
        },
        "tensors": {name: {"file": f, "dtype": _CODES[a.dtype], "shape": list(a.shape)} for name, (a, f) in tensors.items()},
        "files": files,
        "provenance": provenance,
    }


def save_safetensors(tensors, path, metadata):
    """Write ``tensors`` (name -> little-endian array) as safetensors, byte for byte the same on every
    run: names sorted, header keys sorted (safetensors' own writer orders its metadata by hash)."""
    header, offset = {"__metadata__": dict(sorted(metadata.items()))}, 0
    for name in sorted(tensors):
        a = tensors[name]
        header[name] = {"dtype": _CODES[a.dtype], "shape": list(a.shape), "data_offsets": [offset, offset + a.nbytes]}
        offset += a.nbytes
    text = json.dumps(header, sort_keys=True, separators=(",", ":")).encode()
    text += b" " * (-len(text) % 8)
    with open(path, "wb") as f:
        f.write(len(text).to_bytes(8, "little"))
        f.write(text)
        for name in sorted(tensors):
            f.write(np.ascontiguousarray(tensors[name]).astype(tensors[name].dtype.newbyteorder("<"), copy=False).tobytes())


def write(b, out_dir, provenance, lods):
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    tensors = tensors_of(b)
    files = {}
    for file in (CORE_FILE, BASES_FILE):
        chosen = {k: np.ascontiguousarray(a) for k, (a, f) in tensors.items() if f == file}
        save_safetensors(chosen, out_dir / file, metadata={"format": "atlas-web-model", "version": str(FORMAT_VERSION)})
        (out_dir / file).chmod(0o644)
        data = (out_dir / file).read_bytes()
        files[file] = {"bytes": len(data), "sha256": hashlib.sha256(data).hexdigest()}
    meta = model_json(b, tensors, files, provenance, lods)
    (out_dir / "model.json").write_text(json.dumps(meta, indent=1) + "\n")
    return meta
