"""The perception conversion's pure parts (tools/perception), without TensorFlow: the packed-assets
reader, the tarball check, the canonical graph order, the fp16 weight storage and the op check."""
import hashlib
import base64

import numpy as np
import onnx
import onnxruntime as ort
import pytest
from onnx import TensorProto, helper, numpy_helper

from tools.perception.canonical import canonicalize
from tools.perception.fetch import check_integrity, tarball_name
from tools.perception.onnx_export import nonstandard_ops, serialize, store_weights_fp16
from tools.perception.packed_assets import packed_file_table, read_packed_file

LOADER = 'var x=1;loadPackage({"files": [{"filename": "/a/one.tflite", "start": 0, "end": 3}, ' \
         '{"filename": "/b/two.txt", "start": 3, "end": 5}], "remote_package_size": 5});var y;'


def test_packed_assets_are_read_by_the_loaders_table():
    assert [e["filename"] for e in packed_file_table(LOADER)] == ["/a/one.tflite", "/b/two.txt"]
    assert read_packed_file(LOADER, b"abcde", "/a/one.tflite") == b"abc"
    assert read_packed_file(LOADER, b"abcde", "/b/two.txt") == b"de"


def test_packed_assets_refuse_a_bad_loader_or_data():
    with pytest.raises(ValueError, match="expected one loadPackage"):
        packed_file_table("var x;")
    with pytest.raises(ValueError, match="expected one loadPackage"):
        packed_file_table(LOADER + LOADER)
    with pytest.raises(ValueError, match="bad offsets"):
        packed_file_table('loadPackage({"files": [{"filename": "/a", "start": 4, "end": 3}]});')
    with pytest.raises(ValueError, match="the .data has 4 bytes"):
        read_packed_file(LOADER, b"abcd", "/a/one.tflite")
    with pytest.raises(KeyError, match="/c is not in the packed assets"):
        read_packed_file(LOADER, b"abcde", "/c")


def test_tarballs_are_named_as_npm_pack_names_them_and_checked(tmp_path):
    assert tarball_name("@mediapipe/pose@0.5.1675469404") == "mediapipe-pose-0.5.1675469404.tgz"
    f = tmp_path / "x.tgz"
    f.write_bytes(b"payload")
    good = "sha512-" + base64.b64encode(hashlib.sha512(b"payload").digest()).decode()
    check_integrity(f, good)
    with pytest.raises(RuntimeError, match="the pinned value is sha512-AAAA"):
        check_integrity(f, "sha512-AAAA")


def _graph(order, numbers, weight):
    """y = relu(x·w) + relu(x·w) (twins) + x, its nodes in `order` and tf2onnx-style numbered names."""
    a, b = numbers
    nodes = {
        "mul": helper.make_node("Mul", ["x", f"w__{a}"], [f"m__{a}"], name=f"Mul__{a}"),
        "r1": helper.make_node("Relu", [f"m__{a}"], [f"r__{a}"], name=f"Relu__{a}"),
        "r2": helper.make_node("Relu", [f"m__{a}"], [f"r__{b}"], name=f"Relu__{b}"),
        "add": helper.make_node("Add", [f"r__{a}", f"r__{b}"], [f"s__{b}"], name=f"Add__{b}"),
        "out": helper.make_node("Add", [f"s__{b}", "x"], ["y"], name="out"),
    }
    graph = helper.make_graph(
        [nodes[k] for k in order], "g",
        [helper.make_tensor_value_info("x", TensorProto.FLOAT, [1, 64])],
        [helper.make_tensor_value_info("y", TensorProto.FLOAT, [1, 64])],
        [numpy_helper.from_array(weight, f"w__{a}")],
    )
    return helper.make_model(graph, opset_imports=[helper.make_opsetid("", 17)])


def _run(model, x):
    session = ort.InferenceSession(model.SerializeToString(), providers=["CPUExecutionProvider"])
    return session.run(None, {"x": x})[0]


def test_canonical_form_is_independent_of_node_order_and_numbering_and_keeps_the_outputs():
    w = np.linspace(-1, 1, 64, dtype=np.float32).reshape(1, 64)
    first = _graph(["mul", "r1", "r2", "add", "out"], (7, 9), w)
    second = _graph(["mul", "r2", "r1", "add", "out"], (412, 3), w)
    a, b = canonicalize(first), canonicalize(second)
    assert serialize(a) == serialize(b)
    assert [n.op_type for n in a.graph.node] == ["Mul", "Relu", "Add", "Add"], "the twin Relu is merged"
    x = np.random.default_rng(0).standard_normal((1, 64)).astype(np.float32)
    np.testing.assert_array_equal(_run(a, x), _run(first, x))


def test_fp16_storage_is_exact_and_leaves_other_weights_float32():
    exact = np.linspace(-2, 2, 64, dtype=np.float16).astype(np.float32).reshape(1, 64)
    model = _graph(["mul", "r1", "r2", "add", "out"], (1, 2), exact)
    half, moved, stayed = store_weights_fp16(model)
    assert (moved, stayed) == (1, [])
    assert {t.data_type for t in half.graph.initializer} == {TensorProto.FLOAT16}
    x = np.random.default_rng(1).standard_normal((1, 64)).astype(np.float32)
    np.testing.assert_array_equal(_run(half, x), _run(model, x))
    inexact = exact.copy()
    inexact[0, 5] += 1e-4
    mixed, moved, stayed = store_weights_fp16(_graph(["mul", "r1", "r2", "add", "out"], (1, 2), inexact))
    assert (moved, stayed) == (0, ["w__1"])
    np.testing.assert_array_equal(numpy_helper.to_array(mixed.graph.initializer[0]), inexact)


def test_ops_left_by_tf2onnx_are_found():
    model = _graph(["mul", "r1", "r2", "add", "out"], (1, 2), np.ones((1, 64), np.float32))
    assert nonstandard_ops(model) == []
    model.graph.node.append(helper.make_node("TFL_TransformLandmarks", ["y"], ["z"], domain="ai.onnx.converters.tensorflow"))
    model.graph.node.append(helper.make_node("NotAnOp", ["y"], ["z2"]))
    assert nonstandard_ops(model) == ["NotAnOp", "ai.onnx.converters.tensorflow.TFL_TransformLandmarks"]
    assert isinstance(onnx.defs.get_schema("Relu", 17, ""), onnx.defs.OpSchema)


def test_canonical_form_drops_nodes_that_change_nothing():
    w = np.linspace(-1, 1, 64, dtype=np.float32).reshape(1, 64)
    plain = _graph(["mul", "r1", "r2", "add", "out"], (1, 2), w)
    padded = _graph(["mul", "r1", "r2", "add", "out"], (1, 2), w)
    # An identity Reshape and an identity Transpose between Mul and the Relus.
    g = padded.graph
    g.initializer.append(numpy_helper.from_array(np.array([1, 64], np.int64), "shape__5"))
    g.node.insert(1, helper.make_node("Reshape", ["m__1", "shape__5"], ["m__1_r"], name="Reshape__5"))
    g.node.insert(2, helper.make_node("Transpose", ["m__1_r"], ["m__1_t"], name="Transpose__6", perm=[0, 1]))
    for n in g.node[3:5]:
        n.input[0] = "m__1_t"
    assert len(padded.graph.node) == 7
    assert serialize(canonicalize(padded)) == serialize(canonicalize(plain))
