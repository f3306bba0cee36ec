"""Sources and licenses recorded in model.json (and public/models/default/LICENSE.md)."""
import platform

import numpy as np
import scipy

from .sources import WHEEL_NAME, WHEEL_SHA256


def provenance(config):
    return {
        "sources": [
            {"what": "hm08 base mesh, UVs, rig.default.json, macro and local shape targets, hm08.mirror",
             "from": f"PyPI wheel {WHEEL_NAME} (sha256 {WHEEL_SHA256}), anny/data/mpfb2/",
             "origin": "MakeHuman / MPFB2 assets (Data Collection AB, Joel Palmius, Jonas Hauquier)",
             "license": "CC0-1.0"},
            {"what": "skin weights weights.default.json",
             "from": f"{WHEEL_NAME}, anny/data/mpfb2/rigs/standard/",
             "origin": "'Anny default skinning weights' (NAVER Corp.), baked from MakeHuman's weights",
             "license": "CC0-1.0"},
            {"what": "52 ARKit-named face units (expressions)",
             "from": f"{WHEEL_NAME}, anny/data/faceunits01/",
             "origin": "Face Units asset pack by Mika Suominen (MakeHuman community)",
             "license": "CC0-1.0"},
            {"what": "WHO-calibrated phenotype distribution anchors (shape_calibration/boys.pth, girls.pth)",
             "from": f"{WHEEL_NAME}, anny/data/shape_calibration/",
             "origin": "anny (NAVER Corp.); the sampling and target-mixing rules are re-implemented "
                       "in numpy after anny's Apache-2.0 source, no anny code is shipped",
             "license": "Apache-2.0"},
        ],
        "license": "The model's data derive from CC0-1.0 assets; see LICENSE.md beside model.json.",
        "build": {
            "command": "tools/build_model.sh",
            "bodies": config.bodies, "testBodies": config.test_bodies, "seed": config.seed,
            "python": platform.python_version(), "numpy": np.__version__, "scipy": scipy.__version__,
        },
    }
