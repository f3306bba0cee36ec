"""A one-off check of the Convolution2DTransposeBias -> TRANSPOSE_CONV rewrite against MediaPipe itself.

TensorFlow's interpreter cannot run MediaPipe's custom op, so the conversion compares
selfie_segmentation.onnx with the rewritten TFLite file. This compares it with MediaPipe 0.10.14's
own SelfieSegmentation solution (its kernel of the custom op, its wheel's copy of the model) on the
first body render at 256×256, where MediaPipe's crop and resize are the identity. Two environments:

    VENV_WITH_MEDIAPIPE/bin/python -m tools.perception.check_selfie_mediapipe mediapipe /tmp/selfie_mp.npz
    tools/perception/.venv/bin/python -m tools.perception.check_selfie_mediapipe compare /tmp/selfie_mp.npz

(the first needs `mediapipe==0.10.14` and pillow; the second is the conversion's venv).
"""

import sys
from pathlib import Path

import numpy as np

from . import images

MODEL = Path(__file__).resolve().parents[2] / "public/models/perception/selfie_segmentation.onnx"


def run_mediapipe(out: Path) -> None:
    """Write the render's pixels and MediaPipe's mask to `out`."""
    import mediapipe as mp

    _, pixels = images.image_pixels("body", (256, 256))[0]
    with mp.solutions.selfie_segmentation.SelfieSegmentation(model_selection=0) as segmenter:
        mask = segmenter.process(np.ascontiguousarray(pixels)).segmentation_mask
    np.savez(out, pixels=pixels, mask=mask, mediapipe=mp.__version__)


def compare(saved: Path) -> None:
    """Print max and mean |ONNX − MediaPipe| of the mask and the pixels that fall on the other side of 0.5."""
    import onnxruntime as ort

    data = np.load(saved)
    session = ort.InferenceSession(str(MODEL), providers=["CPUExecutionProvider"])
    x = images.to_input(data["pixels"], (0.0, 1.0))
    ours = session.run(None, {session.get_inputs()[0].name: x})[0][0, :, :, 0]
    theirs = data["mask"]
    if theirs.shape != ours.shape:
        raise ValueError(f"MediaPipe's mask is {theirs.shape}, the model's {ours.shape}")
    d = np.abs(ours.astype(np.float64) - theirs)
    flipped = int(((ours > 0.5) != (theirs > 0.5)).sum())
    print(f"selfie_segmentation.onnx vs MediaPipe {data['mediapipe']}: max abs {d.max():.2e}, mean {d.mean():.2e}, "
          f"{flipped} of {d.size} pixels on the other side of 0.5")


if __name__ == "__main__":
    if len(sys.argv) != 3 or sys.argv[1] not in ("mediapipe", "compare"):
        sys.exit("usage: python -m tools.perception.check_selfie_mediapipe mediapipe|compare FILE.npz")
    (run_mediapipe if sys.argv[1] == "mediapipe" else compare)(Path(sys.argv[2]))
