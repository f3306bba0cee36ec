"""ONNX graphs (opset 17, built with onnx.helper) of the correctives' MLP stage and the pose prior.

- ``pose_correctives.onnx``: ``poseFeatures`` [N,J,6] (the rig's R_6d(θ) − R_6d(0)) → ``h`` [N,G,C], every
  group's MLP output; the sparse stage (``poseCorrectives.P``) then adds φ(A_j) ⊙ (P_j h_g). Groups are
  padded to the largest neighbour count with zero weights, so the graph is one batched MatMul per layer.
- ``pose_prior_encoder.onnx``: ``features`` [N,6B] → ``mean`` [N,32], ``logVariance`` [N,32].
- ``pose_prior_decoder.onnx``: ``latent`` [N,32] → ``features`` [N,6B] and ``rotations`` [N,B,3,3] (the
  Gram-Schmidt rotation matrices of the decoded 6D, columns x, y, z).
"""
import numpy as np
import onnx
from onnx import TensorProto, helper, numpy_helper

from .prior import SLOPE

OPSET = 17


def _model(nodes, inputs, outputs, inits, name):
    graph = helper.make_graph(nodes, name, inputs, outputs,
                              [numpy_helper.from_array(np.ascontiguousarray(v), k) for k, v in inits.items()])
    model = helper.make_model(graph, opset_imports=[helper.make_opsetid("", OPSET)],
                              producer_name="tools.atlas_learn")
    model.ir_version = 8
    onnx.checker.check_model(model)
    return model


def corrective_mlp(tensors, joints):
    """The MLP stage from the exported ``poseCorrectives.*`` tensors (wasm layout)."""
    start = tensors["poseCorrectives.groupJointStart"].astype(np.int64)
    gj = tensors["poseCorrectives.groupJoints"].astype(np.int64)
    b1, w2, b2 = tensors["poseCorrectives.b1"], tensors["poseCorrectives.w2"], tensors["poseCorrectives.b2"]
    groups, hidden = b1.shape
    out = w2.shape[1]
    n_max = int(np.diff(start).max())
    idx = np.zeros((groups, n_max), np.int64)
    w1p = np.zeros((groups, 6 * n_max, hidden), np.float32)
    w1 = tensors["poseCorrectives.w1"]
    for g in range(groups):
        n = start[g + 1] - start[g]
        idx[g, :n] = gj[start[g]:start[g + 1]]
        block = w1[hidden * 6 * start[g]: hidden * 6 * start[g + 1]].reshape(hidden, 6 * n)
        w1p[g, : 6 * n] = block.T
    inits = {"index": idx, "shape": np.array([0, groups, 6 * n_max], np.int64), "w1": w1p,
             "b1": b1[:, None, :].astype(np.float32), "w2": np.ascontiguousarray(np.swapaxes(w2, 1, 2)).astype(np.float32),
             "b2": b2[:, None, :].astype(np.float32)}
    nodes = [
        helper.make_node("Gather", ["poseFeatures", "index"], ["gathered"], axis=1),
        helper.make_node("Reshape", ["gathered", "shape"], ["x"]),
        helper.make_node("Transpose", ["x"], ["xg"], perm=[1, 0, 2]),
        helper.make_node("MatMul", ["xg", "w1"], ["z1"]),
        helper.make_node("Add", ["z1", "b1"], ["z1b"]),
        helper.make_node("Relu", ["z1b"], ["a1"]),
        helper.make_node("MatMul", ["a1", "w2"], ["z2"]),
        helper.make_node("Add", ["z2", "b2"], ["hg"]),
        helper.make_node("Transpose", ["hg"], ["h"], perm=[1, 0, 2]),
    ]
    inputs = [helper.make_tensor_value_info("poseFeatures", TensorProto.FLOAT, ["N", joints, 6])]
    outputs = [helper.make_tensor_value_info("h", TensorProto.FLOAT, ["N", groups, out])]
    return _model(nodes, inputs, outputs, inits, "pose_correctives_mlp")


def _dense(nodes, inits, name, x, p, act):
    inits[name + ".W"] = p[name + ".W"].T.astype(np.float32)
    inits[name + ".b"] = p[name + ".b"].astype(np.float32)
    nodes.append(helper.make_node("MatMul", [x, name + ".W"], [name + ".mm"]))
    nodes.append(helper.make_node("Add", [name + ".mm", name + ".b"], [name + ".z" if act else name]))
    if act:
        nodes.append(helper.make_node("LeakyRelu", [name + ".z"], [name], alpha=SLOPE))
    return name


def prior_encoder(p, inputs):
    nodes, inits = [], {}
    h = _dense(nodes, inits, "e1", "features", p, True)
    h = _dense(nodes, inits, "e2", h, p, True)
    _dense(nodes, inits, "emu", h, p, False)
    _dense(nodes, inits, "elv", h, p, False)
    nodes += [helper.make_node("Identity", ["emu"], ["mean"]), helper.make_node("Identity", ["elv"], ["logVariance"])]
    latent = p["emu.W"].shape[0]
    return _model(nodes, [helper.make_tensor_value_info("features", TensorProto.FLOAT, ["N", inputs])],
                  [helper.make_tensor_value_info("mean", TensorProto.FLOAT, ["N", latent]),
                   helper.make_tensor_value_info("logVariance", TensorProto.FLOAT, ["N", latent])], inits, "pose_prior_encoder")


def prior_decoder(p, joints):
    nodes, inits = [], {}
    latent = p["d1.W"].shape[1]
    h = _dense(nodes, inits, "d1", "latent", p, True)
    h = _dense(nodes, inits, "d2", h, p, True)
    _dense(nodes, inits, "d3", h, p, False)
    inits.update({"shape6": np.array([0, joints, 6], np.int64), "identity6": np.array([1, 0, 0, 0, 1, 0], np.float32),
                  "first": np.array([0, 1, 2], np.int64), "second": np.array([3, 4, 5], np.int64),
                  "yzx": np.array([1, 2, 0], np.int64), "zxy": np.array([2, 0, 1], np.int64)})
    g = lambda op, ins, outs, **kw: nodes.append(helper.make_node(op, ins, outs, **kw))  # noqa: E731
    g("Identity", ["d3"], ["features"])
    g("Reshape", ["d3", "shape6"], ["f6"])
    g("Add", ["f6", "identity6"], ["r6"])
    g("Gather", ["r6", "first"], ["a"], axis=2)
    g("Gather", ["r6", "second"], ["b"], axis=2)
    g("Mul", ["a", "a"], ["aa"])
    g("ReduceSum", ["aa", "axis2"], ["aas"], keepdims=1)
    inits["axis2"] = np.array([2], np.int64)
    g("Sqrt", ["aas"], ["an"])
    g("Div", ["a", "an"], ["x"])
    g("Mul", ["x", "b"], ["xb"])
    g("ReduceSum", ["xb", "axis2"], ["xbs"], keepdims=1)
    g("Mul", ["xbs", "x"], ["proj"])
    g("Sub", ["b", "proj"], ["yu"])
    g("Mul", ["yu", "yu"], ["yy"])
    g("ReduceSum", ["yy", "axis2"], ["yys"], keepdims=1)
    g("Sqrt", ["yys"], ["yn"])
    g("Div", ["yu", "yn"], ["y"])
    g("Gather", ["x", "yzx"], ["x1"], axis=2)
    g("Gather", ["y", "zxy"], ["y1"], axis=2)
    g("Gather", ["x", "zxy"], ["x2"], axis=2)
    g("Gather", ["y", "yzx"], ["y2"], axis=2)
    g("Mul", ["x1", "y1"], ["c1"])
    g("Mul", ["x2", "y2"], ["c2"])
    g("Sub", ["c1", "c2"], ["z"])
    inits["last"] = np.array([3], np.int64)
    for v in ("x", "y", "z"):
        g("Unsqueeze", [v, "last"], [v + "c"])
    g("Concat", ["xc", "yc", "zc"], ["rotations"], axis=3)
    return _model(nodes, [helper.make_tensor_value_info("latent", TensorProto.FLOAT, ["N", latent])],
                  [helper.make_tensor_value_info("features", TensorProto.FLOAT, ["N", 6 * joints]),
                   helper.make_tensor_value_info("rotations", TensorProto.FLOAT, ["N", joints, 3, 3])],
                  inits, "pose_prior_decoder")


def run(model, feeds):
    """Outputs of ``model`` under onnxruntime (CPU), by name."""
    import onnxruntime as ort

    options = ort.SessionOptions()
    options.intra_op_num_threads = 1
    session = ort.InferenceSession(model.SerializeToString(), options, providers=["CPUExecutionProvider"])
    names = [o.name for o in session.get_outputs()]
    return dict(zip(names, session.run(names, {k: np.asarray(v, np.float32) for k, v in feeds.items()})))
