"""Write the golden fixtures other implementations (Rust/wasm, TypeScript, WGSL) are tested
against, computed by the numpy reference from the committed default model:

  tests/fixtures/model/forward.json       random parameters -> joints, skinning transforms,
                                          rest and posed vertices of a vertex subset, keypoints
                                          (with the pose correctives when the model has them;
                                          poses inside its joint limits)
  tests/fixtures/model/subdivision.json   Catmull-Clark stencils, faces, UVs and LOD skin
                                          weights (small meshes in full, the template sampled,
                                          with rows that more than 8 joints reach)
  tests/fixtures/model/levels.json        what the GPU kernels read per level (tools/gpu_bench's
                                          port of the viewer's level data): render vertices, faces
                                          around vertices and sorted skin joints as sha256, sorted
                                          skin weights sampled

Usage: ``tools/.venv/bin/python -m tools.make_fixtures``. Deterministic (fixed seed)."""
import hashlib
import json
from pathlib import Path

import numpy as np

from tools.atlas_ref import forward as fw
from tools.atlas_ref.io import load_model
from tools.atlas_ref.subdivision import edge_table, lod_levels_skin, lod_stencil, skin_matrix, subdivide, subdivide_uvs
from tools.gpu_bench.levels import build_levels

REPO = Path(__file__).resolve().parent.parent
MODEL_DIR = REPO / "public" / "models" / "default"
OUT = REPO / "tests" / "fixtures" / "model"
SEED = 424242


def column_major(m):
    """[..., 4, 4] -> [..., 16] in column-major order (the files' matrix layout)."""
    return np.swapaxes(m, -1, -2).reshape(m.shape[:-2] + (16,))


def vertex_subset(model, rng, count=256):
    v = len(model.t["template.vertices"])
    picks = set(np.linspace(0, v - 1, count // 2).astype(int).tolist())
    picks |= set(rng.choice(model.t["expression.vertexIndices"].astype(int), count // 4, replace=False).tolist())
    picks |= set(rng.choice(v, count // 4, replace=False).tolist())
    return np.array(sorted(picks))


def cases(model, rng):
    meta = model.meta
    joints = len(meta["joints"])

    def params(**kw):
        p = fw.identity_params(model)
        p.update(kw)
        return p

    surface = rng.normal(size=meta["shapeComponents"])
    skeleton = rng.normal(size=meta["skeletonComponents"])
    attribute_offsets = rng.normal(0, 0.1, 76) * np.array([0.3 if a["kind"] == "scale" else 0.1 for a in meta["skeletalAttributes"]])
    # The evaluators clamp ℓ = Kᵀβ^k + δℓ to the attribute ranges and the reference does not: move δℓ so that ℓ
    # lands inside them, which keeps the fixture valid for both.
    lower = np.array([a["min"] for a in meta["skeletalAttributes"]])
    upper = np.array([a["max"] for a in meta["skeletalAttributes"]])
    ell = fw.skeletal_attributes(model, skeleton, attribute_offsets)
    attribute_offsets = attribute_offsets + np.clip(ell, lower, upper) - ell
    rotations = rng.normal(0, 0.3, (joints, 3))
    if "jointLimits.lower" in model.t:  # the CPU evaluator clamps to the limits, the reference does not
        rotations = np.clip(rotations, model.t["jointLimits.lower"], model.t["jointLimits.upper"])
    translation = rng.normal(0, 0.2, 3)
    expression = rng.uniform(0, 1, len(meta["expressions"]))
    return {
        "zero": params(),
        "surface": params(surface=surface),
        "skeleton": params(skeleton=skeleton, attribute_offsets=attribute_offsets),
        "pose": params(rotations=rotations, translation=translation),
        "expression": params(expression=expression),
        "all": params(surface=surface, skeleton=skeleton, attribute_offsets=attribute_offsets, rotations=rotations,
                      translation=translation, expression=expression),
    }


def forward_fixture(model, rng):
    subset = vertex_subset(model, rng)
    out = []
    for name, p in cases(model, rng).items():
        result = fw.forward(model, p)
        joints = result["world"][:, :3, 3]
        out.append({
            "name": name,
            "params": {k: np.asarray(v).tolist() for k, v in p.items()},
            "world": column_major(result["world"]).tolist(),
            "skinning": column_major(result["skinning"]).tolist(),
            "restVertices": result["restVertices"][subset].tolist(),
            "vertices": result["vertices"][subset].tolist(),
            "keypoints": {k: fw.keypoints(model, k, joints, result["vertices"]).tolist() for k in model.meta["keypoints"]},
        })
    return {"vertexIndices": subset.tolist(), "cases": out}


def small_mesh_fixture(name, vertices, faces):
    stencil, children = subdivide(faces, len(vertices))
    coo = stencil.tocoo()
    edges, face_edges = edge_table(faces)
    return {"name": name, "vertices": vertices.tolist(), "faces": faces.tolist(), "edges": edges.tolist(),
            "faceEdges": face_edges.tolist(), "children": children.tolist(),
            "stencil": {"shape": list(stencil.shape), "rows": coo.row.tolist(), "cols": coo.col.tolist(), "weights": coo.data.tolist()},
            "subdivided": (stencil @ vertices).tolist()}


def template_lod_fixture(model, rng):
    faces = model.t["mesh.faces"].astype(np.int64)
    x = model.t["template.vertices"]
    count = len(x)
    out = []
    uvs, face_uvs = model.t["mesh.uvs"], model.t["mesh.faceUvs"].astype(np.int64)
    for lod in model.meta["lods"][1:]:
        stencil, children = lod_stencil(faces, count, lod["subdivisions"])
        # Also rows that more than 8 joints reach, where keeping the 8 largest weights matters.
        reach = np.diff((stencil @ skin_matrix(model.t["skin.indices"], model.t["skin.weights"], len(model.parents))).tocsr().indptr)
        crowded = np.flatnonzero(reach > 8)
        rows = np.unique(np.concatenate([[0, 1, count - 1, count, stencil.shape[0] - 1],
                                         rng.choice(stencil.shape[0], 40, replace=False),
                                         crowded[np.linspace(0, len(crowded) - 1, 12).astype(int)]]))
        idx, w = lod_levels_skin(faces, count, lod["subdivisions"], model.t["skin.indices"], model.t["skin.weights"],
                                 len(model.parents))
        u, fu = uvs, face_uvs
        for _ in range(lod["subdivisions"]):
            u, fu = subdivide_uvs(fu, u)
        coo = stencil.tocoo()
        out.append({
            "name": lod["name"], "vertices": int(stencil.shape[0]), "faces": int(len(children)),
            "stencilNonZeros": int(stencil.nnz),
            "stencilColumnMoment": float(np.sum(coo.data * coo.col)),
            "positionSum": (stencil @ x).sum(axis=0).tolist(),
            "firstChildren": children[:8].tolist(),
            "rows": [{"row": int(r), "cols": stencil[r].indices.tolist(), "weights": stencil[r].data.tolist(),
                      "position": (stencil[r] @ x)[0].tolist(), "skinIndices": idx[r].tolist(), "skinWeights": w[r].tolist(),
                      "jointsReaching": int(reach[r])}
                     for r in rows],
            # uv values only: the viewer numbers its uvs differently (it shares an edge's midpoint).
            "firstUvs": u[fu[:2].ravel()].tolist(),
        })
    return out


def levels_fixture(model, rng):
    """Per level up to `high` (at `ultra` exact weight ties may sort either way between float32 and
    float64 blends): counts, sha256 of the uint32/uint8 arrays as little-endian bytes, weights sampled."""
    def sha(array):
        return hashlib.sha256(np.ascontiguousarray(array).astype(array.dtype.newbyteorder("<")).tobytes()).hexdigest()
    out = []
    for level in build_levels(model, "high"):
        sample = np.sort(rng.choice(level.vertex_count, 256, replace=False))
        out.append({
            "name": level.name, "vertexCount": level.vertex_count, "renderCount": len(level.render_vertices),
            "renderVerticesSha256": sha(level.render_vertices), "faceOffsetsSha256": sha(level.face_offsets),
            "vertexFacesSha256": sha(level.vertex_faces), "sortedJointsSha256": sha(level.joints),
            "sampleVertices": sample.tolist(), "sampleSortedWeights": level.weights[sample].tolist(),
        })
    return {"levels": out}


def main():
    model = load_model(MODEL_DIR)
    rng = np.random.default_rng(SEED)
    OUT.mkdir(parents=True, exist_ok=True)
    files = {name: info["sha256"] for name, info in model.meta["files"].items()}
    header = {"generator": "tools/make_fixtures.py", "model": "public/models/default", "modelFiles": files,
              "note": "float64 numpy reference; matrices are column-major [16] per joint"}
    forward = {**header, **forward_fixture(model, rng)}
    cube_v = np.array([[x, y, z] for x in (0.0, 1.0) for y in (0.0, 1.0) for z in (0.0, 1.0)])
    cube_f = np.array([[0, 1, 3, 2], [4, 6, 7, 5], [0, 4, 5, 1], [2, 3, 7, 6], [0, 2, 6, 4], [1, 5, 7, 3]])
    strip_v = np.array([[0, 0, 0], [1, 0, 0], [2, 0, 0.2], [0, 1, 0], [1, 1, 0.1], [2, 1, 0.0]])
    strip_f = np.array([[0, 1, 4, 3], [1, 2, 5, 4]])
    subdivision = {**header, "meshes": [small_mesh_fixture("cube", cube_v, cube_f), small_mesh_fixture("strip", strip_v, strip_f)],
                   "template": template_lod_fixture(model, rng)}
    levels = {**header, **levels_fixture(model, rng)}
    for name, data in (("forward.json", forward), ("subdivision.json", subdivision), ("levels.json", levels)):
        text = json.dumps(data, separators=(",", ":")) + "\n"
        (OUT / name).write_text(text)
        print(f"{OUT / name}: {len(text):,} bytes, sha256 {hashlib.sha256(text.encode()).hexdigest()[:16]}")


if __name__ == "__main__":
    main()
