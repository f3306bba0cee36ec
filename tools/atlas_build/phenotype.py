"""MakeHuman macro/local targets and anny's WHO-calibrated phenotype distribution, in numpy.

Re-implements (without torch) what ``anny/models/phenotype.py``, ``anny/models/full_model.py``
(``load_macrodetails``, ``load_all_blendshapes``) and ``anny/shape_distribution.py`` do:
each macro target is weighted by the product of the piecewise-linear interpolation
coefficients of the phenotype values it is keyed by (e.g. female x young x maxmuscle x
averageweight), and local targets come in (positive, negative) pairs weighted by relu(±v).
"""
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import makehuman as mh
from .torch_state import load_state_dict

VARIATIONS = {
    "race": ["african", "asian", "caucasian"],
    "gender": ["male", "female"],
    "age": ["newborn", "baby", "child", "young", "old"],
    "muscle": ["minmuscle", "averagemuscle", "maxmuscle"],
    "weight": ["minweight", "averageweight", "maxweight"],
    "height": ["minheight", "maxheight"],
    "proportions": ["idealproportions", "uncommonproportions"],
    "cupsize": ["mincup", "averagecup", "maxcup"],
    "firmness": ["minfirmness", "averagefirmness", "maxfirmness"],
}
INTERPOLATED = ["gender", "age", "muscle", "weight", "height", "proportions", "cupsize", "firmness"]
# anny's anchors: age spans [-1/3, 1] so that 0 is "baby" and 2/3 is "young" (25 years).
ANCHORS = {k: np.linspace(0.0, 1.0, len(VARIATIONS[k])) for k in INTERPOLATED}
ANCHORS["age"] = np.linspace(-1.0 / 3.0, 1.0, 5)
# anny: newborns are baby targets shrunk about the origin by these per-axis factors (its
# axes are Z-up; ours are Y-up, so its (x, y, z) factors become (x, z, y) here).
NEWBORN_SCALING = np.array([0.922, 0.75, 0.922])
NEWBORN_NORMALISER = 3.0


@dataclass(frozen=True)
class MacroTarget:
    """One macro target file and the phenotype variations whose weights multiply it."""

    path: Path
    keys: tuple
    newborn: bool


def interpolation_coefficients(values, anchors):
    """[N, len(anchors)] hat-function weights of ``values`` (clamped to the anchor range)."""
    values = np.clip(values, anchors[0], anchors[-1])
    upper = np.clip(np.searchsorted(anchors, values, side="left"), 1, len(anchors) - 1)
    alpha = (values - anchors[upper - 1]) / (anchors[upper] - anchors[upper - 1])
    coeffs = np.zeros((len(values), len(anchors)))
    rows = np.arange(len(values))
    coeffs[rows, upper - 1] = 1.0 - alpha
    coeffs[rows, upper] = alpha
    return coeffs


def macro_catalog(root):
    """All macro targets in anny's order (universal, race, height, proportions, breast)."""
    base = mh.mpfb_dir(root) / "targets"
    md = base / "macrodetails"
    v = VARIATIONS
    out = []

    def add(path, keys):
        newborn = "newborn" in keys
        path = Path(str(path).replace("-newborn", "-baby"))
        if path.exists():
            out.append(MacroTarget(path, tuple(keys), newborn))

    for g in v["gender"]:
        for a in v["age"]:
            for m in v["muscle"]:
                for w in v["weight"]:
                    add(md / f"universal-{g}-{a}-{m}-{w}.target.gz", (g, a, m, w))
    for r in v["race"]:
        for g in v["gender"]:
            for a in v["age"]:
                add(md / f"{r}-{g}-{a}.target.gz", (r, g, a))
    for g in v["gender"]:
        for a in v["age"]:
            for m in v["muscle"]:
                for w in v["weight"]:
                    for h in v["height"]:
                        add(md / "height" / f"{g}-{a}-{m}-{w}-{h}.target.gz", (g, a, m, w, h))
    for g in v["gender"]:
        for a in v["age"][2:]:
            for m in v["muscle"]:
                for w in v["weight"]:
                    for p in v["proportions"]:
                        add(md / "proportions" / f"{g}-{a}-{m}-{w}-{p}.target.gz", (g, a, m, w, p))
    for a in v["age"]:
        for m in v["muscle"]:
            for w in v["weight"]:
                for c in v["cupsize"]:
                    for f in v["firmness"]:
                        add(base / "breast" / f"female-{a}-{m}-{w}-{c}-{f}.target.gz",
                            ("female", a, m, w, c, f))
    return out


def variation_weights(phenotypes):
    """Variation name -> [N] weight, from a dict of [N] phenotype values in [0, 1]."""
    weights = {}
    for label in INTERPOLATED:
        coeffs = interpolation_coefficients(np.asarray(phenotypes[label], float), ANCHORS[label])
        for i, key in enumerate(VARIATIONS[label]):
            weights[key] = coeffs[:, i]
    race = np.stack([np.asarray(phenotypes[r], float) for r in VARIATIONS["race"]], axis=1)
    race = race / race.sum(axis=1, keepdims=True)
    for i, key in enumerate(VARIATIONS["race"]):
        weights[key] = race[:, i]
    return weights


def macro_weights(catalog, phenotypes):
    """[N, len(catalog)] weight of every macro target for each body."""
    w = variation_weights(phenotypes)
    return np.stack([np.prod([w[k] for k in t.keys], axis=0) for t in catalog], axis=1)


def load_macro_offsets(target, template):
    """[V,3] offsets of a macro target, with anny's newborn shrink applied when needed."""
    offsets = mh.load_target(target.path, len(template))
    if target.newborn:
        offsets = NEWBORN_SCALING * offsets + (NEWBORN_SCALING - 1) / NEWBORN_NORMALISER * template
    return offsets


def local_pairs(root):
    """(positive path, negative path, label) of every local change pair anny exposes by
    default: all categories of ``targets/target.json`` except genitals and nipples."""
    base = mh.mpfb_dir(root) / "targets"
    with open(base / "target.json") as f:
        meta = json.load(f)
    pairs = []
    for group, entry in meta.items():
        if group == "genitals":
            continue
        for category in entry["categories"]:
            opposites = category.get("opposites")
            if not opposites:
                continue
            for side in ("left", "right", "unsided"):
                pos, neg = opposites[f"positive-{side}"], opposites[f"negative-{side}"]
                if pos and neg and "nipple" not in pos:
                    pairs.append((base / group / f"{pos}.target.gz",
                                  base / group / f"{neg}.target.gz", pos))
    return pairs


class PhenotypeDistribution:
    """anny's ``SimpleShapeDistribution``: a morphological age (years) mapped to anny's age
    axis, a uniform gender, and age-conditioned Beta laws for height, weight, muscle and
    proportions calibrated by anny on WHO growth data (per sex, chosen by gender <= 0.5)."""

    def __init__(self, root, min_age_years, max_age_years):
        calib = mh.mpfb_dir(root).parent / "shape_calibration"
        self.boys = load_state_dict(calib / "boys.pth")
        self.girls = load_state_dict(calib / "girls.pth")
        mapping = self.boys["morphological_age_mapping"]
        self.age_years = mapping["morphological_age_anchors"]
        self.age_anny = mapping["anny_age_anchors"]
        self.age_range = (min_age_years, max_age_years)

    def _beta(self, rng, table, age):
        alpha = np.interp(age, table["age_anchors"], table["alpha_anchors"])
        beta = np.interp(age, table["age_anchors"], table["beta_anchors"])
        return rng.beta(alpha, beta)

    def sample(self, rng, count):
        """Dict of [count] phenotype values (anny's [0, 1] scales) and ages in years."""
        years = rng.uniform(*self.age_range, size=count)
        age = np.interp(years, self.age_years, self.age_anny)
        gender = rng.uniform(0.0, 1.0, size=count)
        out = {"age": age, "gender": gender, "years": years}
        for label in ("height", "weight", "muscle", "proportions"):
            key = f"conditional_{label}_distribution"
            boys = self._beta(rng, self.boys[key], age)
            girls = self._beta(rng, self.girls[key], age)
            out[label] = np.where(gender <= 0.5, boys, girls)
        for label in ("cupsize", "firmness", *VARIATIONS["race"]):
            out[label] = rng.uniform(0.0, 1.0, size=count)
        return out
