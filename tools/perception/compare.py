"""Each ONNX file against its TFLite original, on the same inputs: TensorFlow's TFLite interpreter
(TF 2.15.1, its built-in CPU kernels and XNNPACK) against onnxruntime's CPU execution provider."""

from pathlib import Path

import numpy as np
import onnxruntime as ort
import tensorflow as tf

from . import images

# Outputs that are logits which the pipeline passes through a sigmoid: their agreement is also
# reported after it (pose_landmark's segmentation logits reach ±1,700, where float32 rounding of
# the last layers alone moves them by tenths while the mask does not change).
SIGMOID_OUTPUTS = {("pose_landmark_full", "Identity_2")}


class Pair:
    """A TFLite interpreter and an onnxruntime session of the same model."""

    def __init__(self, tflite: Path, onnx_bytes: bytes):
        self.interpreter = tf.lite.Interpreter(model_path=str(tflite), num_threads=1)
        self.interpreter.allocate_tensors()
        inputs = self.interpreter.get_input_details()
        if len(inputs) != 1:
            raise ValueError(f"{tflite}: {len(inputs)} inputs, the comparison handles one")
        self.input = inputs[0]
        options = ort.SessionOptions()
        options.intra_op_num_threads = 1
        self.session = ort.InferenceSession(onnx_bytes, options, providers=["CPUExecutionProvider"])
        self.output_names = [d["name"] for d in self.interpreter.get_output_details()]
        onnx_outputs = [o.name for o in self.session.get_outputs()]
        if onnx_outputs != self.output_names:
            raise ValueError(f"{tflite}: ONNX outputs {onnx_outputs}, TFLite outputs {self.output_names}")

    @property
    def input_shape(self) -> list[int]:
        """The model's input shape, [1,H,W,3] (NHWC)."""
        return [int(d) for d in self.input["shape"]]

    def run_tflite(self, x: np.ndarray) -> dict[str, np.ndarray]:
        """TFLite's outputs by name."""
        self.interpreter.set_tensor(self.input["index"], x)
        self.interpreter.invoke()
        return {d["name"]: self.interpreter.get_tensor(d["index"]).copy() for d in self.interpreter.get_output_details()}

    def run_onnx(self, x: np.ndarray) -> dict[str, np.ndarray]:
        """onnxruntime's outputs by name."""
        feed = {self.session.get_inputs()[0].name: x}
        return dict(zip(self.output_names, self.session.run(None, feed)))


def sigmoid(x: np.ndarray) -> np.ndarray:
    """The logistic function in float64 (as 0.5 + 0.5 tanh(x/2), which does not overflow)."""
    return 0.5 + 0.5 * np.tanh(0.5 * x.astype(np.float64))


def comparison_inputs(spec, shape: list[int]) -> dict[str, list[tuple[str, np.ndarray]]]:
    """{"images": [(label, x)], "random": [(label, x)]}, x [1,H,W,3] float32."""
    pixels = images.image_pixels(spec.images, (shape[1], shape[2]))
    return {
        "images": [(label, images.to_input(p, spec.input_range)) for label, p in pixels],
        "random": [(f"uniform{list(spec.input_range)} seed {s}", images.random_input(shape, spec.input_range, s))
                   for s in images.RANDOM_SEEDS],
    }


def compare(spec, pair: Pair) -> dict:
    """Per output, the max |ONNX − TFLite| over the rendered images and over the random inputs, and
    the largest |TFLite| value beside it."""
    inputs = comparison_inputs(spec, pair.input_shape)
    stats = {n: {"max_abs_diff": {}, "max_abs_tflite": 0.0} for n in pair.output_names}
    for group, items in inputs.items():
        for _, x in items:
            ref, got = pair.run_tflite(x), pair.run_onnx(x)
            for name in pair.output_names:
                r, g = ref[name], got[name]
                if r.shape != g.shape:
                    raise ValueError(f"{spec.name} {name}: ONNX shape {g.shape}, TFLite {r.shape}")
                s = stats[name]
                d = float(np.abs(r.astype(np.float64) - g).max())
                s["max_abs_diff"][group] = max(s["max_abs_diff"].get(group, 0.0), d)
                s["max_abs_tflite"] = max(s["max_abs_tflite"], float(np.abs(r).max()))
                if (spec.name, name) in SIGMOID_OUTPUTS:
                    ds = float(np.abs(sigmoid(r) - sigmoid(g)).max())
                    key = "max_abs_diff_after_sigmoid"
                    s.setdefault(key, {})[group] = max(s.get(key, {}).get(group, 0.0), ds)
    return {"inputs": {g: [label for label, _ in items] for g, items in inputs.items()}, "outputs": stats}
