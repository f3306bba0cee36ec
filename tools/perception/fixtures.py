"""The CI fixture: for each model one rendered input and TFLite's outputs on it, so that the Node test
(tests/node/perception_models.test.ts) checks the shipped ONNX files in onnxruntime-web without
TensorFlow.

Per model: NAME.json (layout, measured differences) and NAME.bin.gz (gzip, mtime 0): the input as
[H,W,3] uint8 RGB, then each output as float32 little-endian, in the JSON's order. Outputs larger
than MAX_FULL elements keep every STRIDE-th element of their flattened row-major data only.
"""

import gzip
import json
from pathlib import Path

import numpy as np

from . import images
from .compare import Pair

MAX_FULL = 100_000
STRIDE = 4


def write_fixture(spec, pair: Pair, onnx_file: str, out_dir: Path) -> dict:
    """Write NAME.json and NAME.bin.gz for a model; returns the JSON."""
    shape = pair.input_shape
    label, pixels = images.image_pixels(spec.images, (shape[1], shape[2]))[0]
    x = images.to_input(pixels, spec.input_range)
    ref, got = pair.run_tflite(x), pair.run_onnx(x)
    blob = [pixels.tobytes()]
    offset = len(blob[0])
    outputs = []
    for name in pair.output_names:
        flat = ref[name].astype("<f4").reshape(-1)
        stride = STRIDE if flat.size > MAX_FULL else 1
        kept = flat[::stride]
        diff = float(np.abs(ref[name].astype(np.float64) - got[name]).max())
        outputs.append({
            "name": name, "shape": list(ref[name].shape), "stride": stride, "offset": offset,
            "count": int(kept.size), "max_abs_diff_onnxruntime_cpu": diff,
        })
        blob.append(kept.tobytes())
        offset += kept.nbytes
    meta = {
        "model": onnx_file,
        "image": label,
        "input": {
            "name": pair.session.get_inputs()[0].name, "shape": shape, "layout": "[1,H,W,3] NHWC RGB",
            "range": list(spec.input_range), "offset": 0, "bytes": len(blob[0]),
            "formula": "Math.fround(lo + u8 * ((hi - lo) / 255)) in float64",
        },
        "outputs": outputs,
        "note": "max_abs_diff_onnxruntime_cpu: onnxruntime 1.19.2 CPU EP (Python) vs TFLite on this input",
    }
    out_dir.mkdir(parents=True, exist_ok=True)
    (out_dir / f"{spec.name}.bin.gz").write_bytes(gzip.compress(b"".join(blob), compresslevel=9, mtime=0))
    (out_dir / f"{spec.name}.json").write_text(json.dumps(meta, indent=2) + "\n")
    return meta
