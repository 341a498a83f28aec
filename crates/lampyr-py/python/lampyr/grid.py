"""Rectangular grids of receiver points, laid out as scene files lay out a ``grid`` receiver."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np

from .errors import ParameterError


@dataclass(frozen=True)
class Grid:
    """``nx`` × ``ny`` cells of a rectangle of ``size`` (m) centred on ``centre``, measured at the
    cell centres on the side ``normal`` faces. Point ``i + nx·j`` is the centre of cell (i, j):
    ``centre + ((i + ½)/nx − ½)·size[0]·u_axis + ((j + ½)/ny − ½)·size[1]·v_axis`` with
    ``v_axis = normal × u_axis``."""

    centre: np.ndarray
    u_axis: np.ndarray
    v_axis: np.ndarray
    normal: np.ndarray
    size: tuple
    nx: int
    ny: int

    @property
    def u(self) -> np.ndarray:
        """Cell centres along u_axis from the centre, (nx,) m."""
        return ((np.arange(self.nx) + 0.5) / self.nx - 0.5) * self.size[0]

    @property
    def v(self) -> np.ndarray:
        """Cell centres along v_axis from the centre, (ny,) m."""
        return ((np.arange(self.ny) + 0.5) / self.ny - 0.5) * self.size[1]

    @property
    def points(self) -> np.ndarray:
        """The cell centres, (nx·ny, 3) m, i fastest."""
        uu, vv = np.meshgrid(self.u, self.v)
        return self.centre + uu.reshape(-1, 1) * self.u_axis + vv.reshape(-1, 1) * self.v_axis

    @property
    def normals(self) -> np.ndarray:
        """The unit normal at every point, (nx·ny, 3)."""
        return np.tile(self.normal, (self.nx * self.ny, 1))

    @property
    def cell_area(self) -> float:
        """Area of one cell, m²."""
        return self.size[0] * self.size[1] / (self.nx * self.ny)

    def reshape(self, values) -> np.ndarray:
        """Values of the points as an (ny, nx) array: ``[j, i]`` is cell (i, j)."""
        values = np.asarray(values)
        if values.shape[0] != self.nx * self.ny:
            raise ParameterError(f"{self.nx * self.ny} values needed (one a cell), got {values.shape[0]}")
        return values.reshape(self.ny, self.nx, *values.shape[1:])


def grid(
    centre: Sequence[float] = (0.0, 0.0, 0.0),
    size: Sequence[float] = (1.0, 1.0),
    cells: Sequence[int] = (10, 10),
    normal: Sequence[float] = (0.0, 0.0, 1.0),
    u_axis: Sequence[float] | None = None,
) -> Grid:
    """A grid of ``cells`` = (nx, ny) cells over a ``size`` = (width, height) m rectangle centred on
    ``centre`` (m), facing ``normal``. ``u_axis`` (along the width) is made perpendicular to the
    normal; it defaults to +x so projected, or +y for a normal along x, as a scene file's grid
    receiver takes it."""
    normal = np.asarray(normal, dtype=float)
    length = np.linalg.norm(normal)
    if normal.shape != (3,) or not np.isfinite(length) or length == 0:
        raise ParameterError(f"normal must be a non-zero 3-vector, got {normal!r}")
    normal = normal / length
    if u_axis is None:
        x = np.array([1.0, 0.0, 0.0])
        along_x = np.linalg.norm(x - normal * normal.dot(x)) <= 1e-6
        u_axis = (0.0, 1.0, 0.0) if along_x else (1.0, 0.0, 0.0)
    u = np.asarray(u_axis, dtype=float)
    u = u - normal * u.dot(normal)
    if np.linalg.norm(u) < 1e-12:
        raise ParameterError(f"u_axis {u_axis!r} is parallel to the normal")
    u = u / np.linalg.norm(u)
    nx, ny = (int(c) for c in cells)
    if nx < 1 or ny < 1:
        raise ParameterError(f"cells must be positive, got {tuple(cells)!r}")
    width, height = (float(s) for s in size)
    if not (width > 0 and height > 0):
        raise ParameterError(f"size must be positive, got {tuple(size)!r}")
    centre = np.asarray(centre, dtype=float)
    return Grid(centre, u, np.cross(normal, u), normal, (width, height), nx, ny)


__all__ = ["Grid", "grid"]
