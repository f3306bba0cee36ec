"""Build the default model: ``python -m tools.atlas_build [--bodies N] [--out DIR] [--samples FILE]
[--keep-skeleton-in-surface]``.

Deterministic for a given seed, body count and options; see tools/README.md for the run time.
The surface basis is built from the residuals' part outside the span of the skeletal attributes' vertex
fields and of the stature extents, with the crotch and acromions held (issue 11;
``tools/atlas_build/decouple.py``, ``landmarks.py``); ``--keep-skeleton-in-surface`` builds it from the
whole residuals instead (format version 1's basis), for comparison. ``--samples`` says where the
build's samples for ``tools.evaluate`` go: a scratch build should not overwrite those of the committed model."""
import argparse
import json
from pathlib import Path

import numpy as np

from . import makehuman as mh
from .build import BuildConfig, run
from .expressions import EXPRESSION_NAMES
from .keypoints import FACE_MESH_INDEX
from .provenance import provenance
from .sources import CACHE_DIR
from .writer import write
from tools.atlas_ref.subdivision import subdivide

REPO = Path(__file__).resolve().parents[2]
LOD_NAMES = {"base": 0, "high": 1, "ultra": 2}


def lod_counts(faces, vertex_count, eye_face_start, levels):
    """(vertices, faces) per level and the eyes' vertex count per level (for bodyVertices)."""
    counts, eye_counts = [], []
    f, v = faces, vertex_count
    eye_f, eye_v = faces[eye_face_start:] - faces[eye_face_start:].min(), faces[eye_face_start:].max() - faces[eye_face_start:].min() + 1
    for level in range(levels + 1):
        counts.append((v, len(f)))
        eye_counts.append(eye_v)
        stencil, f = subdivide(f, v)
        v = stencil.shape[0]
        stencil_e, eye_f = subdivide(eye_f, eye_v)
        eye_v = stencil_e.shape[0]
    return counts, eye_counts


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--bodies", type=int, default=BuildConfig.bodies, help="training bodies")
    parser.add_argument("--test-bodies", type=int, default=BuildConfig.test_bodies, help="held-out bodies")
    parser.add_argument("--seed", type=int, default=BuildConfig.seed)
    parser.add_argument("--out", type=Path, default=REPO / "public" / "models" / "default")
    parser.add_argument("--samples", type=Path, default=CACHE_DIR / "build" / "samples.npz",
                        help="where the samples for tools.evaluate go (default: %(default)s, the committed model's)")
    parser.add_argument("--keep-skeleton-in-surface", action="store_true",
                        help="build the surface basis from the whole residuals, skeleton part included (format "
                             "version 1's basis; for comparison), instead of their part off the span of the 76 "
                             "attributes' vertex fields and stature extents with crotch and acromions held (issue 11)")
    parser.add_argument("--per-attribute-fold-caps-only", action="store_true",
                        help="cap each attribute's range only where it folds the skin alone (format version 2's first "
                             "ranges; for comparison), not also where attributes edited together fold it: each family "
                             "all at its minimum or maximum, each pair whose transition zones meet at its range's "
                             "corners (issue 11, item 2; tools/atlas_build/ranges.py)")
    args = parser.parse_args()
    config = BuildConfig(bodies=args.bodies, test_bodies=args.test_bodies, seed=args.seed,
                         surface_off_skeleton=not args.keep_skeleton_in_surface,
                         combined_fold_caps=not args.per_attribute_fold_caps_only)
    b = run(config)
    b["expression_names"] = EXPRESSION_NAMES
    names = b["keypoints"]["face"][0]
    b["face_mesh_index"] = {n: FACE_MESH_INDEX[n] for n in names if n in FACE_MESH_INDEX}
    body_faces = len(b["base"].group_faces["body"])
    counts, eye_counts = lod_counts(b["faces"], len(b["template"]), body_faces, max(LOD_NAMES.values()))
    b["eye_lod_vertices"] = eye_counts
    lods = [{"name": n, "subdivisions": l, "vertices": int(counts[l][0]), "faces": int(counts[l][1]),
             "bodyVertices": int(counts[l][0] - eye_counts[l]), "stored": False} for n, l in LOD_NAMES.items()]
    built = provenance(config)
    built["build"]["surfaceOffSkeleton"] = config.surface_off_skeleton
    built["build"]["combinedFoldCaps"] = config.combined_fold_caps
    meta = write(b, args.out, built, lods)
    args.samples.parent.mkdir(parents=True, exist_ok=True)
    # The wall time stays out of model.json, which must come out byte for byte the same every run.
    np.savez(args.samples, build_seconds=b["seconds"], posed=b["posed"], heads=b["heads"], bodies=config.bodies,
             train_ell=b["train_fit"][0], test_ell=b["test_fit"][0],
             train_theta=b["train_fit"][1], test_theta=b["test_fit"][1],
             train_tau=b["train_fit"][2], test_tau=b["test_fit"][2],
             train_residual=b["train_fit"][3], test_residual=b["test_fit"][3],
             skin_lost=b["skin_lost"], skin_dense=b["skin_dense"].astype(np.float32))
    print(json.dumps({"files": meta["files"], "lods": meta["lods"], "seconds": round(b["seconds"])}, indent=1))


if __name__ == "__main__":
    main()
