"""Independent measurements of the skeleton/surface decoupling of a built model (issue 11, items 1-3).

    tools/.venv/bin/python -m tools.atlas_check [--model DIR] [--bodies N] [--ultra-bodies N]
        [--levels base,ultra] [--seed S] [--json OUT]

Evaluates a model folder (default ``public/models/default``) with the plain reference ``tools/atlas_ref``
only, never with the pipeline that builds it (``tools/atlas_build``, ``tools/atlas_learn``), and prints
each figure beside its goal:

1. ``span``: the fraction of the surface basis' variance that lies in the span of the skeletal
   attributes' rest-pose vertex fields at the mean body (goal ≤ 5 %), with a random field as the control
   (expected: rank / dimension). Also, per attribute, how much of its field the surface basis reproduces.
2. ``measures``: each surface component alone at ±2.5σ; the change of stature, arm span, inseam and
   shoulder width measured on the mesh (definitions in ``measures``; goal: none above 2 mm).
3. ``folds``: quads turned inside out by skeleton edits (definition in ``folds``; goal 0) for skeleton-prior
   bodies, each attribute alone at its min and max, all at min and all at max, at ``base`` and ``ultra``.
4. ``midline``: pose correctives of a lateral joint, at points of its limits, that move vertices more than
   5 cm on the other side of the midline (goal ≤ 1 mm), with each corrective group's share.

Each measurement is a pure function of arrays (unit-tested on synthetic cases in
``tools/tests/test_atlas_check.py``) wrapped by a ``measure_*`` function of a loaded model.
"""
