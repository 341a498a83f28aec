"""Sparse view-factor matrices as scipy matrices: ``sparse_view_factor_matrix``."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Optional, Sequence

import numpy as np

from . import _lampyr


@dataclass
class SparseViewFactors:
    """A view-factor matrix kept sparse.

    ``matrix`` is a ``scipy.sparse.csr_matrix`` of F[i, j] from patch i to patch j (the entries at
    or below the threshold left out); ``areas`` in m²; ``row_sums`` Σ_j F_ij with the entries left
    out; ``dropped`` what the threshold left out of each row; ``estimated_error`` the estimated
    error of each row's sum (NaN for the sampling methods); ``sky_view_factor`` 1 − Σ_j F_ij (what
    each patch sees of no surface: the sky of an open scene); ``stats`` how the pairs were computed.
    """

    matrix: object
    areas: np.ndarray
    row_sums: np.ndarray
    dropped: np.ndarray
    estimated_error: np.ndarray
    stats: dict

    @property
    def sky_view_factor(self) -> np.ndarray:
        return np.clip(1.0 - self.row_sums, 0.0, None)


def sparse_view_factor_matrix(
    meshes: Sequence[object],
    patch_size: Optional[float] = None,
    method: str = "analytic",
    resolution: int = 256,
    samples: int = 16384,
    seed: int = 0,
    tolerance: Optional[float] = None,
    threshold: float = 0.0,
) -> SparseViewFactors:
    """The view-factor matrix between the patches of ``meshes`` as a scipy sparse matrix, never
    dense with the analytic method: each pair in full view to ``tolerance`` (the relative error
    allowed in each entry by the analytic method, in (0, 1), default 1e-9), the entries at or below ``threshold`` left out as they are
    found. Needs scipy (``pip install scipy``)."""
    try:
        import scipy.sparse
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError("sparse_view_factor_matrix returns a scipy matrix: pip install scipy") from e
    d = _lampyr.view_factor_matrix_sparse(
        list(meshes), patch_size, method, resolution, samples, seed, tolerance, threshold
    )
    n = d["n"]
    matrix = scipy.sparse.csr_matrix((d["data"], d["indices"], d["indptr"]), shape=(n, n))
    return SparseViewFactors(
        matrix=matrix,
        areas=d["areas"],
        row_sums=d["row_sums"],
        dropped=d["dropped"],
        estimated_error=d["estimated_error"],
        stats=dict(d["stats"]),
    )
