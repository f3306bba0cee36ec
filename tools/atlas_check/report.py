"""Text report of the figures, each beside its goal (the goals of issue 11)."""
import numpy as np

SPAN_GOAL = 0.05
MEASURE_GOAL_MM = 2.0
FOLD_GOAL = 0
MIDLINE_GOAL_MM = 1.0
LABELS = {"stature": "stature", "armSpan": "arm span", "inseam": "inseam", "shoulderWidth": "shoulder width"}


def _verdict(ok):
    return "meets goal" if ok else "MISSES goal"


def span_lines(span):
    top = np.argsort(span["perComponent"])[::-1][:5]
    reproduced = sorted(span["attributeReproducedBySurface"].items(), key=lambda item: -item[1])[:5]
    return [
        f"1. Surface basis in the span of the {span['rank']} attribute fields: {100 * span['fraction']:.1f} % of its "
        f"variance (goal <= {100 * SPAN_GOAL:.0f} %: {_verdict(span['fraction'] <= SPAN_GOAL)})",
        f"   control, random fields: {100 * span['randomFraction']:.2f} % (expected rank/dim "
        f"{span['rank']}/{span['dimension']} = {100 * span['randomExpected']:.2f} %)",
        "   components most inside (1-based: %): " + ", ".join(
            f"{i + 1}: {100 * span['perComponent'][i]:.0f}" for i in top),
        "   attribute fields the surface basis reproduces (%): " + ", ".join(
            f"{name} {100 * value:.0f}" for name, value in reproduced),
    ]


def measure_lines(sweep):
    lines = [f"2. Surface components alone at +-{sweep['sigma']}σ, largest change (goal <= {MEASURE_GOAL_MM:.0f} mm each):"]
    for key, label in LABELS.items():
        changes = np.asarray(sweep["changes"][key]) * 1e3
        worst = int(np.argmax(changes))
        over = int((changes > MEASURE_GOAL_MM).sum())
        lines.append(f"   {label}: {changes[worst]:.2f} mm (component {worst + 1}); {over} components over "
                     f"{MEASURE_GOAL_MM:.0f} mm; template {1e3 * sweep['template'][key]:.1f} mm: "
                     f"{_verdict(changes[worst] <= MEASURE_GOAL_MM)}")
    return lines


def fold_lines(folds):
    lines = ["3. Inverted quads under skeleton edits (goal 0), corner test [area-normal test]:"]
    for level, by in folds.items():
        c, a = by["corners"], by["areaNormals"]
        ok = c["priorMax"] == c["singleTotal"] == c["allMin"] == c["allMax"] == FOLD_GOAL
        lines += [
            f"   {level}: {_verdict(ok)}",
            f"     prior ({c['priorBodies']} bodies): max {c['priorMax']} [{a['priorMax']}] per body, mean "
            f"{c['priorMean']:.1f} [{a['priorMean']:.1f}], {c['priorFolded']} [{a['priorFolded']}] bodies folded "
            f"(clamped to the ranges as the rig does; unclamped: max {c['unclampedMax']}, mean {c['unclampedMean']:.1f}, "
            f"{c['unclampedFolded']} folded)",
            f"     each attribute alone at min/max: {c['singleTotal']} [{a['singleTotal']}] in all; "
            f"all at min: {c['allMin']} [{a['allMin']}]; all at max: {c['allMax']} [{a['allMax']}]",
        ]
        worst = sorted(c["single"].items(), key=lambda item: -item[1])
        lines.append("     per attribute: " + (", ".join(
            f"{name} {count} [{a['single'].get(name, 0)}]" for name, count in worst) or "none"))
    return lines


def midline_lines(midline):
    if midline["worst"] is None:
        return [f"4. Correctives across the midline: not measured ({midline.get('note', 'no lateral joints')})"]
    joints = midline["joints"]
    worst = joints[midline["worst"]]
    lines = [f"4. Correctives across the midline (> 5 cm, goal <= {MIDLINE_GOAL_MM:.0f} mm): worst {midline['worst']} "
             f"{worst['maxMm']:.2f} mm, {worst['verticesOver1mm']} vertices > 1 mm at {worst['worstDegrees']} deg: "
             f"{_verdict(worst['maxMm'] <= MIDLINE_GOAL_MM)}"]
    for name, v in sorted(joints.items(), key=lambda item: -item[1]["maxMm"]):
        if v["maxMm"] > MIDLINE_GOAL_MM:
            shares = ", ".join(f"{g} {mm:.1f}" for g, mm in v["groupsMm"].items())
            lines.append(f"   {name}: {v['maxMm']:.2f} mm, {v['verticesOver1mm']} vertices > 1 mm at "
                         f"{v['worstDegrees']} deg; by group (mm): {shares}")
    return lines


def limits_lines(limits):
    if "note" in limits:
        return [f"5. Joint limits: not measured ({limits['note']})"]
    lines = ["5. Joint limits (limb through the torso, goal 0 poses; shoulder spike: max edge stretch):"]
    for chain, c in limits.items():
        w = c["worst"]
        lines.append(f"   {chain}: {c['posesInside']} of {c['poses']} poses put a limb vertex > 5 mm inside the torso "
                     f"(most {c['verticesInside']}, deepest {c['depthMm']:.1f} mm; worst {w['pose']} at {w['degrees']} deg); "
                     f"max edge stretch {c['stretch']:.2f}x, fold +{c['foldDegrees']:.0f} deg: {_verdict(c['posesInside'] == 0)}")
    return lines
