"""Principal components, scaled so that coefficients are ~N(0, 1) over the training bodies."""
import numpy as np


def pca(data, count):
    """PCA of rows ``data`` [N, D]. Returns mean [D], components [count, D] scaled by their
    standard deviation, and the explained variance ratio of every component [min(N, D)].

    Uses the N x N Gram matrix (N bodies << D coordinates) for speed; signs are fixed so that
    each component's largest-magnitude entry is positive, which makes builds reproducible."""
    mean = data.mean(axis=0)
    centred = data - mean
    gram = centred @ centred.T
    values, vectors = np.linalg.eigh(gram)
    order = np.argsort(values)[::-1]
    values, vectors = np.clip(values[order], 0.0, None), vectors[:, order]
    count = min(count, int(np.sum(values > values[0] * 1e-12)))
    directions = (vectors[:, :count].T @ centred) / np.sqrt(values[:count])[:, None]
    peak = np.argmax(np.abs(directions), axis=1)
    directions *= np.sign(directions[np.arange(count), peak])[:, None]
    std = np.sqrt(values[:count] / len(data))
    return mean, directions * std[:, None], values / values.sum()


def project(data, mean, components):
    """Least-squares coefficients [N, K] of rows ``data`` in the (scaled) components."""
    gram = components @ components.T
    return np.linalg.solve(gram, components @ (data - mean).T).T
