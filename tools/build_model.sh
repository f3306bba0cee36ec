#!/usr/bin/env bash
# Rebuild the embedded default model (public/models/default/) from the pinned anny wheel, then its
# learned parts (pose correctives, pose prior, hand pose space, joint limits; from ../shared/data/cmu-mocap),
# its evaluation, pictures and golden fixtures. Deterministic: fixed seeds throughout.
# Usage: tools/build_model.sh [--bodies N] [--test-bodies N]   (defaults: 2000 and 200)
set -euo pipefail
cd "$(dirname "$0")/.."
if [ ! -x tools/.venv/bin/python ]; then
  python3 -m venv tools/.venv
fi
tools/.venv/bin/pip install -q -r tools/requirements.txt
tools/.venv/bin/python -m tools.atlas_build "$@"
tools/.venv/bin/python -m tools.atlas_learn
tools/.venv/bin/python -m tools.evaluate
tools/.venv/bin/python -m tools.make_fixtures
tools/.venv/bin/python -m pytest -q tools/tests
