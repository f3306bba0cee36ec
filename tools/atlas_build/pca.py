"""Principal components, scaled so that coefficients are ~N(0, 1) over the training bodies."""
import numpy as np


def pca(data, count):
    """PCA of rows ``data`` [N, D]. Returns mean [D], components [count, D] scaled by their
    standard deviation, and the explained variance ratio of every component [min(N, D)].

    Uses the N x N Gram matrix (N bodies << D coordinates) for speed. Signs are fixed so that each
    component has a positive dot product with ``sign_reference(D)``, which makes builds reproducible:
    the earlier rule (largest-magnitude entry positive) flipped components whose two largest entries
    were near a tie of opposite sign when the BLAS thread count changed the float64 rounding."""
    mean = data.mean(axis=0)
    centred = data - mean
    gram = centred @ centred.T
    values, vectors = np.linalg.eigh(gram)
    order = np.argsort(values)[::-1]
    values, vectors = np.clip(values[order], 0.0, None), vectors[:, order]
    count = min(count, int(np.sum(values > values[0] * 1e-12)))
    directions = (vectors[:, :count].T @ centred) / np.sqrt(values[:count])[:, None]
    directions *= np.where(directions @ sign_reference(data.shape[1]) < 0, -1.0, 1.0)[:, None]
    std = np.sqrt(values[:count] / len(data))
    return mean, directions * std[:, None], values / values.sum()


def sign_reference(size):
    """[size] a fixed dense vector with no structure a component could be orthogonal to by symmetry
    (a unit-norm component's dot product with it is ~N(0, 1/3), far from 0 compared with rounding)."""
    return np.cos(np.arange(size) * 2.399963229728653 + 0.5)


def project(data, mean, components):
    """Least-squares coefficients [N, K] of rows ``data`` in the (scaled) components."""
    gram = components @ components.T
    return np.linalg.solve(gram, components @ (data - mean).T).T
