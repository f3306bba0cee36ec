"""Writes the photo-loading fixtures of ``tests/fixtures/photo/`` with Pillow, an EXIF writer independent
of ``src/fit/photo/exif.ts`` that reads them back:

    tools/.venv/bin/python -m tools.perception.photo_fixtures

and ``tests/fixtures/fit/no-person.png``. Each image of ``photo/`` is 64×48 pixels: the left half red, the right half blue, so that a reader can tell which
way an orientation turned it. ``expected.json`` lists, per file, the format, the EXIF tags written
(Orientation 0x0112, FocalLengthIn35mmFilm 0xA405 in the Exif IFD) and the size after orientation.
The pixels are synthetic (CC0, made here).
"""
import json
from pathlib import Path

from PIL import Image

OUT = Path(__file__).resolve().parents[2] / "tests" / "fixtures" / "photo"
FIT_OUT = OUT.parent / "fit"
WIDTH, HEIGHT = 64, 48


def picture():
    """The 64×48 test picture: red left half, blue right half."""
    image = Image.new("RGB", (WIDTH, HEIGHT), (0, 0, 255))
    image.paste((255, 0, 0), (0, 0, WIDTH // 2, HEIGHT))
    return image


def exif(orientation=None, focal35=None, big_endian=False):
    """An ``Image.Exif`` with the given Orientation and FocalLengthIn35mmFilm (``None``: not written)."""
    tags = Image.Exif()
    if big_endian:
        tags._loaded = True
        tags.endian = ">"
    if orientation is not None:
        tags[0x0112] = orientation
    if focal35 is not None:
        tags.get_ifd(0x8769)[0xA405] = focal35
    return tags


CASES = [
    ("plain.jpg", "JPEG", None, None, False),
    ("rotated-6-focal-28.jpg", "JPEG", 6, 28, False),
    ("rotated-3-focal-50-motorola.jpg", "JPEG", 3, 50, True),
    ("mirrored-5.jpg", "JPEG", 5, None, False),
    ("focal-35.png", "PNG", None, 35, False),
    ("rotated-8.webp", "WEBP", 8, None, False),
    ("plain.png", "PNG", None, None, False),
    ("mirrored-2.png", "PNG", 2, None, False),
    ("transverse-7.webp", "WEBP", 7, 24, False),
]


def no_person():
    """A 320×240 picture with no one in it (a grey gradient and three boxes): the fitter must say so."""
    image = Image.linear_gradient("L").resize((320, 240)).convert("RGB")
    for i, colour in enumerate([(180, 120, 90), (90, 140, 180), (200, 200, 160)]):
        image.paste(colour, (30 + 95 * i, 60 + 20 * i, 100 + 95 * i, 180))
    return image


def main():
    FIT_OUT.mkdir(parents=True, exist_ok=True)
    no_person().save(FIT_OUT / "no-person.png", "PNG")
    (FIT_OUT / "SOURCE.md").write_text(
        "# Fit fixtures\n\n`no-person.png`: a grey gradient with three boxes and no person, written by\n"
        "`tools/.venv/bin/python -m tools.perception.photo_fixtures` (Pillow). Made here; CC0.\n")
    OUT.mkdir(parents=True, exist_ok=True)
    expected = {}
    for name, fmt, orientation, focal, big in CASES:
        tags = exif(orientation, focal, big)
        options = {"exif": tags.tobytes()} if (orientation or focal) else {}
        if fmt == "JPEG":
            options["quality"] = 95
        if fmt == "WEBP":
            options["lossless"] = True
        picture().save(OUT / name, fmt, **options)
        turned = orientation in (5, 6, 7, 8)
        expected[name] = {
            "format": fmt.lower().replace("jpeg", "jpeg"),
            "orientation": orientation,
            "focalLength35mm": focal,
            "width": HEIGHT if turned else WIDTH,
            "height": WIDTH if turned else HEIGHT,
        }
    (OUT / "expected.json").write_text(json.dumps(expected, indent=2) + "\n")
    (OUT / "SOURCE.md").write_text(
        "# Photo-loading fixtures\n\nSynthetic 64×48 pictures (left half red, right half blue) with EXIF tags, written by\n"
        "`tools/.venv/bin/python -m tools.perception.photo_fixtures` (Pillow). Made here; CC0.\n"
        "`expected.json` lists the tags written and the size after the orientation is applied.\n")


if __name__ == "__main__":
    main()
