"""The comparison inputs: the body renders of docs/img/model/ (this repository's own pictures of its
model, no third-party licence) cut to what each model sees in MediaPipe's pipeline, plus seeded
uniform noise over the model's input range.

Each surface-N.png is four 360×360 panels (front, side, front, side). The front panels 0 and 2 of
surface-1 and surface-2 give four bodies; the boxes below (left, top, right, bottom in panel pixels,
the same on all four: the renders share a camera) cut the head and shoulders, the face and the hands.
The crop is resized to the model's input with PIL's bilinear filter.
"""

from pathlib import Path

import numpy as np
from PIL import Image

ROOT = Path(__file__).resolve().parents[2]
PANEL = 360
RENDERS = (("docs/img/model/surface-1.png", 0), ("docs/img/model/surface-1.png", 2),
           ("docs/img/model/surface-2.png", 0), ("docs/img/model/surface-2.png", 2))

# What each kind of model is shown: the whole body (pose, segmentation), the head and shoulders (the
# short-range face detector), the face (face landmarks), a forearm and hand (palm detector) and a hand
# (hand landmarks), the left and right one on alternate panels.
BOXES = {
    "body": ((0, 0, 360, 360),),
    "upper": ((120, 0, 240, 120),),
    "face": ((150, 8, 210, 68),),
    "palm": ((30, 100, 130, 200), (230, 100, 330, 200)),
    "hand": ((60, 135, 100, 175), (260, 135, 300, 175)),
}
# MediaPipe turns the hand crop so that the fingers point up; the renders' hands hang down. (Upright,
# the hand model's presence score on these crops is 0.99; as they hang, 0.04.)
UPRIGHT = {"hand"}

RANDOM_SEEDS = (0, 1)


def image_pixels(kind: str, size: tuple[int, int]) -> list[tuple[str, np.ndarray]]:
    """[(label, [H,W,3] uint8 RGB)] for a kind of crop, resized (bilinear) to size = (H, W)."""
    if kind not in BOXES:
        raise KeyError(f"unknown image kind {kind!r} (one of {sorted(BOXES)})")
    h, w = size
    out = []
    for i, (file, panel) in enumerate(RENDERS):
        boxes = BOXES[kind]
        box = boxes[i % len(boxes)]
        image = Image.open(ROOT / file).convert("RGB").crop((PANEL * panel, 0, PANEL * (panel + 1), PANEL))
        crop = image.crop(box)
        if kind in UPRIGHT:
            crop = crop.transpose(Image.Transpose.ROTATE_180)
        crop = crop.resize((w, h), Image.BILINEAR)
        turned = ", turned 180°" if kind in UPRIGHT else ""
        out.append((f"{file}[panel {panel}, {kind} {box}{turned}]", np.asarray(crop, np.uint8)))
    return out


def to_input(pixels: np.ndarray, value_range: tuple[float, float]) -> np.ndarray:
    """[H,W,3] uint8 -> [1,H,W,3] float32 over value_range, as lo + u8 * (hi - lo) / 255 computed in
    float64 and rounded once to float32 (what the Node test computes with Math.fround)."""
    lo, hi = value_range
    return (lo + pixels.astype(np.float64) * ((hi - lo) / 255.0)).astype(np.float32)[None]


def random_input(shape: list[int], value_range: tuple[float, float], seed: int) -> np.ndarray:
    """Seeded uniform float32 noise of `shape` over value_range."""
    lo, hi = value_range
    return (lo + np.random.RandomState(seed).rand(*shape) * (hi - lo)).astype(np.float32)
