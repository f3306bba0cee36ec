"""The model card's "Decoupling in substance" section, from the figures `python -m tools.atlas_check --json
docs/decoupling-check.json` measured on the committed model ('' where that file is absent)."""
import json
from pathlib import Path

import numpy as np

from tools.atlas_check.report import FOLD_GOAL, LABELS, MEASURE_GOAL_MM, MIDLINE_GOAL_MM, SPAN_GOAL

REPO = Path(__file__).resolve().parent.parent.parent
FIGURES = REPO / "docs" / "decoupling-check.json"
MODEL_JSON = REPO / "public" / "models" / "default" / "model.json"
COMMAND = "tools/.venv/bin/python -m tools.atlas_check --json docs/decoupling-check.json"


def _met(ok):
    return "met" if ok else "**not met**"


def _fold_row(level, c):
    ok = c["priorMax"] == c["singleTotal"] == c["allMin"] == c["allMax"] == FOLD_GOAL
    unclamped = (f" (unclamped: {c['unclampedMax']:,} / {c['unclampedMean']:.1f})" if "unclampedMax" in c else "")
    return (f"| Inverted quads at `{level}`: {c['priorBodies']:,} skeleton-prior bodies clamped to the ranges as "
            f"the rig clamps them (max / mean per body); each attribute alone at min and max (all); all at min; "
            f"all at max | 0 | {c['priorMax']:,} / {c['priorMean']:.1f}{unclamped}; {c['singleTotal']:,}; "
            f"{c['allMin']:,}; {c['allMax']:,} | {_met(ok)} |")


def card_section(figures=FIGURES):
    """Markdown for the card; '' before the figures exist."""
    path = Path(figures)
    if not path.exists():
        return ""
    f = json.loads(path.read_text())
    span, sweep, folds, midline = f["span"], f["measures"], f["folds"], f["midline"]
    changes = {key: 1e3 * float(np.max(sweep["changes"][key])) for key in LABELS}
    worst_measure = " / ".join(f"{changes[key]:.1f}" for key in LABELS)
    rows = [
        f"| Surface basis' variance in the span of the {span['rank']} attribute fields (random field: "
        f"{100 * span['randomFraction']:.2f} %) | ≤ {100 * SPAN_GOAL:.0f} % | {100 * span['fraction']:.1f} % | "
        f"{_met(span['fraction'] <= SPAN_GOAL)} |",
        f"| Largest change by one surface component at ±{sweep['sigma']}σ: "
        f"{' / '.join(LABELS.values())} | ≤ {MEASURE_GOAL_MM:.0f} mm | {worst_measure} mm | "
        f"{_met(max(changes.values()) <= MEASURE_GOAL_MM)} |",
        *(_fold_row(level, by["corners"]) for level, by in folds.items()),
    ]
    if midline["worst"] is not None:
        w = midline["joints"][midline["worst"]]
        shares = ", ".join(f"`{g}` {mm:.1f} mm" for g, mm in w.get("groupsMm", {}).items()) or "none over 1 mm"
        rows.append(f"| Pose correctives of one lateral joint at its limits, on the other side more than 5 cm from "
                    f"the midline (worst: `{midline['worst']}`, {w['verticesOver1mm']} vertices over 1 mm; by group: "
                    f"{shares}) | ≤ {MIDLINE_GOAL_MM:.0f} mm | {w['maxMm']:.1f} mm | "
                    f"{_met(w['maxMm'] <= MIDLINE_GOAL_MM)} |")
    rows += [_limits_row(chain, c) for chain, c in f.get("limits", {}).items() if isinstance(c, dict)]
    return f"""## Decoupling in substance

Measured by `{COMMAND}` ({sum(f['seconds'].values()):.0f} s),
which evaluates the model through the reference `tools/atlas_ref` only, independently of the build;
the definitions are in the docstrings of `tools/atlas_check/`. The joints never move with the surface
(by construction, above); these figures ask whether the surface basis and the skeleton's edits also
stay out of each other's way in what they do to the mesh, and whether poses inside the joint limits
keep the limbs out of the torso (the goals of issue 11; the last column says which are met).

| measure | goal | measured | |
| ------- | ---- | -------- | - |
""" + "\n".join(rows) + "\n\n" + capped_ranges()


def _limits_row(chain, c):
    return (f"| Poses inside the {chain} chain's limits that put a limb vertex more than 5 mm into the torso "
            f"(of {c['poses']} sampled; the most vertices in one pose, the deepest, the largest edge stretch) | 0 | "
            f"{c['posesInside']} ({c['verticesInside']} vertices, {c['depthMm']:.0f} mm, {c['stretch']:.1f}×) | "
            f"{_met(c['posesInside'] == 0)} |")


def capped_ranges(model_json=MODEL_JSON):
    """The paragraph on the slider ranges the build capped where attributes, alone or together, would fold ('' if none)."""
    path = Path(model_json)
    if not path.exists():
        return ""
    meta = json.loads(path.read_text())
    free = meta.get("statistics", {}).get("foldFree")
    if not free:
        return ""
    attrs = {a["name"]: a for a in meta["skeletalAttributes"]}
    capped = [name for name, v in free.items() if v["capped"]]
    shown = ", ".join(f"`{n}` [{attrs[n]['min']:g}, {attrs[n]['max']:g}]" for n in capped)
    combined = meta.get("statistics", {}).get("combinedFoldCaps", [])
    together = (f", or where attributes edited together would (each family all at its minimum or maximum, each pair "
                f"whose transition zones meet at its range's corners: {len(combined)} caps in "
                f"`statistics.combinedFoldCaps`)" if combined else "")
    return (f"Slider ranges capped by the build where one attribute alone would fold a quad of the mean body at "
            f"`base` or `ultra` (to 0.8 of the fold-free interval; `statistics.foldFree` in model.json, "
            f"`tools/atlas_build/ranges.py`){together}: {len(capped)} of {len(free)}: {shown}.\n\n" if capped else "")
