"""Copies MakeHuman/MPFB's CC0 skin region masks from the anny wheel into public/assets/skin/,
downsampled to 1024², for the viewer's skin material (src/scene/skinMaterial.ts).

    tools/.venv/bin/python tools/build_skin_masks.py [path/to/anny/data/mpfb2]

Without an argument it uses the wheel unpacked by the model build (tools/.cache/).
"""
import pathlib
import sys

from PIL import Image

MASKS = ["lips", "fingernails", "toenails", "aureolae", "eyelids", "ears", "face"]
ROOT = pathlib.Path(__file__).resolve().parent.parent
OUT = ROOT / "public" / "assets" / "skin"


def find_mpfb2() -> pathlib.Path:
    if len(sys.argv) > 1:
        return pathlib.Path(sys.argv[1])
    hits = sorted((ROOT / "tools" / ".cache").glob("**/anny/data/mpfb2"))
    if not hits:
        sys.exit("anny wheel not unpacked under tools/.cache: run the model build first or pass the mpfb2 path")
    return hits[0]


def main() -> None:
    src = find_mpfb2() / "textures"
    OUT.mkdir(parents=True, exist_ok=True)
    for name in MASKS:
        image = Image.open(src / f"mpfb_{name}.jpg").convert("L").resize((1024, 1024), Image.LANCZOS)
        image.save(OUT / f"{name}.png", optimize=True)
        print(f"{name}.png {(OUT / f'{name}.png').stat().st_size} bytes")


if __name__ == "__main__":
    main()
