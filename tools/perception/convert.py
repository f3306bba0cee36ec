"""The one command: MediaPipe's TFLite models -> public/models/perception/*.onnx + manifest.json, each
checked against TFLite, and the CI fixture.

    tools/perception/.venv/bin/python -m tools.perception.convert [--out DIR] [--fixtures DIR] [--only NAME ...]

Only `npm pack` reaches the network (the npm registry), and only for a tarball not yet in the cache.
"""

import argparse
import gzip
import hashlib
import json
import os
import sys
import tempfile
from pathlib import Path

import numpy as np
import onnx
import onnxruntime
import tensorflow as tf
import tf2onnx

from . import compare as comparison
from . import fixtures
from .canonical import canonicalize
from .docs_table import write_tables
from .fetch import Package
from .models import MODELS, OPSET, PACKAGES, UNCONVERTIBLE
from .onnx_export import convert_tflite, nonstandard_ops, serialize, store_weights_fp16, write_bytes
from .tflite_fixes import FIXES

ROOT = Path(__file__).resolve().parents[2]
DTYPES = {onnx.TensorProto.FLOAT: "float32", onnx.TensorProto.FLOAT16: "float16"}
PRECISION = "fp16 weights (exact: the TFLite weights are fp16), fp32 compute and I/O"
PRECISION_MIXED = "fp16 weights where exact, {} fp32 weights, fp32 compute and I/O"


def value_infos(values) -> list[dict]:
    """[{name, shape, dtype}] of graph inputs or outputs."""
    out = []
    for v in values:
        t = v.type.tensor_type
        out.append({"name": v.name, "shape": [d.dim_value for d in t.shape.dim], "dtype": DTYPES[t.elem_type]})
    return out


def prepare_tflite(spec, packages: dict, work: Path) -> tuple[bytes, Path, Path]:
    """(original bytes, the TFLite file to compare against, the file tf2onnx converts)."""
    original = packages[spec.package].read(spec.path)
    (work / "original").mkdir(exist_ok=True)
    source = work / "original" / f"{spec.name}.tflite"
    source.write_bytes(original)
    if spec.fix is None:
        return original, source, source
    fixed = work / f"{spec.name}.tflite"
    count = FIXES[spec.fix](source, fixed)
    if count == 0:
        raise RuntimeError(f"{spec.name}: the {spec.fix} fix found nothing to rewrite")
    print(f"  {spec.fix}: {count} ops rewritten")
    # TF's interpreter runs DENSIFY itself, so pose_detection is compared with its original; it has no
    # kernel for MediaPipe's custom op, so selfie_segmentation is compared with the rewritten file.
    return original, (fixed if spec.fix == "transpose_conv" else source), fixed


def fp16_storage_difference(fp32: bytes, fp16: bytes, shape: list[int]) -> float:
    """max |fp16-stored − fp32| over all outputs on seeded noise, under onnxruntime (expected 0)."""
    x = np.random.RandomState(7).rand(*shape).astype(np.float32)
    runs = []
    for graph in (fp32, fp16):
        session = onnxruntime.InferenceSession(graph, providers=["CPUExecutionProvider"])
        runs.append(session.run(None, {session.get_inputs()[0].name: x}))
    return max(float(np.abs(a - b).max()) for a, b in zip(*runs))


def convert_model(spec, packages: dict, work: Path, out: Path, fixture_dir: Path) -> dict:
    """Convert, check and write one model; returns its manifest entry."""
    print(f"{spec.name} <- {spec.package} {spec.path}", flush=True)
    original, reference, converted = prepare_tflite(spec, packages, work)
    model = canonicalize(convert_tflite(converted, OPSET))
    bad = nonstandard_ops(model)
    if bad:
        raise RuntimeError(f"{spec.name}: tf2onnx left non-ONNX ops {bad}")
    fp32 = serialize(model)
    half, moved, stayed = store_weights_fp16(model)
    data = serialize(half)
    pair = comparison.Pair(reference, data)
    storage = fp16_storage_difference(fp32, data, pair.input_shape)
    if storage != 0.0:
        raise RuntimeError(f"{spec.name}: fp16 weight storage changed the outputs by {storage}")
    stats = comparison.compare(spec, pair)
    fixtures.write_fixture(spec, pair, f"{spec.name}.onnx", fixture_dir)
    write_bytes(out / f"{spec.name}.onnx", data)
    outputs = value_infos(half.graph.output)
    for o in outputs:
        o.update(stats["outputs"][o["name"]])
    print(f"  {len(data)} bytes ({len(fp32)} in fp32; {moved} weights fp16, {len(stayed)} kept fp32); "
          "max |ONNX − TFLite|: "
          + ", ".join(f"{o['name']} {o['max_abs_diff']['images']:.2e}/{o['max_abs_diff']['random']:.2e}" for o in outputs),
          flush=True)
    return {
        "file": f"{spec.name}.onnx",
        "bytes": len(data),
        "gzip_bytes": len(gzip.compress(data, compresslevel=9, mtime=0)),
        "sha256": hashlib.sha256(data).hexdigest(),
        "precision": PRECISION_MIXED.format(len(stayed)) if stayed else PRECISION,
        "fp32_bytes": len(fp32),
        "source": {
            "package": spec.package,
            "integrity": PACKAGES[spec.package],
            "path": spec.path,
            "tflite_bytes": len(original),
            "tflite_sha256": hashlib.sha256(original).hexdigest(),
            "fix": spec.fix,
            "compared_with": "original" if reference == work / "original" / f"{spec.name}.tflite" else "rewritten",
        },
        "input_range": list(spec.input_range),
        "inputs": value_infos(half.graph.input),
        "outputs": outputs,
        "comparison_inputs": stats["inputs"],
    }


def check_unconvertible(spec, packages: dict, work: Path) -> dict:
    """What tf2onnx makes of a model that is not shipped: the ops it could not convert."""
    print(f"{spec.name} (not shipped) <- {spec.package} {spec.path}", flush=True)
    _, _, converted = prepare_tflite(spec, packages, work)
    bad = nonstandard_ops(convert_tflite(converted, OPSET))
    if not bad:
        raise RuntimeError(f"{spec.name} now converts to standard ONNX: ship it (tools/perception/models.py)")
    print(f"  non-ONNX ops left by tf2onnx: {bad}")
    return {"package": spec.package, "path": spec.path, "nonstandard_ops": bad}


def main(argv=None) -> int:
    """Convert every model (or those of --only), check them, write the manifest, fixtures and tables."""
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", type=Path, default=ROOT / "public/models/perception")
    parser.add_argument("--fixtures", type=Path, default=ROOT / "tests/fixtures/perception/tflite")
    parser.add_argument("--cache", type=Path, default=ROOT / "tools/.cache/perception")
    parser.add_argument("--docs", type=Path, default=ROOT / "docs/perception.md",
                        help="the doc whose tables are rewritten from the manifest")
    parser.add_argument("--no-docs", action="store_true", help="leave the doc alone (a scratch conversion)")
    parser.add_argument("--only", nargs="*", help="convert only these models (the manifest keeps the others' entries)")
    args = parser.parse_args(argv)
    names = {m.name for m in MODELS}
    unknown = set(args.only or ()) - names
    if unknown:
        parser.error(f"unknown models {sorted(unknown)}; known: {sorted(names)}")
    args.out.mkdir(parents=True, exist_ok=True)
    manifest_path = args.out / "manifest.json"
    old = json.loads(manifest_path.read_text())["models"] if args.only and manifest_path.exists() else {}
    packages = {}
    try:
        for spec in MODELS + UNCONVERTIBLE:
            if spec.package not in packages:
                packages[spec.package] = Package(spec.package, args.cache)
        entries, skipped = {}, {}
        with tempfile.TemporaryDirectory(prefix="perception-") as tmp:
            work = Path(tmp)
            for spec in MODELS:
                if args.only and spec.name not in args.only:
                    if spec.name not in old:
                        raise RuntimeError(f"no manifest entry for {spec.name}: run without --only first")
                    entries[spec.name] = old[spec.name]
                    continue
                entries[spec.name] = convert_model(spec, packages, work, args.out, args.fixtures)
            for spec in UNCONVERTIBLE:
                skipped[spec.name] = check_unconvertible(spec, packages, work)
    finally:
        for p in packages.values():
            p.close()
    manifest = {
        "about": "MediaPipe's TFLite models converted to ONNX; see SOURCE.md and docs/perception.md",
        "command": "tools/perception/.venv/bin/python -m tools.perception.convert",
        "versions": {"tf2onnx": tf2onnx.__version__, "opset": OPSET, "tensorflow": tf.__version__,
                     "onnx": onnx.__version__, "onnxruntime": onnxruntime.__version__},
        "comparison": "max_abs_diff: max |ONNX (onnxruntime CPU EP) − TFLite (tf.lite.Interpreter)| per output, "
                      "over the rendered images and over the seeded random inputs of comparison_inputs",
        "total_bytes": sum(e["bytes"] for e in entries.values()),
        "models": entries,
        "not_shipped": skipped,
    }
    manifest_path.write_text(json.dumps(manifest, indent=2) + "\n")
    if not args.no_docs:
        write_tables(args.docs, manifest)
    print(f"wrote {len(entries)} models, {manifest['total_bytes']} bytes, to {args.out}")
    return 0


if __name__ == "__main__":
    # tf2onnx's optimizer names the constants it folds in the order it walks Python sets of strings,
    # which string hashing randomises per process: a fixed hash seed makes the files byte for byte the
    # same on every run. It must be set before the interpreter starts, hence the re-exec.
    if os.environ.get("PYTHONHASHSEED") != "0":
        env = dict(os.environ, PYTHONHASHSEED="0", TF_CPP_MIN_LOG_LEVEL=os.environ.get("TF_CPP_MIN_LOG_LEVEL", "3"))
        os.execve(sys.executable, [sys.executable, "-m", "tools.perception.convert", *sys.argv[1:]], env)
    sys.exit(main())
