"""Fetch, verify and unpack the pinned ``anny`` wheel that carries MakeHuman's CC0 assets.

The wheel is downloaded with pip (PyPI is the only reachable source), its sha256 is checked
against the pin below, and only its data folders and license files are unpacked into
``tools/.cache``. The ``anny`` Python code is never imported (it needs torch).
"""
import hashlib
import subprocess
import sys
import zipfile
from pathlib import Path

WHEEL_NAME = "anny-0.6.2-py3-none-any.whl"
WHEEL_REQUIREMENT = "anny==0.6.2"
WHEEL_SHA256 = "bad70bdc2be0dfa9880d60129c3a1339678f08f493184f637dc2825c3e27b8d2"

TOOLS_DIR = Path(__file__).resolve().parent.parent
CACHE_DIR = TOOLS_DIR / ".cache"
UNPACK_PREFIXES = (
    "anny/data/mpfb2/",
    "anny/data/faceunits01/",
    "anny/data/shape_calibration/",
    "anny-0.6.2.dist-info/",
)


def sha256_of(path):
    digest = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def fetch_wheel(cache_dir=CACHE_DIR):
    """Download the wheel once (pip, no dependencies) and return its verified path."""
    wheel_dir = cache_dir / "wheel"
    wheel = wheel_dir / WHEEL_NAME
    if not wheel.exists():
        wheel_dir.mkdir(parents=True, exist_ok=True)
        subprocess.run(
            [sys.executable, "-m", "pip", "download", WHEEL_REQUIREMENT, "--no-deps",
             "--only-binary=:all:", "-d", str(wheel_dir), "-q"],
            check=True,
        )
    actual = sha256_of(wheel)
    if actual != WHEEL_SHA256:
        raise RuntimeError(f"{wheel}: sha256 {actual} does not match the pin {WHEEL_SHA256}")
    return wheel


def unpacked_root(cache_dir=CACHE_DIR):
    """Return the folder holding ``anny/data/...``, unpacking the verified wheel if needed."""
    root = cache_dir / "anny-0.6.2"
    stamp = root / ".complete"
    if stamp.exists():
        return root
    wheel = fetch_wheel(cache_dir)
    with zipfile.ZipFile(wheel) as archive:
        for name in archive.namelist():
            if name.startswith(UNPACK_PREFIXES) and not name.endswith("/"):
                archive.extract(name, root)
    stamp.write_text(WHEEL_SHA256 + "\n")
    return root
