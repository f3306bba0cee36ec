"""The base build of the default model (``python -m tools.atlas_build``; stages in tools/README.md).

BLAS runs on one thread when this package is imported before numpy (as ``python -m tools.atlas_build``
does): the float64 sums of a multi-threaded BLAS round differently with the thread count, and the
stored float32 values then differ in their last bits between machines (measured on a 300 + 50 body
build: 1 vs 2 threads, up to 6e-8 m in 218 template coordinates). One thread makes the files byte for
byte the same everywhere (build time: tools/README.md).
"""
import os
import sys

if "numpy" not in sys.modules:
    for _variable in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ[_variable] = "1"
