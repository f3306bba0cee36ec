"""The learned parts' figures (docs/learned-figures.json) and their section of docs/model-card.md.

The pipeline writes the JSON and replaces the section between the markers; tools/model_card.py calls
:func:`card_section` when it regenerates the card, so a re-run of ``python -m tools.evaluate`` keeps it."""
import json
import re
import subprocess
from pathlib import Path

import numpy as np

from tools.atlas_ref import forward as fw
from tools.atlas_build.render import frame_box, render, side_by_side

from . import measure, prior
from .poses import HELD_OUT_CLIPS

REPO = Path(__file__).resolve().parents[2]
FIGURES = REPO / "docs" / "learned-figures.json"
CARD = REPO / "docs" / "model-card.md"
PICTURE = REPO / "docs" / "img" / "model" / "prior-samples.png"
BEGIN, END = "<!-- learned parts: begin (tools/atlas_learn) -->", "<!-- learned parts: end -->"
COMMAND = "tools/.venv/bin/python -m tools.atlas_learn"


def prior_figures(model, vae, joints, held_features, lower, upper, rng, picture=PICTURE, count=8):
    """Prior metrics and a picture of ``count`` decoded random samples."""
    enc = lambda x: prior.encode(vae, x)[0]  # noqa: E731
    dec = lambda z: prior.decode(vae, z)[0]  # noqa: E731
    metrics, theta = measure.prior_metrics(dec, enc, held_features, joints, lower, upper, rng)
    faces = model.t["mesh.faces"].astype(np.int64)
    images = []
    for k in range(count):
        p = fw.identity_params(model)
        p["rotations"][joints] = theta[k]
        x = fw.forward(model, p)["vertices"]
        images.append(render(x, faces, "front", box=frame_box(x, "front"), size=220))
    picture.parent.mkdir(parents=True, exist_ok=True)
    side_by_side(images, [f"z ~ N(0, I) #{k + 1}" for k in range(count)]).save(picture)
    return metrics


def _rows(d):
    return "\n".join(f"| `{k}` | {v:,} |" for k, v in d.items())


def card_section(figures=None):
    """The markdown section from the figures (read from FIGURES when not given); '' when absent."""
    if figures is None:
        if not FIGURES.exists():
            return ""
        figures = json.loads(FIGURES.read_text())
    e, a, p, t = figures["heldOutError"], figures["artefacts"], figures["prior"], figures["timings"]
    masks = sorted(figures["maskCounts"].items(), key=lambda kv: -kv[1])
    mask_rows = "\n".join(f"| {n} | {figures['maskInitialCounts'][n]:,} | {c:,} |" for n, c in masks)
    timing_rows = "\n".join(f"| {k} | {v} |" for k, v in t.items())
    art = lambda r: f"{r['lbs']:+.1f} % | {r['correctives']:+.1f} % | {r['dqs']:+.1f} %"  # noqa: E731
    return f"""{BEGIN}
## Learned parts

Written by `{COMMAND}` (figures in `docs/learned-figures.json`; method in [training.md](training.md)).
Corrective targets are dual-quaternion skinning of the model's own skeleton and weights (no posed scans
are at hand), mapped into the rest pose; poses are retargeted CMU frames with random hand poses
({figures['trainPoses']:,} training poses with the random ones) and poses drawn uniformly within 0.6x the
joint limits. Held out: {figures['heldOutPoses']} poses, from the CMU clips {', '.join(HELD_OUT_CLIPS)} (with mirrors)
and unseen random poses.

### Pose correctives: held-out error against the targets
Mean vertex distance over the 13,380 body vertices, posed (the paper's linear vs non-linear
comparison, its 1.82 → 1.61 mm on real scans):

| correctives | held-out error (mm) |
|---|---|
| none (plain LBS) | {e['none']:.2f} |
| sparse linear (STAR-style, same mask init and L1) | {e['linear']:.2f} |
| sparse non-linear (ours, shipped: tied mirror symmetry, float32) | {e['nonLinear']:.2f} |
| sparse non-linear, the trained networks (float64) | {e.get('nonLinearTrained', e['nonLinear']):.2f} |

Training error of the shipped correctives on 200 training poses: {figures['trainError']['nonLinear']:.2f} mm.

### LBS artefacts with and without correctives
Relative to the rest pose. Volume: the body's volume inside a sphere about the joint (radius
{a['elbow']['radius'] * 100:.0f} cm elbow, {a['knee']['radius'] * 100:.0f} cm knee; grid of 3 mm, inside by ray parity, so
interpenetration counts as lost volume) at 120° anatomical flexion of the left elbow / knee.
Cross-section: the smallest of 15 slices across the left forearm (15 %-85 % from elbow to wrist) at a
90° twist of the forearm's twist joint, relative to the same slice at rest.

| measure | LBS | LBS + correctives | DQS target |
|---|---|---|---|
| elbow volume change, 120° | {art(a['elbow'])} |
| knee volume change, 120° | {art(a['knee'])} |
| smallest forearm cross-section, 90° twist | {a['forearmTwist']['lbs']:.1f} % | {a['forearmTwist']['correctives']:.1f} % | {a['forearmTwist']['dqs']:.1f} % |

### Sparsity
Each joint's corrective moves only the vertices of its mask; φ(A_j) is folded into `poseCorrectives.P`
and only non-zero rows are stored; a left/right pair shares one trained mask on its side (the right
joint's rows are the left's, mirrored), a midline joint's rows are its mask united with its mirror
(docs/training.md, "Symmetry") ({sum(figures['maskCounts'].values()):,} vertex entries of
{sum(figures['maskInitialCounts'].values()):,} in the initial masks; the linear baseline kept
{figures['linearMaskEntries']:,}). Vertices outside a mask receive exactly zero
(`tests/node/learned_correctives.test.ts`, `tools/tests/test_learn_model.py`, `tools/tests/test_learn_units.py`).

| joint | initial mask | trained mask ∪ mirrored twin's (stored) |
|---|---|---|
{mask_rows}

### Joint limits
Boxes on the XYZ Euler pose angles, from the retargeted CMU clips (`tools/atlas_learn/limits.py`,
docs/kinematics.md "Are the limits anatomical?"). The upper arm's forward limit is cut to 120°: about its
Euler x axis, which points almost straight down in the A-pose, "forward" sweeps the arm across the chest
(at the earlier 170°, 130 vertices went 71 mm into it). Poses inside the limits still reach into the torso
(the "Decoupling in substance" table above, `python -m tools.atlas_check` step 5): boxes on Euler angles
cannot remove that without losing CMU poses, and part of it is the shoulder's and hip's skinning, so it
waits for swing-twist limits and better shoulder weights.

![shoulder at its limits, before the cap](img/model/limits-shoulder-before.png)
![shoulder at its limits, after the cap](img/model/limits-shoulder-after.png)
![hip at its limits](img/model/limits-hip.png)

### Pose prior and hands
VAE with a 32-dim latent over the 6D features of {len(figures['priorJoints'])} body joints, trained on
{figures['priorTrainFrames']:,} retargeted CMU frames (with mirror images; clamped to the joint limits, which
{figures['clampedShare'] * 100:.1f} % of the retargeted joint values needed), {figures['priorHeldFrames']:,} held-out frames.

- Held-out reconstruction error: **{p['heldOutErrorDegrees']:.2f}°** mean geodesic angle per joint (encoder mean, decoded).
- Decoded random latents z ~ N(0, I): {p['samplesInsideLimits'] * 100:.1f} % of {p['samples']:,} samples have every joint inside the
  joint limits; {p['valuesInsideLimits'] * 100:.1f} % of all their joint values are inside.
- Hand pose space: {figures['hands']['components']} PCA components over {figures['hands']['poses']:,} hand poses explain
  {figures['hands']['explained'] * 100:.2f} % of their variance.

Random samples of the prior (decoded z ~ N(0, I), template body):

![prior samples](img/model/prior-samples.png)

### Training time and files
On the 2-core build machine (shared with another build), {figures['trainingSeconds']} s to train and export the
whole learned part ({figures['seconds']} s with the measurements and fixtures; target: under an hour); per
stage, seconds:

| stage | s |
|---|---|
{timing_rows}

| file | bytes |
|---|---|
{_rows(figures['files'])}
| total | {sum(figures['files'].values()):,} |
{END}
"""


def write_figures(figures):
    """Writes docs/learned-figures.json and the card's section (replaced in place, or appended)."""
    # biome formats docs/: two-space indent, exponents without leading zeros
    FIGURES.write_text(re.sub(r"e([-+])0*(\d)", r"e\1\2", json.dumps(figures, indent=2)).replace("e+", "e") + "\n")
    text = CARD.read_text() if CARD.exists() else ""
    section = card_section(figures)
    if BEGIN in text and END in text:
        text = text[: text.index(BEGIN)] + section.strip() + text[text.index(END) + len(END):]
    else:
        text = text.rstrip() + "\n\n" + section
    CARD.write_text(text)
    biome = REPO / "node_modules" / ".bin" / "biome"
    if biome.exists():  # docs/ is linted by biome (npm test); format what was written, as it would
        subprocess.run([str(biome), "format", "--write", str(CARD), str(FIGURES)], cwd=REPO, capture_output=True)
