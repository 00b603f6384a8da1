"""Input and output maps of the MMR classifier (estimation.mmr): views, row normalisation,
the linear / polynomial kernels and the output codes."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

View = slice | Sequence[int] | np.ndarray


def view_indices(views: Sequence[View] | None, n_features: int) -> list[np.ndarray]:
    """Column index arrays of each view (default: one view with every column)."""
    if views is None:
        return [np.arange(n_features)]
    if isinstance(views, slice | np.ndarray) or len(views) == 0:
        raise ValueError("views must be a non-empty list of slices or index arrays")
    out = []
    for k, v in enumerate(views):
        if isinstance(v, slice):
            idx = np.arange(n_features)[v]
        else:
            idx = np.asarray(v)
            if idx.ndim != 1 or not np.issubdtype(idx.dtype, np.integer):
                raise ValueError(f"view {k} must be a slice or a 1-D array of column indices")
            if idx.size and (idx.min() < -n_features or idx.max() >= n_features):
                raise ValueError(f"view {k} indexes a column outside 0..{n_features - 1}")
            idx = np.arange(n_features)[idx]
        if idx.size == 0:
            raise ValueError(f"view {k} selects no column of the {n_features} features")
        out.append(idx)
    return out


def normalise_rows(Z: np.ndarray) -> np.ndarray:
    """Scale every row to unit L2 norm; all-zero rows stay zero."""
    norm = np.linalg.norm(Z, axis=1, keepdims=True)
    return Z / np.where(norm > 1e-12, norm, 1.0)


def dot_kernel(kernel: str, A: np.ndarray, B: np.ndarray, degree: int, coef0: float,
                cosine: bool) -> np.ndarray:
    """Linear or polynomial kernel between the rows of A and B. ``cosine``: normalised in
    feature space to K(x, x) = 1; otherwise the polynomial is divided by (1 + coef0)^degree
    (its value for a unit row with itself)."""
    dot = A @ B.T
    if not cosine:
        if kernel == "polynomial":
            dot = ((dot + coef0) / (1.0 + coef0)) ** degree
        return dot
    da = np.einsum("ij,ij->i", A, A)
    db = np.einsum("ij,ij->i", B, B)
    if kernel == "polynomial":
        dot, da, db = (dot + coef0) ** degree, (da + coef0) ** degree, (db + coef0) ** degree
    scale = np.sqrt(np.outer(da, db))
    return dot / np.where(scale > 1e-12, scale, 1.0)


def output_codes(n_classes: int, frequencies: np.ndarray) -> np.ndarray:
    """Centred, L2-normalised one-hot code of every class (row c is phi(class c))."""
    codes = np.eye(n_classes) - frequencies[None, :]
    return normalise_rows(codes)


def lift_rows(Z: np.ndarray, height: float) -> np.ndarray:
    """Rows [z, height] scaled to unit L2 norm: the inverse-stereographic-like lift of the
    (scaled) rows onto the unit sphere of one more dimension. Unlike plain projection it
    keeps each row's norm (as the angle to the pole): rows far shorter than ``height`` land
    near the pole, rows far longer near the equator, in their own direction."""
    out = np.empty((Z.shape[0], Z.shape[1] + 1))
    out[:, :-1] = Z
    out[:, -1] = height
    out /= np.sqrt(np.einsum("ij,ij->i", out, out))[:, None]
    return out
