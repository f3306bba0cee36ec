"""Command line of the decoupling measurements (see the package docstring)."""
import argparse
import json
import sys
import time
from pathlib import Path

from tools.atlas_check import folds, limits, measures, midline, report, span
from tools.atlas_ref.io import load_model

REPO = Path(__file__).resolve().parents[2]
DEFAULT_MODEL = REPO / "public" / "models" / "default"


def parse(argv):
    parser = argparse.ArgumentParser(prog="python -m tools.atlas_check", description=__doc__)
    parser.add_argument("--model", type=Path, default=DEFAULT_MODEL, help="model folder (model.json + files)")
    parser.add_argument("--bodies", type=int, default=1000, help="skeleton-prior bodies for the fold count")
    parser.add_argument("--ultra-bodies", type=int, default=None,
                        help="of those, how many are also counted at ultra (default: all)")
    parser.add_argument("--levels", default="base,ultra", help="levels for the fold count (base,high,ultra)")
    parser.add_argument("--seed", type=int, default=0, help="seed of the prior bodies and interior limit points")
    parser.add_argument("--json", type=Path, default=None, help="write every figure to this file")
    return parser.parse_args(argv)


def run(args):
    model = load_model(args.model)
    # Named relative to the repository where it lies inside it, so that committed figures carry no
    # machine's paths; the model files' hashes tie the figures to the files measured.
    where = args.model.resolve()
    shown = str(where.relative_to(REPO)) if where.is_relative_to(REPO) else str(where)
    hashes = {name: info.get("sha256") for name, info in model.meta.get("files", {}).items()}
    figures, seconds = {"model": shown, "modelFiles": hashes, "version": model.meta.get("version")}, {}
    print(f"atlas_check of {args.model} (format version {figures['version']})", flush=True)
    steps = (
        ("span", lambda: span.measure_span(model), report.span_lines),
        ("measures", lambda: measures.component_sweep(model), report.measure_lines),
        ("folds", lambda: folds.measure_folds(model, args.bodies, args.ultra_bodies or args.bodies, args.seed,
                                              tuple(args.levels.split(","))), report.fold_lines),
        ("midline", lambda: midline.measure_midline(model, seed=args.seed), report.midline_lines),
        ("limits", lambda: limits.measure_limits(model, seed=args.seed), report.limits_lines),
    )
    for name, measure, lines in steps:
        start = time.perf_counter()
        figures[name] = measure()
        seconds[name] = time.perf_counter() - start
        print("\n".join(lines(figures[name])) + f"   ({seconds[name]:.0f} s)", flush=True)
    figures["seconds"] = seconds
    if args.json:
        args.json.write_text(json.dumps(figures, indent=1) + "\n")
        # A figures file in docs/ must pass the repository's lint (npm test runs biome on docs/).
        from tools.model_card import biome_format
        biome_format(args.json)
    return figures


if __name__ == "__main__":
    run(parse(sys.argv[1:]))
