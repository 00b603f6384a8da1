"""Kernels and output codes of the MMR classifier (estimation.mmr): the linear and
polynomial input kernels, the centred one-hot output codes and their output kernel."""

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


def output_kernel(codes: np.ndarray) -> np.ndarray:
    """K_Y = codes codes^T of unit-norm output codes, with what is exact in theory made
    exact: a diagonal of 1 and, for two classes (phi(1) = -phi(0)), -1 off it. (Rounded,
    they differ from +-1 by an ulp, and the dual matrix's class blocks would be multiplied
    by that factor for nothing.)"""
    KY = codes @ codes.T
    np.fill_diagonal(KY, 1.0)
    if KY.shape[0] == 2:
        KY[0, 1] = KY[1, 0] = -1.0
    return KY
