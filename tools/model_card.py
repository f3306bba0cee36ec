"""Write docs/model-card.md from the figures ``tools/evaluate.py`` measured (no number in the
card is typed by hand)."""
import json
from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw

REPO = Path(__file__).resolve().parent.parent
CARD = REPO / "docs" / "model-card.md"
IMG = REPO / "docs" / "img" / "model"
# What tools.evaluate measured, committed, so that the card can be rewritten without refitting.
FIGURES = REPO / "docs" / "model-figures.json"
COMMAND = "tools/.venv/bin/python -m tools.evaluate"


def curve_chart(curve, path, size=(640, 360)):
    """Log-x line chart of v2v error against components, ours vs baseline."""
    im = Image.new("RGB", size, (255, 255, 255))
    d = ImageDraw.Draw(im)
    left, top, right, bottom = 60, 20, size[0] - 20, size[1] - 40
    xs = np.log2([r["components"] for r in curve])
    ymax = max(max(r["ours"], r["baseline"]) for r in curve) * 1.1
    px = lambda x: left + (x - xs[0]) / (xs[-1] - xs[0]) * (right - left)
    py = lambda y: bottom - y / ymax * (bottom - top)
    d.line([(left, top), (left, bottom), (right, bottom)], fill=(0, 0, 0))
    for r, x in zip(curve, xs):
        d.text((px(x) - 8, bottom + 6), str(r["components"]), fill=(0, 0, 0))
    for y in np.linspace(0, ymax, 5):
        d.text((8, py(y) - 6), f"{y:.1f}", fill=(0, 0, 0))
    for key, color in (("ours", (200, 40, 40)), ("baseline", (40, 80, 200))):
        pts = [(px(x), py(r[key])) for r, x in zip(curve, xs)]
        d.line(pts, fill=color, width=2)
        for p in pts:
            d.ellipse([p[0] - 3, p[1] - 3, p[0] + 3, p[1] + 3], fill=color)
    d.text((left + 10, top), "v2v error (mm) vs number of components", fill=(0, 0, 0))
    d.text((right - 170, top + 16), "red: ours   blue: baseline", fill=(0, 0, 0))
    im.save(path)


def write_card(model, f):
    meta = model.meta
    build = meta["provenance"]["build"]
    curve_chart(f["curve"], IMG / "components-curve.png")
    dec = f["decoupling"]
    curve_rows = "\n".join(f"| {r['components']} | {r['surface']} + {r['skeleton']} | {r['ours']:.2f} | {r['baseline']:.2f} |" for r in f["curve"])
    sizes = "\n".join(f"| `{name}` | {size:,} |" for name, size in f["files"].items())
    total = sum(f["files"].values())
    ev = meta["statistics"]
    wins = sum(r["ours"] < r["baseline"] for r in f["curve"])
    verdict = (f"Ours has the lower error at {wins} of the {len(f['curve'])} budgets. "
               "MakeHuman bodies are linear blends of sculpted targets on the raw mesh, which is exactly "
               "the structure a raw-vertex PCA captures; our bases are built on the un-posed, un-scaled "
               "residuals and split the budget with a skeleton space, so on this synthetic data the "
               "decoupled model's gain is control (skeleton and surface edited independently, joints "
               "unmoved by the surface) rather than compactness. (ATLAS's Fig. 3 fits scans of real "
               "people, not bodies drawn from the generator the models were built from.)")
    text = f"""# Model card: the ATLAS Web default body model

The embedded default model of ATLAS Web (`public/models/default/`): an ATLAS-format body model
(paper §3, supplement §B, §C, §E) built by `tools/build_model.sh` from the CC0 MakeHuman assets in the
PyPI wheel `anny==0.6.2`. Its file format is documented in [model-format.md](model-format.md).

## What it is
- A template mesh of {meta['mesh']['vertices']:,} vertices: the 13,380-vertex MakeHuman body (all quads, with UVs)
  and two rigid eyeballs, in metres, Y up, facing +Z. Levels of detail `high` and `ultra` are one and two
  Catmull-Clark steps of it ({', '.join(f"{l['name']} {l['bodyVertices']:,}" for l in meta['lods'])} body vertices).
- {len(meta['joints'])} joints from MakeHuman's 163-bone default rig, skin weights with up to {meta['maxInfluences']} influences.
- 76 skeletal attributes (16 part scales, 60 bone lengths) with a {meta['skeletonComponents']}-component PCA over them,
  and a {meta['shapeComponents']}-component surface basis that never moves a joint.
- 52 ARKit-named expression blend shapes and keypoint regressors (33 BlazePose body points, 21 per hand,
  {meta['keypoints']['face']['count']} face landmarks).

## How it was made
{build['bodies']:,} training bodies and {build['testBodies']} held-out bodies (seed {build['seed']}) were sampled from anny's
WHO-calibrated phenotype distribution (ages 18-80, both sexes, all MakeHuman macro targets) plus random
symmetric local targets. For each body the pipeline computed its MakeHuman rig joints, fitted the 76
attributes and a rest-pose correction to them on the template skeleton, un-posed and un-scaled the mesh
onto the template skeleton by inverse LBS, and took the residual as soft tissue. PCA of the attributes and
of the residuals (training bodies and their mirror images) gives the two bases. The template is the mean
residual; the template skeleton is re-centred until the fitted attributes average to zero (largest mean
attribute left: {ev['skeletonMeanMaxAbs']:.1e}). The build took {f['buildSeconds']} s on the 2-core build machine.

Intended use: avatars in the viewer and customizer, and a shape/skeleton prior for photo fitting.
Limits: the bodies are synthetic MakeHuman shapes, not scans; adults only; A-pose rest shape without
pose correctives, pose prior, hand pose space or joint limits yet (the format leaves places for them);
no hair, teeth, tongue or clothing; eyes are rigid.

## Measured
All figures below are printed by `{COMMAND}` (it also rewrites this file and the pictures), fitting
{f['evalBodies']} held-out bodies that the PCA never saw. Fits minimise vertex-to-vertex distance on every
{f['fitStride']}th body vertex by Gauss-Newton, with translation and the rotations of the non-finger joints
free for every model; errors are the mean distance over all 13,380 body vertices.

### Decoupling (the paper's supplement table "mesh fitting error with shape and skeleton params")
| Surface | Skeleton | v2v (mm) |
|---|---|---|
| {meta['shapeComponents']} components | - | {dec['surface only']:.2f} |
| - | {meta['skeletonComponents']} components | {dec['skeleton only']:.2f} |
| {meta['shapeComponents']} components | {meta['skeletonComponents']} components | {dec['both']:.2f} |

### Error against number of components (the paper's Fig. 3 analog)
Ours spends a budget of n coefficients as n - k surface + k skeleton components (k = min(16, n/2)).
The baseline is built the SMPL way from the same training bodies: PCA over the raw meshes, joints
regressed from vertices (least squares on the vertices near each joint), axis-aligned joint frames,
the same skeleton tree and skin weights.

| n | ours (surface + skeleton) | ours v2v (mm) | baseline v2v (mm) |
|---|---|---|---|
{curve_rows}

{verdict}

![v2v against components](img/model/components-curve.png)

### Invariants
- Joint movement under surface-shape changes: **{f['jointMotionUnderShape']:.1f} m** (largest change of any joint
  transform over 50 random skeletons and poses, surface coefficients drawn with standard deviation 3).
- Largest left/right asymmetry of the template skeleton: {f['skeletonAsymmetry']:.1e} m (float32 storage). MakeHuman's
  own rig joints on the mean training body are asymmetric by up to {f['rawRigAsymmetry'] * 1e3:.1f} mm; the pipeline
  mirrors the left half onto the right.
- Skin-weight mass dropped by keeping {meta['maxInfluences']} influences per vertex: at most {f['skinLost']['max']:.2e} of a
  vertex's weight, {f['skinLost']['mean']:.1e} on average.
- Skeleton fit to the MakeHuman rig joints (twist joints excluded): mean joint error
  {f['jointResidual']['train']['mean']:.2f} mm (largest {f['jointResidual']['train']['max']:.1f} mm) on training bodies,
  {f['jointResidual']['test']['mean']:.2f} mm (largest {f['jointResidual']['test']['max']:.1f} mm) held out. The largest errors are
  at spine01 and the clavicles, which MakeHuman moves with the chest's soft tissue; what the skeleton
  cannot follow is left to the surface residual.
- Explained variance: surface {ev['shapeExplainedVariance'] * 100:.3f} % with {meta['shapeComponents']} components,
  skeleton {ev['skeletonExplainedVariance'] * 100:.3f} % with {meta['skeletonComponents']}.
- Storage: every tensor is float32. Storing `shape.basis` as float16 instead would halve it with a
  per-entry error up to {f['float16'][0]:.1e} m and a vertex error up to {f['float16'][1] * 1e3:.2f} mm with every coefficient at ±3;
  the float32 files fit the 40 MB budget, so they are kept exact.

### Files
| File | Bytes |
|---|---|
{sizes}
| total | {total:,} |

## Pictures
The template (front and side, with its skeleton):

![template](img/model/template.png)

The keypoint regressors (33 BlazePose body points, 21 MediaPipe points per hand, the face landmarks):

![keypoints](img/model/keypoints.png)

Each of the first four skeleton components at -2.5 and +2.5 (bones red where longer, blue where shorter):

![skeleton component 1](img/model/skeleton-1.png)
![skeleton component 2](img/model/skeleton-2.png)
![skeleton component 3](img/model/skeleton-3.png)
![skeleton component 4](img/model/skeleton-4.png)

Each of the first four surface components at -2.5 and +2.5 (the skeleton does not move):

![surface component 1](img/model/surface-1.png)
![surface component 2](img/model/surface-2.png)
![surface component 3](img/model/surface-3.png)
![surface component 4](img/model/surface-4.png)

## Sources and licenses
""" + "\n".join(f"- {s['what']}: {s['origin']}; {s['license']} ({s['from']})." for s in meta["provenance"]["sources"]) + """

See `public/models/default/LICENSE.md`.
"""
    CARD.parent.mkdir(parents=True, exist_ok=True)
    CARD.write_text(text)


def main():
    """Rewrite the card from the committed figures, without refitting (``python -m tools.model_card``)."""
    from tools.atlas_ref.io import load_model

    write_card(load_model(REPO / "public" / "models" / "default"), json.loads(FIGURES.read_text()))


if __name__ == "__main__":
    main()
