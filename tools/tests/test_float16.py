"""Float16 storage: the writer's safetensors round trip, the reference reader's promotion, the fixture of
the viewer's decoder, and the precision measure on a synthetic basis."""
import gzip
import json

import numpy as np

from tools.atlas_build.writer import _CODES, HALF_TENSORS, save_safetensors
from tools.atlas_check import precision as pr
from tools.atlas_learn import output
from tools.atlas_ref.io import load_model
from tools.make_float16_fixture import OUT, halves_as_float32


def test_writer_round_trips_float16_and_the_reader_promotes_it_exactly(tmp_path):
    rng = np.random.default_rng(0)
    basis = (rng.standard_normal((4, 10, 3)) * 0.01).astype(np.float32).astype(np.float16)
    ints = np.arange(5, dtype=np.uint32)
    save_safetensors({"shape.basis": basis, "idx": ints}, tmp_path / "bases.safetensors", {"version": "2"})
    data = (tmp_path / "bases.safetensors").read_bytes()
    header = json.loads(data[8: 8 + int.from_bytes(data[:8], "little")])
    assert header["shape.basis"]["dtype"] == "F16"
    meta = {"tensors": {"shape.basis": {"file": "bases.safetensors", "dtype": "F16", "shape": [4, 10, 3]},
                        "idx": {"file": "bases.safetensors", "dtype": "U32", "shape": [5]}}}
    (tmp_path / "model.json").write_text(json.dumps(meta))
    m = load_model(tmp_path)
    assert m.t["shape.basis"].dtype == np.float64
    assert np.array_equal(m.t["shape.basis"], basis.astype(np.float64))
    assert np.array_equal(m.t["idx"], ints)
    assert _CODES[np.dtype("float16")] == "F16" and output.CODES[np.dtype("float16")] == "F16"
    assert set(HALF_TENSORS) == {"shape.basis", "expression.basis"} and output.HALF_TENSORS == ("poseCorrectives.P",)


def test_float16_fixture_is_numpys_conversion():
    values = np.frombuffer(gzip.decompress(OUT.read_bytes()), dtype="<f4")
    want = halves_as_float32()
    assert len(values) == 65536
    same = (values == want) | (np.isnan(values) & np.isnan(want))
    assert same.all()
    # It holds every class the decoder must get right.
    assert np.signbit(values[0x8000]) and values[0x8000] == 0 and values[0x0001] == 2.0 ** -24
    assert np.isinf(values[0x7C00]) and np.isnan(values[0x7E00])


def test_basis_error_is_the_largest_vertex_distance_of_the_rounding():
    # One component, one vertex: the error of β·half(b) − β·b is |β|·|half(b) − b|.
    b = np.array([[[1.0 + 2.0 ** -12, 0.0, 0.0]]], dtype=np.float32)
    err = pr.basis_error_mm(b, np.array([[2.0], [-0.5]]))
    assert np.isclose(err["maxMm"], 2.0 * 2.0 ** -12 * 1000.0)
    assert np.isclose(err["meanMm"], 1.25 * 2.0 ** -12 * 1000.0)
    # A basis already representable in float16 costs nothing.
    assert pr.basis_error_mm(np.full((2, 3, 3), 0.5, np.float32), np.ones((4, 2)))["maxMm"] == 0.0
