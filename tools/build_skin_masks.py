"""Copies MakeHuman/MPFB's CC0 skin region masks from the anny wheel into public/assets/skin/,
downsampled to 1024², for the viewer's skin material (src/scene/skinMaterial.ts).

    tools/.venv/bin/python tools/build_skin_masks.py [path/to/anny/data/mpfb2]

Without an argument it uses the wheel unpacked by the model build (tools/.cache/).

The images keep MPFB's orientation: row 0 is the top of the texture, where the base mesh's uv v = 1
(its UVs are OpenGL's, v up), so a texel of uv (u, v) is at column u·W, row (1 − v)·H.
"""
import pathlib
import sys

from PIL import Image

# Region name in the viewer -> MPFB's file name. `mouth` is the inside of the mouth: the base mesh
# closes the mouth with a pocket of its own faces, which an open jaw shows.
MASKS = {
    "lips": "lips",
    "fingernails": "fingernails",
    "toenails": "toenails",
    "aureolae": "aureolae",
    "eyelids": "eyelids",
    "ears": "ears",
    "face": "face",
    "mouth": "inside-mouth",
}
SIZE = 1024
ROOT = pathlib.Path(__file__).resolve().parent.parent
OUT = ROOT / "public" / "assets" / "skin"


def find_mpfb2() -> pathlib.Path:
    if len(sys.argv) > 1:
        return pathlib.Path(sys.argv[1])
    hits = sorted((ROOT / "tools" / ".cache").glob("**/anny/data/mpfb2"))
    if not hits:
        sys.exit("anny wheel not unpacked under tools/.cache: run the model build first or pass the mpfb2 path")
    return hits[0]


def downsample(image: Image.Image) -> Image.Image:
    """MPFB's 2048² JPEG as a 1024² greyscale image, rows in the source's order (not flipped)."""
    return image.convert("L").resize((SIZE, SIZE), Image.LANCZOS)


def main() -> None:
    src = find_mpfb2() / "textures"
    OUT.mkdir(parents=True, exist_ok=True)
    for name, mpfb in MASKS.items():
        downsample(Image.open(src / f"mpfb_{mpfb}.jpg")).save(OUT / f"{name}.png", optimize=True)
        print(f"{name}.png {(OUT / f'{name}.png').stat().st_size} bytes")


if __name__ == "__main__":
    main()
