"""TFLite -> ONNX with tf2onnx at a fixed opset, the standard-ops check, and fp16 weight storage."""

import os
from pathlib import Path

import numpy as np
import onnx
from onnx import helper, numpy_helper

# Initializers smaller than this stay float32: they are Clip bounds, Resize scales and the like,
# which some runtimes want as plain constants, and they weigh nothing.
FP16_MIN_ELEMENTS = 64


def convert_tflite(path: Path, opset: int) -> onnx.ModelProto:
    """tf2onnx's graph of a .tflite. The graph is named after the file's stem (tf2onnx's choice), so
    callers give the file the model's name."""
    # Imported here so that the rest of this module works without TensorFlow (tools/tests).
    import tf2onnx
    import tf2onnx.utils

    # tf2onnx numbers the names it makes from a process-wide counter; starting each model at the same
    # value makes a model's bytes independent of what was converted before it in the same process.
    tf2onnx.utils.INTERNAL_NAME = 1
    model, _ = tf2onnx.convert.from_tflite(str(path), opset=opset)
    return model


def nonstandard_ops(model: onnx.ModelProto) -> list[str]:
    """Nodes that are not standard ONNX operators at the model's opset (tf2onnx leaves TFL_* nodes
    where it cannot convert an op, and still exits 0)."""
    opset = next(o.version for o in model.opset_import if o.domain in ("", "ai.onnx"))
    bad = []
    for node in model.graph.node:
        if node.domain not in ("", "ai.onnx"):
            bad.append(f"{node.domain}.{node.op_type}")
            continue
        try:
            onnx.defs.get_schema(node.op_type, opset, "")
        except onnx.defs.SchemaError:
            bad.append(node.op_type)
    return sorted(set(bad))


def store_weights_fp16(model: onnx.ModelProto) -> tuple[onnx.ModelProto, int, list[str]]:
    """A copy that stores each float32 weight as float16 behind a Cast to float32, where that is exact.

    MediaPipe's TFLite files already hold their weights as float16 (DEQUANTIZE to float32 at load), so
    the round trip is exact for every weight and the graph computes the same float32 numbers as before;
    onnxruntime folds the Casts when it loads the session. A weight that would not survive the round
    trip stays float32, so nothing is ever rounded. Returns the model, how many weights moved and the
    names of those that stayed float32.
    """
    out = onnx.ModelProto()
    out.CopyFrom(model)
    graph = out.graph
    kept, casts, moved, stayed = [], [], 0, []
    names = {t.name for t in graph.initializer} | {n for node in graph.node for n in node.output}
    for tensor in graph.initializer:
        if tensor.data_type != onnx.TensorProto.FLOAT or int(np.prod(tensor.dims)) < FP16_MIN_ELEMENTS:
            kept.append(tensor)
            continue
        values = numpy_helper.to_array(tensor)
        half = values.astype(np.float16)
        if not np.array_equal(half.astype(np.float32), values):
            kept.append(tensor)
            stayed.append(tensor.name)
            continue
        stored = tensor.name + "__fp16"
        if stored in names:
            raise ValueError(f"name {stored} is taken")
        kept.append(numpy_helper.from_array(half, stored))
        casts.append(helper.make_node("Cast", [stored], [tensor.name], name=tensor.name + "__to_fp32", to=onnx.TensorProto.FLOAT))
        moved += 1
    del graph.initializer[:]
    graph.initializer.extend(kept)
    nodes = list(graph.node)
    del graph.node[:]
    graph.node.extend(casts + nodes)
    return out, moved, stayed


def serialize(model: onnx.ModelProto) -> bytes:
    """The model's bytes after onnx's full check (protobuf's serialization is deterministic for a
    message without maps, which ModelProto is)."""
    onnx.checker.check_model(model, full_check=True)
    return model.SerializeToString(deterministic=True)


def write_bytes(path: Path, data: bytes) -> None:
    """Write a file whole or not at all."""
    tmp = path.with_suffix(path.suffix + ".tmp")
    tmp.write_bytes(data)
    os.replace(tmp, path)
