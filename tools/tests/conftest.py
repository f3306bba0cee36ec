"""Shared fixtures: the committed default model, loaded once (no rebuild needed)."""
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO))

from tools.atlas_ref.io import load_model  # noqa: E402

MODEL_DIR = REPO / "public" / "models" / "default"


@pytest.fixture(scope="session")
def model():
    return load_model(MODEL_DIR)
