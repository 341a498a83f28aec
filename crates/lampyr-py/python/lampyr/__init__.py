"""lampyr: how light leaves a lamp of any shape and lands on the surfaces around it.

- Meshes in metres: ``Mesh.load`` (OBJ, STL, PLY, glTF/GLB, 3DS), primitives, and the parametric
  lamps of ``lampyr lamp`` (``Lamp``, ``spiral_lamp``, ``u_tube_lamp``, ``straight_tube``,
  ``globe_lamp``).
- Form factors with every triangle occluding: ``view_factor``, ``point_form_factors``,
  ``view_factor_matrix`` (dense, numpy) and ``sparse_view_factor_matrix`` (scipy, to a tolerance
  and a threshold); the closed-form catalogue ``validate``.
  F_ij = (1/A_i) ∫∫ cosθ_i cosθ_j V / (π r²) dA_j dA_i (dimensionless).
- Light from lamps: ``illuminance`` (lx) at arrays of points, E = Σ_t M_t F_t + Σ_s I_s cos θ / d²;
  ``self_interception`` (the lamp's escape efficiency), ``intensity_distribution`` (I(C, γ), cd),
  ``photometric_distance`` (m), ``PointSource``.
- Photometric files: ``IesFile`` (LM-63), ``LdtFile`` (EULUMDAT), ``read_photometry``,
  ``write_photometry``, ``IntensityDistribution``; IES TM-25 ray files: ``lamp_rays`` (the rays
  that leave a lamp), ``read_rayfile``, ``write_rayfile`` → ``RayFile`` (numpy arrays).
- Glare: ``ugr_table`` (a luminaire's UGR table, CIE 190); observers' UGR in ``Report.observers``.
- Scenes and the main job: ``load_scene``, ``parse_scene``, ``default_scene``, ``run`` → ``Report``.
- Design studies: ``sweep`` (a study file's variants) and ``batch`` (many scene files), on every
  core or on a Dask cluster (``client=``, ``pip install 'lampyr[dask]'``) → ``SweepResult``.
- Plots with matplotlib: ``lampyr.plot`` (``pip install 'lampyr[plot]'``).

Units: m, m², lm, lx, cd, cd/m², lm/m²; angles in degrees. Long calls release the GIL, run in
parallel, show progress on stderr when it is a terminal (``progress=True`` or ``False`` to choose)
and stop on Ctrl-C (KeyboardInterrupt).
"""

from .errors import (
    FileError,
    InternalError,
    LampyrError,
    MeshError,
    ParameterError,
    PhotometryError,
    SceneError,
    SolverError,
    DeviceError,
)
from ._lampyr import (
    DEFAULT_SCENE_TOML,
    DistanceCurve,
    IesFile,
    IntensityDistribution,
    Interception,
    Lamp,
    LampReport,
    LdtFile,
    Mesh,
    PhotometricDistance,
    PointSource,
    RayFile,
    ReceiverReport,
    Report,
    Scene,
    SweepPlan,
    __version__,
    box_mesh,
    cylinder,
    default_scene,
    disk,
    geodesic_sphere,
    illuminance,
    intensity_distribution,
    lamp_rays,
    load_scene,
    object_area,
    parse_scene,
    photometric_distance,
    point_form_factors,
    read_photometry,
    read_rayfile,
    rectangle,
    run,
    self_interception,
    ugr_table,
    validate,
    view_factor,
    view_factor_matrix,
    write_photometry,
    write_rayfile,
)
from ._matrix import SparseViewFactors, sparse_view_factor_matrix
from .grid import Grid, grid
from ._sweep import SweepResult, batch, sweep
from .lamps import globe_lamp, spiral_lamp, straight_tube, u_tube_lamp

#: Form-factor methods of ``view_factor``, ``point_form_factors`` and ``view_factor_matrix``.
METHODS = ("analytic", "hemicube", "cubic-tetrahedron", "hemisphere", "pixel-count")
#: Methods of ``illuminance`` and ``photometric_distance``.
ILLUMINANCE_METHODS = ("auto", "focused", "analytic", "hemicube", "cubic-tetrahedron", "hemisphere")
#: Lamp kinds of ``Lamp``.
LAMP_KINDS = ("spiral", "u-tube", "straight", "globe")

__all__ = [
    "DEFAULT_SCENE_TOML",
    "DistanceCurve",
    "FileError",
    "Grid",
    "ILLUMINANCE_METHODS",
    "IesFile",
    "IntensityDistribution",
    "Interception",
    "InternalError",
    "LAMP_KINDS",
    "Lamp",
    "LampReport",
    "LampyrError",
    "LdtFile",
    "METHODS",
    "Mesh",
    "MeshError",
    "ParameterError",
    "PhotometricDistance",
    "PhotometryError",
    "PointSource",
    "RayFile",
    "ReceiverReport",
    "Report",
    "Scene",
    "SweepPlan",
    "SweepResult",
    "SceneError",
    "SolverError",
    "DeviceError",
    "__version__",
    "batch",
    "box_mesh",
    "cylinder",
    "default_scene",
    "disk",
    "geodesic_sphere",
    "globe_lamp",
    "grid",
    "illuminance",
    "intensity_distribution",
    "lamp_rays",
    "load_scene",
    "object_area",
    "parse_scene",
    "photometric_distance",
    "point_form_factors",
    "read_photometry",
    "read_rayfile",
    "rectangle",
    "run",
    "self_interception",
    "spiral_lamp",
    "straight_tube",
    "sweep",
    "u_tube_lamp",
    "ugr_table",
    "validate",
    "view_factor",
    "view_factor_matrix",
    "sparse_view_factor_matrix",
    "SparseViewFactors",
    "write_photometry",
    "write_rayfile",
]
