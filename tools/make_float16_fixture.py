"""``tools/.venv/bin/python -m tools.make_float16_fixture``: tests/fixtures/float16/halves.f32.gz, numpy's
float16 -> float32 conversion of all 65,536 binary16 bit patterns (little-endian float32, in bit-pattern
order, gzip), the independent reference for the viewer's decoder (tests/node/float16.test.ts)."""
import gzip
from pathlib import Path

import numpy as np

OUT = Path(__file__).resolve().parents[1] / "tests" / "fixtures" / "float16" / "halves.f32.gz"


def halves_as_float32():
    """[65536] float32: numpy's value of each binary16 bit pattern 0x0000..0xffff."""
    return np.arange(65536, dtype=np.uint32).astype(np.uint16).view(np.float16).astype("<f4")


def main():
    OUT.parent.mkdir(parents=True, exist_ok=True)
    # mtime=0: the same bytes on every run.
    OUT.write_bytes(gzip.compress(halves_as_float32().tobytes(), compresslevel=9, mtime=0))
    print(f"wrote {OUT} ({OUT.stat().st_size} bytes)")


if __name__ == "__main__":
    main()
