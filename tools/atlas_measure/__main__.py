"""Writes tests/fixtures/model/measurements.json: the reference's measurements of a few bodies of the
default model (the template, skeleton and surface edits), for tests/node/measure_model.test.ts.

    tools/.venv/bin/python -m tools.atlas_measure [model_dir] [out.json]
"""
import json
import sys
from pathlib import Path

import numpy as np

from tools.atlas_ref import forward as fw
from tools.atlas_ref.io import load_model

from .reference import landmarks, measure

ROOT = Path(__file__).resolve().parents[2]


def bodies(model):
    """(name, parameters) of the bodies measured: each kind of edit alone, then together."""
    names = [a["name"] for a in model.meta["skeletalAttributes"]]
    offsets = np.zeros(len(names))
    for name, value in (("length.upperleg.L", 0.05), ("length.upperleg.R", 0.05), ("length.spine.chest", 0.03),
                        ("length.upperarm.L", -0.03), ("length.upperarm.R", -0.03)):
        offsets[names.index(name)] = value
    skeleton = np.zeros(model.meta["skeletonComponents"])
    skeleton[:3] = (1.5, -1.0, 0.5)
    surface = np.zeros(model.meta["shapeComponents"])
    surface[:4] = (2.0, -1.5, 1.0, 0.5)
    out = []
    for name, edits in (("template", {}), ("skeleton", {"skeleton": skeleton}),
                        ("attributes", {"attribute_offsets": offsets}), ("surface", {"surface": surface}),
                        ("all", {"skeleton": skeleton, "attribute_offsets": offsets, "surface": surface})):
        p = fw.identity_params(model)
        p.update(edits)
        out.append((name, p))
    return out


def main():
    model_dir = Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "public/models/default"
    out = Path(sys.argv[2]) if len(sys.argv) > 2 else ROOT / "tests/fixtures/model/measurements.json"
    model = load_model(model_dir)
    marks = landmarks(model)
    fixture = {
        "writtenBy": "tools/atlas_measure (numpy, scipy ConvexHull)",
        "model": model.meta["files"]["model.safetensors"]["sha256"],
        "landmarks": {"acromion": list(marks["acromion"]),
                      "fingertips": [marks["fingertips"]["L"], marks["fingertips"]["R"]],
                      "midlineCount": int(len(marks["midline"]))},
        "bodies": [],
    }
    for name, p in bodies(model):
        fixture["bodies"].append({
            "name": name,
            "surface": p["surface"][:4].tolist(),
            "skeleton": p["skeleton"][:3].tolist(),
            "attributeOffsets": p["attribute_offsets"].tolist(),
            "measurements": measure(model, p, marks),
        })
        print(name, json.dumps(fixture["bodies"][-1]["measurements"]), flush=True)
    out.write_text(json.dumps(fixture, indent=1) + "\n")


if __name__ == "__main__":
    main()
