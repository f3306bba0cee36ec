"""python -m tools.gpu_bench: the viewer's WGSL evaluation timed outside the browser (wgpu-native),
for machines with a GPU but no Chromium. Per level: GPU ms of every stage (timestamp queries, one
compute pass per stage); of a full and of a pose-only update, the GPU ms from the first pass's start
to the last one's end and the wall ms from the upload to the queue being done; and the result checked
against the float64 formulas. Prints a table; --out writes the figures as JSON.

  python -m tools.gpu_bench                       every level, 20 runs
  python -m tools.gpu_bench --levels base --runs 3 --out figures.json
"""
import argparse
import json
import platform
import sys
import time
from datetime import datetime, timezone
from pathlib import Path

import numpy as np
import wgpu

from tools.atlas_ref.io import load_model
from tools.gpu_bench import reference
from tools.gpu_bench.levels import LEVEL_NAMES, build_levels
from tools.gpu_bench.pipeline import Body, Gpu, SharedModel, Timer

MODEL = Path(__file__).resolve().parents[2] / "public" / "models" / "default"


def random_parameters(rng, shared, full):
    """A new pose (transforms near identity, corrective MLP outputs), and for a full update all
    surface and expression coefficients."""
    j = shared.joint_count
    transforms = np.zeros((j, 4, 4))
    for i in range(j):
        axis = rng.normal(size=3)
        axis /= np.linalg.norm(axis)
        angle = rng.uniform(-0.2, 0.2)
        k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
        transforms[i, :3, :3] = np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * k @ k
        transforms[i, :3, 3] = rng.uniform(-0.01, 0.01, size=3)
        transforms[i, 3, 3] = 1
    params = {
        "transforms": transforms.transpose(0, 2, 1).reshape(j, 16),  # column-major, as the crate writes them
        "h": rng.uniform(-0.5, 0.5, size=(shared.groups, shared.width)),
    }
    if full:
        params["surface"] = rng.uniform(-1, 1, size=shared.blends["surface"][0])
        expressions = shared.blends.get("expressions")
        params["expressions"] = rng.uniform(0, 1, size=expressions[0] if expressions else 0)
    return params


def time_updates(gpu, body, rng, full, runs, timed):
    """Median ms of `runs` updates (after 2 warm-ups): wall time from upload to the queue being done,
    and with `timed` the GPU ms per stage and of the whole update from timestamp queries."""
    timer = Timer(gpu.device) if timed else None
    wall, stages, spans = [], [], []
    for r in range(-2, runs):
        params = random_parameters(rng, body.shared, full)
        t0 = time.perf_counter()
        body.set(**params)
        encoder = gpu.device.create_command_encoder()
        body.encode(encoder, full, timer)
        if timer:
            timer.resolve(encoder)
        gpu.device.queue.submit([encoder.finish()])
        gpu.wait()
        t1 = time.perf_counter()
        if timer:
            times, span = timer.read()
            if r >= 0:
                stages.append(times)
                spans.append(span)
        if r >= 0:
            wall.append((t1 - t0) * 1e3)
    medians = {label: float(np.median([s[label] for s in stages])) for label in (stages[0] if stages else {})}
    return float(np.median(wall)), medians, float(np.median(spans)) if spans else None


def check(model, levels, gpu, shared, name, rng):
    """Largest |GPU − float64 formula| of positions and normals for random parameters."""
    body = Body(shared, name)
    params = random_parameters(rng, shared, True)
    body.set(**params)
    encoder = gpu.device.create_command_encoder()
    body.encode(encoder, True)
    gpu.device.queue.submit([encoder.finish()])
    positions, normals = body.read()
    want = reference.posed(model, levels, name, params["surface"], params["expressions"],
                           params["transforms"], params["h"])
    level = levels[LEVEL_NAMES.index(name)]
    return float(np.abs(positions - want).max()), float(np.abs(normals - reference.normals(level, positions)).max())


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--levels", default=",".join(LEVEL_NAMES))
    parser.add_argument("--runs", type=int, default=20)
    parser.add_argument("--out", type=Path)
    args = parser.parse_args(argv)
    names = args.levels.split(",")
    if any(n not in LEVEL_NAMES for n in names):
        parser.error(f"--levels takes names from {','.join(LEVEL_NAMES)}")
    model = load_model(MODEL)
    levels = build_levels(model, max(names, key=LEVEL_NAMES.index))
    gpu = Gpu()
    shared = SharedModel(gpu, model, levels)
    rng = np.random.default_rng(6)
    result = {"date": datetime.now(timezone.utc).isoformat(timespec="seconds"), "host": platform.node(),
              "adapter": gpu.adapter_info, "wgpu": wgpu.__version__, "runs": args.runs, "levels": {}}
    info = gpu.adapter_info
    print(f"adapter: {info.get('device')} ({info.get('vendor')}, {info.get('backend_type')}), wgpu {wgpu.__version__}")
    print(f"{'level':6} {'update':10} {'stage':22} {'GPU ms':>9} {'wall ms':>9}")
    for name in names:
        body = Body(shared, name)
        entry = {"vertices": body.top.vertex_count, "renderVertices": body.render_count}
        for kind, full in (("full", True), ("pose-only", False)):
            _, stages, span = time_updates(gpu, body, rng, full, args.runs, gpu.timestamps)
            wall, _, _ = time_updates(gpu, body, rng, full, args.runs, False)
            entry[kind] = {"wallMs": wall, "gpuSpanMs": span, "stagesGpuMs": stages}
            for label, ms in stages.items():
                print(f"{name:6} {kind:10} {label:22} {ms:9.4f} {'':>9}")
            shown = span if span is not None else float("nan")
            print(f"{name:6} {kind:10} {'whole update':22} {shown:9.4f} {wall:9.4f}")
        entry["maxPositionError"], entry["maxNormalError"] = check(model, levels, gpu, shared, name, rng)
        print(f"{name:6} check: max |GPU − float64| position {entry['maxPositionError']:.2g} m, "
              f"normal {entry['maxNormalError']:.2g} (goal ≤ 1e-4)")
        result["levels"][name] = entry
    if args.out:
        args.out.write_text(json.dumps(result, indent=2) + "\n")
        print(f"wrote {args.out}")
    worst = max(max(e["maxPositionError"], e["maxNormalError"]) for e in result["levels"].values())
    return 0 if worst <= 1e-4 else 1


if __name__ == "__main__":
    sys.exit(main())
