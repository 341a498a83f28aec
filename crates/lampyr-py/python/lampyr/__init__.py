"""lampyr: how light leaves a lamp of any shape and lands on the surfaces around it.

Meshes in metres (``Mesh.load`` reads OBJ, STL, PLY, glTF/GLB and 3DS), form factors between
points, meshes and patches with every triangle occluding (``view_factor``,
``point_form_factors``, ``view_factor_matrix``), and the closed-form catalogue (``validate``).

Form factors are dimensionless: F_ij = (1/A_i) ∫∫ cosθ_i cosθ_j V / (π r²) dA_j dA_i.
"""

from .errors import FileError, LampyrError, MeshError, ParameterError, PhotometryError, SceneError
from ._lampyr import (
    Mesh,
    __version__,
    box_mesh,
    cylinder,
    disk,
    geodesic_sphere,
    point_form_factors,
    rectangle,
    validate,
    view_factor,
    view_factor_matrix,
)

METHODS = ("analytic", "hemicube", "cubic-tetrahedron", "hemisphere", "pixel-count")

__all__ = [
    "FileError",
    "LampyrError",
    "METHODS",
    "Mesh",
    "MeshError",
    "ParameterError",
    "PhotometryError",
    "SceneError",
    "__version__",
    "box_mesh",
    "cylinder",
    "disk",
    "geodesic_sphere",
    "point_form_factors",
    "rectangle",
    "validate",
    "view_factor",
    "view_factor_matrix",
]
