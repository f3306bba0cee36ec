"""Sample MakeHuman bodies: phenotype macro targets from anny's WHO-calibrated distribution
plus random local targets, returned as the model's mesh vertices and their rig joints."""
from dataclasses import dataclass

import numpy as np

from . import makehuman as mh
from . import phenotype as ph

FULL_VERTEX_COUNT = mh.FULL_VERTEX_COUNT
# Local targets: each left/right-symmetric change is switched on with this probability and
# drawn uniformly in ±LOCAL_AMPLITUDE (the targets' own range is ±1, which caricatures).
LOCAL_PROBABILITY = 0.2
LOCAL_AMPLITUDE = 0.5
ASYMMETRY_TOLERANCE = 0.05


@dataclass
class TargetBank:
    """Dense target offsets [T, 19158*3] (float32) with one label per row."""

    offsets: np.ndarray
    labels: list


def mirrored(offsets, mirror):
    """Offsets of the mirror-image change: x_i' = M x_{mirror(i)}, M = diag(-1, 1, 1)."""
    return offsets[mirror] * np.array([-1.0, 1.0, 1.0])


def local_bank(root, mirror):
    """Local change pairs grouped into symmetric 'changes': a left/right pair moves together,
    a midline change must be its own mirror image (lateral shifts such as head-trans-out are
    left out: they would make the surface basis lopsided)."""
    pairs = ph.local_pairs(root)
    by_label = {label: (pos, neg) for pos, neg, label in pairs}
    changes, rows, labels = [], [], []
    for pos, neg, label in pairs:
        if label.startswith("r-"):
            continue
        twin = "r-" + label[2:] if label.startswith("l-") else None
        members = [label] + ([twin] if twin in by_label else [])
        loaded = [(mh.load_target(by_label[m][0], FULL_VERTEX_COUNT),
                   mh.load_target(by_label[m][1], FULL_VERTEX_COUNT)) for m in members]
        if twin is None:
            p = loaded[0][0]
            if np.abs(p - mirrored(p, mirror)).max() > ASYMMETRY_TOLERANCE * np.abs(p).max():
                continue
        change = []
        for m, (p, n) in zip(members, loaded):
            change.append((len(rows), len(rows) + 1))
            rows += [p.reshape(-1), n.reshape(-1)]
            labels += [f"{m}", f"{m}:neg"]
        changes.append(change)
    return TargetBank(np.asarray(rows, dtype=np.float32), labels), changes


def local_weights(rng, count, changes, rows):
    """[count, rows] relu(±v) weights of the local target rows for random symmetric changes."""
    w = np.zeros((count, rows))
    for change in changes:
        on = rng.uniform(size=count) < LOCAL_PROBABILITY
        v = np.where(on, rng.uniform(-LOCAL_AMPLITUDE, LOCAL_AMPLITUDE, size=count), 0.0)
        for pos, neg in change:
            w[:, pos] = np.maximum(v, 0.0)
            w[:, neg] = np.maximum(-v, 0.0)
    return w


def macro_bank(root, catalog, used, template):
    rows = [ph.load_macro_offsets(catalog[k], template).reshape(-1) for k in used]
    return TargetBank(np.asarray(rows, dtype=np.float32), [str(catalog[k].path.name) for k in used])


class BodySampler:
    """Draws bodies; ``sample`` returns full hm08 vertex arrays [N, 19158, 3] (float64)."""

    def __init__(self, root, min_age_years=18.0, max_age_years=80.0):
        self.root = root
        self.base = mh.load_base_mesh(root)
        self.mirror = mh.load_mirror(root)
        self.catalog = ph.macro_catalog(root)
        self.distribution = ph.PhenotypeDistribution(root, min_age_years, max_age_years)
        self.local, self.changes = local_bank(root, self.mirror)
        self._macro = None

    def draw_parameters(self, rng, count):
        phen = self.distribution.sample(rng, count)
        macro_w = ph.macro_weights(self.catalog, phen)
        local_w = local_weights(rng, count, self.changes, len(self.local.labels))
        return phen, macro_w, local_w

    def prepare(self, macro_w):
        """Load once every macro target that any drawn body uses."""
        used = np.flatnonzero(np.abs(macro_w).max(axis=0) > 0)
        self._macro = (used, macro_bank(self.root, self.catalog, used, self.base.vertices))

    def vertices(self, macro_w, local_w):
        used, bank = self._macro
        if np.abs(np.delete(macro_w, used, axis=1)).max(initial=0.0) > 0:
            raise ValueError("a body uses a macro target that prepare() did not load")
        offsets = macro_w[:, used].astype(np.float32) @ bank.offsets
        offsets += local_w.astype(np.float32) @ self.local.offsets
        return self.base.vertices[None] + offsets.reshape(len(macro_w), -1, 3).astype(np.float64)
