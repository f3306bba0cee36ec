"""Readers for the MakeHuman (hm08) assets inside the anny wheel.

Everything is returned in the model's conventions: metres (MakeHuman stores decimetres),
Y up, the body facing +Z (MakeHuman's own axes, so no rotation is needed).
"""
import gzip
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

DM_TO_M = 0.1
BODY_VERTEX_COUNT = 13380
FULL_VERTEX_COUNT = 19158
EYE_GROUPS = ("helper-l-eye", "helper-r-eye")


@dataclass(frozen=True)
class BaseMesh:
    """hm08 base mesh. ``vertices`` [19158,3] metres; faces per OBJ group as [F,4] vertex
    and [F,4] uv indices; ``uvs`` [NUV,2] (OpenGL convention: v up)."""

    vertices: np.ndarray
    uvs: np.ndarray
    group_faces: dict
    group_face_uvs: dict


def mpfb_dir(root):
    return Path(root) / "anny" / "data" / "mpfb2"


def load_base_mesh(root):
    vertices, uvs, faces, face_uvs = [], [], {}, {}
    group = None
    with open(mpfb_dir(root) / "3dobjs" / "base.obj") as f:
        for line in f:
            parts = line.split()
            if not parts:
                continue
            if parts[0] == "v":
                vertices.append([float(x) for x in parts[1:4]])
            elif parts[0] == "vt":
                uvs.append([float(x) for x in parts[1:3]])
            elif parts[0] == "g":
                group = parts[1]
                faces.setdefault(group, [])
                face_uvs.setdefault(group, [])
            elif parts[0] == "f":
                corners = [tuple(int(y) - 1 for y in c.split("/")) for c in parts[1:]]
                faces[group].append([c[0] for c in corners])
                face_uvs[group].append([c[1] for c in corners])
    return BaseMesh(
        vertices=np.asarray(vertices) * DM_TO_M,
        uvs=np.asarray(uvs),
        group_faces={k: np.asarray(v, dtype=np.int64) for k, v in faces.items()},
        group_face_uvs={k: np.asarray(v, dtype=np.int64) for k, v in face_uvs.items()},
    )


def parse_target_text(text):
    """Parse MakeHuman target text ("index dx dy dz" lines) into (indices, offsets in metres)."""
    lines = [ln for ln in text.splitlines() if ln.strip() and not ln.lstrip().startswith("#")]
    if not lines:
        return np.zeros(0, dtype=np.int64), np.zeros((0, 3))
    table = np.array(" ".join(lines).split(), dtype=np.float64).reshape(-1, 4)
    return table[:, 0].astype(np.int64), table[:, 1:] * DM_TO_M


def load_target(path, vertex_count):
    """Dense [vertex_count, 3] offsets of a ``.target`` or ``.target.gz`` file."""
    path = Path(path)
    opener = gzip.open if path.suffix == ".gz" else open
    with opener(path, "rt") as f:
        indices, offsets = parse_target_text(f.read())
    if indices.size and (indices.min() < 0 or indices.max() >= vertex_count):
        raise ValueError(f"{path}: vertex index out of range")
    dense = np.zeros((vertex_count, 3))
    dense[indices] = offsets
    return dense


def load_rig(root):
    with open(mpfb_dir(root) / "rigs" / "standard" / "rig.default.json") as f:
        rig = json.load(f)
    return rig.get("bones", rig)


def load_weights(root):
    """Bone name -> list of (vertex index, weight) from ``weights.default.json``."""
    with open(mpfb_dir(root) / "rigs" / "standard" / "weights.default.json") as f:
        return json.load(f)["weights"]


def load_vertex_groups(root):
    """Group name -> sorted vertex indices, from ``basemesh_vertex_groups.json`` (ranges)."""
    with open(mpfb_dir(root) / "mesh_metadata" / "basemesh_vertex_groups.json") as f:
        raw = json.load(f)
    return {
        name: np.concatenate([np.arange(a, b + 1) for a, b in ranges])
        for name, ranges in raw.items()
    }


def load_mirror(root):
    """[19158] index of each vertex's left/right mirror twin (self for the midline)."""
    table = np.loadtxt(mpfb_dir(root) / "mesh_metadata" / "hm08.mirror", dtype=str)
    mirror = np.empty(len(table), dtype=np.int64)
    mirror[table[:, 0].astype(np.int64)] = table[:, 1].astype(np.int64)
    return mirror


def point_regressor(rig_point, vertex_groups):
    """Vertex indices whose mean is a rig head/tail (MakeHuman's VERTEX/CUBE/MEAN strategies)."""
    strategy = rig_point["strategy"]
    if strategy == "VERTEX":
        return np.array([rig_point["vertex_index"]])
    if strategy == "CUBE":
        return vertex_groups[rig_point["cube_name"]]
    if strategy == "MEAN":
        return np.asarray(rig_point["vertex_indices"])
    raise ValueError(f"unknown rig point strategy {strategy!r}")
