"""Rewrites of a .tflite that tf2onnx needs before it can convert MediaPipe's models.

- densify: pose_detection keeps 38 weights sparse (fp16, CSR) behind DENSIFY ops; tf2onnx segfaults on
  them. Each sparse constant + DENSIFY becomes the dense constant, decoded by TFLite's own interpreter.
- transpose_conv: selfie_segmentation's MediaPipe custom op Convolution2DTransposeBias becomes the builtin
  TRANSPOSE_CONV with its bias input (the same computation; MediaPipe's kernel is TFLite's transpose
  convolution plus a bias add). Its custom_options are a raw TfLiteTransposeConvParams
  {int32 padding (1 SAME, 2 VALID), int32 stride_w, int32 stride_h}.
"""

import struct
from pathlib import Path

import numpy as np
import tensorflow as tf
from tensorflow.lite.python import schema_py_generated as schema
from tensorflow.lite.tools import flatbuffer_utils

TRANSPOSE_BIAS = b"Convolution2DTransposeBias"


def _opcode(model, op) -> int:
    code = model.operatorCodes[op.opcodeIndex]
    return max(code.builtinCode, code.deprecatedBuiltinCode)


def densify(src: Path, dst: Path) -> int:
    """Write `src` without DENSIFY ops to `dst`; returns how many were replaced."""
    interpreter = tf.lite.Interpreter(model_path=str(src), experimental_preserve_all_tensors=True)
    interpreter.allocate_tensors()
    for detail in interpreter.get_input_details():
        interpreter.set_tensor(detail["index"], np.zeros(detail["shape"], detail["dtype"]))
    # DENSIFY depends on constants only, so any input gives the dense weights.
    interpreter.invoke()
    model = flatbuffer_utils.read_model(str(src))
    graph = model.subgraphs[0]
    kept, replaced = [], 0
    for op in graph.operators:
        if _opcode(model, op) != schema.BuiltinOperator.DENSIFY:
            kept.append(op)
            continue
        sparse, out = graph.tensors[op.inputs[0]], graph.tensors[op.outputs[0]]
        dense = interpreter.get_tensor(op.outputs[0])
        if list(dense.shape) != list(out.shape):
            raise ValueError(f"DENSIFY output {out.name}: decoded {dense.shape}, declared {list(out.shape)}")
        buffer = schema.BufferT()
        buffer.data = np.frombuffer(dense.tobytes(), np.uint8)
        model.buffers.append(buffer)
        out.buffer = len(model.buffers) - 1
        sparse.sparsity = None
        model.buffers[sparse.buffer].data = None
        replaced += 1
    graph.operators = kept
    flatbuffer_utils.write_model(model, str(dst))
    return replaced


def fix_transpose_conv(src: Path, dst: Path) -> int:
    """Write `src` with Convolution2DTransposeBias as TRANSPOSE_CONV to `dst`; returns how many."""
    model = flatbuffer_utils.read_model(str(src))
    graph = model.subgraphs[0]
    code = schema.OperatorCodeT()
    code.builtinCode = code.deprecatedBuiltinCode = schema.BuiltinOperator.TRANSPOSE_CONV
    # Version 3 is the one that takes the optional bias input.
    code.version = 3
    model.operatorCodes.append(code)
    index = len(model.operatorCodes) - 1
    replaced = 0
    for op in graph.operators:
        if model.operatorCodes[op.opcodeIndex].customCode != TRANSPOSE_BIAS:
            continue
        padding, stride_w, stride_h = struct.unpack("<3i", bytes(op.customOptions))
        if padding not in (1, 2):
            raise ValueError(f"{TRANSPOSE_BIAS.decode()}: unknown padding {padding}")
        x, w, b = (int(i) for i in op.inputs)
        y = int(op.outputs[0])
        shape = np.array(graph.tensors[y].shape, np.int32)
        buffer = schema.BufferT()
        buffer.data = np.frombuffer(shape.tobytes(), np.uint8)
        model.buffers.append(buffer)
        shape_tensor = schema.TensorT()
        shape_tensor.shape = np.array([4], np.int32)
        shape_tensor.type = schema.TensorType.INT32
        shape_tensor.buffer = len(model.buffers) - 1
        shape_tensor.name = (graph.tensors[y].name or b"") + b"/output_shape"
        graph.tensors.append(shape_tensor)
        # The custom op's inputs are (input, kernel OHWI, bias); the builtin's (output_shape, kernel, input, bias).
        op.opcodeIndex = index
        op.inputs = np.array([len(graph.tensors) - 1, w, x, b], np.int32)
        options = schema.TransposeConvOptionsT()
        options.padding = schema.Padding.SAME if padding == 1 else schema.Padding.VALID
        options.strideW, options.strideH = stride_w, stride_h
        op.builtinOptionsType = schema.BuiltinOptions.TransposeConvOptions
        op.builtinOptions = options
        op.customOptions = None
        op.customOptionsFormat = 0
        replaced += 1
    flatbuffer_utils.write_model(model, str(dst))
    return replaced


FIXES = {"densify": densify, "transpose_conv": fix_transpose_conv}
