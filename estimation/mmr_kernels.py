"""Kernels and output codes of the MMR classifier (estimation.mmr): the linear and
polynomial input kernels, the centred one-hot output codes."""

from __future__ import annotations

import numpy as np

from estimation.mmr_inputs import normalise_rows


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

