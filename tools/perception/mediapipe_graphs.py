"""Prints a MediaPipe graph of the `mediapipe==0.10.14` wheel as text with its subgraphs expanded: where
the pre- and post-processing constants of `src/fit/perception/` (anchors, decoders, NMS, ROI scales,
crop sizes and ranges) are read from. The wheel ships its graphs only as `.binarypb` and expands the
subgraphs (`PoseDetectionCpu`, …) at run time; `ValidatedGraphConfig` does that expansion here.

    /tmp/venv-mp/bin/python tools/perception/mediapipe_graphs.py pose_landmark/pose_landmark_cpu.binarypb
    (also hand_landmark/hand_landmark_tracking_cpu.binarypb, face_landmark/face_landmark_front_cpu.binarypb)

Runs in the mediapipe venv of mediapipe_reference.py.
"""

import importlib
import os
import sys

import mediapipe as mp
from google.protobuf import text_format
from mediapipe.framework import calculator_pb2
from mediapipe.python._framework_bindings import validated_graph_config

ROOT = os.path.dirname(mp.__file__)


def import_option_protos():
    """Imports every *_pb2 module of the wheel so that text_format can print each calculator's options."""
    for base in ("calculators", "modules", "framework", "tasks", "util"):
        for folder, _, files in os.walk(os.path.join(ROOT, base)):
            for f in files:
                if f.endswith("_pb2.py"):
                    rel = os.path.relpath(os.path.join(folder, f[:-3]), os.path.dirname(ROOT))
                    try:
                        importlib.import_module(rel.replace(os.sep, "."))
                    except Exception:  # a proto that needs what this wheel lacks: its options print as bytes
                        pass


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    import_option_protos()
    graph = validated_graph_config.ValidatedGraphConfig()
    graph.initialize(binary_graph_path=os.path.join(ROOT, "modules", sys.argv[1]))
    config = calculator_pb2.CalculatorGraphConfig()
    config.ParseFromString(graph.binary_config)
    print(text_format.MessageToString(config))


if __name__ == "__main__":
    main()
