"""Where the models' input ranges (models.py input_range) come from: the graph configs that MediaPipe
compiled into each package's wasm binary. Each ImageToTensorCalculator's serialized
`output_tensor_float_range {min max}` is found by its bytes, and the model files, output calculators
and streams named around it say which model it feeds.

    tools/perception/.venv/bin/python -m tools.perception.input_ranges [CACHE_DIR]
"""

import re
import struct
import sys
from pathlib import Path

from .fetch import Package
from .models import PACKAGES

ROOT = Path(__file__).resolve().parents[2]
WASM = {
    "@mediapipe/pose@0.5.1675469404": "package/pose_solution_simd_wasm_bin.wasm",
    "@mediapipe/holistic@0.5.1675471629": "package/holistic_solution_simd_wasm_bin.wasm",
    "@mediapipe/selfie_segmentation@0.1.1675465747": "package/selfie_segmentation_solution_simd_wasm_bin.wasm",
}
# min (field 1, fixed32) then max (field 2, fixed32), as protobuf writes a FloatRange.
RANGES = {(lo, hi): b"\x0d" + struct.pack("<f", lo) + b"\x15" + struct.pack("<f", hi) for lo, hi in ((-1.0, 1.0), (0.0, 1.0))}
NAMES = re.compile(rb"[A-Za-z_/.]{8,}")
# Names that tell which model a calculator feeds: a model file, an output calculator, a subgraph's stream.
CLUES = re.compile(rb"\.tflite|TensorsTo|face_flag|hand_landmarks_from_pose|segmentation")


def main() -> None:
    """Print each range found with the model files and calculators named around it."""
    cache = Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "tools/.cache/perception"
    for spec in PACKAGES:
        package = Package(spec, cache)
        binary = package.read(WASM[spec])
        package.close()
        for (lo, hi), pattern in RANGES.items():
            for m in re.finditer(re.escape(pattern), binary):
                around = binary[max(0, m.start() - 3000) : m.start() + 600]
                names = [n.decode() for n in NAMES.findall(around) if CLUES.search(n)]
                print(f"{spec} [{lo:g}, {hi:g}] at byte {m.start()}: {', '.join(dict.fromkeys(names))}")


if __name__ == "__main__":
    main()
