"""Where pose_landmark_full's segmentation logits (`Identity_2`) differ between ONNX and TFLite: per
render, the largest difference, the logit and its gradient there, and the median gradient where the
difference exceeds a tenth of its maximum against elsewhere (docs/perception.md).

    tools/perception/.venv/bin/python -m tools.perception.segmentation_edges [CACHE_DIR]
"""

import sys
import tempfile
from pathlib import Path

import numpy as np

from . import images
from .compare import Pair
from .fetch import Package
from .models import MODELS

ROOT = Path(__file__).resolve().parents[2]


def main() -> None:
    """Print one line per body render."""
    spec = next(m for m in MODELS if m.name == "pose_landmark_full")
    cache = Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "tools/.cache/perception"
    package = Package(spec.package, cache)
    with tempfile.TemporaryDirectory() as tmp:
        tflite = Path(tmp) / f"{spec.name}.tflite"
        tflite.write_bytes(package.read(spec.path))
        pair = Pair(tflite, (ROOT / f"public/models/perception/{spec.name}.onnx").read_bytes())
        for label, pixels in images.image_pixels(spec.images, (256, 256)):
            x = images.to_input(pixels, spec.input_range)
            ref = pair.run_tflite(x)["Identity_2"][0, :, :, 0].astype(np.float64)
            diff = np.abs(ref - pair.run_onnx(x)["Identity_2"][0, :, :, 0])
            gradient = np.hypot(*np.gradient(ref))
            y, x_ = np.unravel_index(diff.argmax(), diff.shape)
            big = diff > 0.1 * diff.max()
            print(f"{label}: max |ONNX − TFLite| {diff.max():.3g} at row {y}, column {x_} (logit {ref[y, x_]:.0f}, "
                  f"gradient {gradient[y, x_]:.0f}/px); median gradient {np.median(gradient[big]):.0f}/px where the "
                  f"difference exceeds a tenth of its maximum, {np.median(gradient[~big]):.1f}/px elsewhere")
    package.close()


if __name__ == "__main__":
    main()
