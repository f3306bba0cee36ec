"""The figures docs/fitting.md's "Results" quotes beside its tables, from an evaluation's JSON.

Usage: ``python3 scripts/fitRenderStats.py .cache/fit-eval-100.json`` (what
``node scripts/fitRenders.mjs evaluate --json=FILE`` writes; the tables themselves come from
``node scripts/fitRenders.mjs summarise --json=FILE``). Rows are taken by position, as
``CONFIGURATIONS`` in bench/fit/evaluateRenders.ts orders them: keypoints only, + depth, + mask
(all with hands), + depth without hands, the vertex-centric baseline."""
import json
import statistics as st
import sys

# Vertices per body part at the base level (bench/fit/bodyParts.ts; tests/node/fit_keypoint_noise.test.ts prints them).
PART_VERTICES = {"torso": 1464, "head": 4456, "arms": 1110, "hands": 3200, "legs": 1152, "feet": 2142}


def main(path):
    run = json.load(open(path))
    labels = [c["label"] for c in run["configurations"]]
    recs = run["records"]
    print(f"{len(recs)} renders, {recs[0]['name']} … {recs[-1]['name']}; rows: {labels}")

    def col(i, k):
        return [r["outcomes"][i]["errors"][k] for r in recs if r["outcomes"][i]["ok"]]

    def lower(a, b, k):
        return sum(x < y for x, y in zip(col(a, k), col(b, k)))

    def p90(i, k):
        v = sorted(col(i, k))
        return v[int(0.9 * len(v)) - 1]

    for i, label in enumerate(labels):
        print(f"{label}: PA-MPJPE ≤ 45 mm on {sum(v <= 45 for v in col(i, 'paMpjpe'))}, PA-PVE ≤ 50 mm on "
              f"{sum(v <= 50 for v in col(i, 'paPve'))}; 90th percentiles {p90(i, 'paMpjpe'):.1f} / {p90(i, 'paPve'):.1f} mm")
    print(f"depth lowers PA-MPJPE on {lower(1, 0, 'paMpjpe')}, PA-PVE on {lower(1, 0, 'paPve')}")
    print(f"the mask lowers PA-PVE on {lower(2, 1, 'paPve')}; the hands on {lower(1, 3, 'paPve')}")
    print(f"ours (no hands) below the baseline: PA-PVE on {lower(3, 4, 'paPve')}, PA-MPJPE on {lower(3, 4, 'paMpjpe')}")
    total = sum(PART_VERTICES.values())
    share = {p: st.mean(r["outcomes"][1]["errors"]["parts"][p] for r in recs) * n / total for p, n in PART_VERTICES.items()}
    print("PA-PVE with depth and hands by part (mm of the mean): " + ", ".join(f"{p} {v:.1f}" for p, v in share.items()))
    det = [r["outcomes"][1]["detectionPx"] for r in recs]
    bad = [r["outcomes"][1]["errors"]["paMpjpe"] for r in recs if r["outcomes"][1]["detectionPx"] > 20]
    good = [r["outcomes"][1]["errors"]["paMpjpe"] for r in recs if r["outcomes"][1]["detectionPx"] <= 20]
    print(f"detections {st.median(det):.1f} px (median); PA-MPJPE {st.mean(bad) if bad else float('nan'):.1f} mm on the "
          f"{len(bad)} renders over 20 px, {st.mean(good):.1f} on the other {len(good)}")
    for kind in ("plain", "gradient", "noise"):
        rs = [r for r in recs if r["background"] == kind]
        print(f"{kind}: {len(rs)} renders, PA-MPJPE {st.mean(r['outcomes'][1]['errors']['paMpjpe'] for r in rs):.1f} mm, "
              f"detections {st.mean(r['outcomes'][1]['detectionPx'] for r in rs):.1f} px")
    worst = sorted(recs, key=lambda r: -r["outcomes"][1]["errors"]["paMpjpe"])[:3]
    print("worst: " + ", ".join(f"{r['name']} {r['outcomes'][1]['errors']['paMpjpe']:.1f} mm "
                                f"({r['outcomes'][1]['detectionPx']:.1f} px)" for r in worst))


if __name__ == "__main__":
    main(sys.argv[1])
