"""Shared fixtures: the committed default model, loaded once (no rebuild needed), and the rule for
tests whose input lives outside the repository."""
import os
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO))

from tools.atlas_ref.io import load_model  # noqa: E402

MODEL_DIR = REPO / "public" / "models" / "default"
# Beside the repository, not in it: CI copies shared/ next to its fresh clone.
CMU_DIR = REPO.parent / "shared" / "data" / "cmu-mocap"


def require(present, reason):
    """Skips the calling test with ``reason`` when its input is missing, except under CI (``CI`` set
    non-empty, as ``.ci/run`` sets it), where a missing input fails the test with that reason instead:
    CI must not pass by not running a test. ``reason`` says how to provide the input."""
    if present:
        return
    if os.environ.get("CI"):
        pytest.fail(f"{reason} (CI is set: a missing input fails the test instead of skipping it)", pytrace=False)
    pytest.skip(reason)


@pytest.fixture(scope="session")
def model():
    return load_model(MODEL_DIR)
