"""Type stubs of the native module. Units: m, m², lm, lx, cd, cd/m², lm/m²; angles in degrees."""

from os import PathLike
from typing import Callable, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str
DEFAULT_SCENE_TOML: str

_Path = Union[str, PathLike[str]]
_Vec3 = Tuple[float, float, float]
_Floats = npt.NDArray[np.float64]
#: True: tqdm if installed, else a bar on stderr; None (the default): that on a terminal, else none;
#: False: none; or progress(stage, done, total).
#: Reflectance and transmittance None mean 0.
_Progress = Union[bool, None, Callable[[str, int, int], object]]

# Meshes ----------------------------------------------------------------------------------------

class Mesh:
    """A triangle mesh: vertices in metres, triangles counter-clockwise about their front normals,
    with the objects and materials of the file it came from."""

    def __init__(self, vertices: npt.ArrayLike, triangles: npt.ArrayLike, name: str = "mesh") -> None: ...
    @staticmethod
    def load(path: _Path, unit: str = "m") -> "Mesh":
        """Reads OBJ, STL, PLY, glTF/GLB or 3DS in `unit` ("mm", "cm", "m", "in")."""
    def save(self, path: _Path) -> None:
        """Writes OBJ, PLY, STL or 3DS by the extension."""
    @property
    def vertices(self) -> _Floats:
        """(N, 3) positions, m."""
    @property
    def triangles(self) -> npt.NDArray[np.uint32]:
        """(M, 3) vertex indices."""
    @property
    def centroids(self) -> _Floats:
        """(M, 3) triangle centroids, m."""
    @property
    def normals(self) -> _Floats:
        """(M, 3) unit front normals."""
    @property
    def triangle_areas(self) -> _Floats:
        """(M,) triangle areas, m²."""
    @property
    def triangle_objects(self) -> npt.NDArray[np.uint32]:
        """(M,) index of each triangle's object in `objects`."""
    @property
    def objects(self) -> list[str]: ...
    @property
    def materials(self) -> list[str]: ...
    @property
    def warnings(self) -> list[str]: ...
    @property
    def name(self) -> str: ...
    @property
    def area(self) -> float:
        """Total front area, m²."""
    @property
    def bounds(self) -> Tuple[_Vec3, _Vec3]:
        """((xmin, ymin, zmin), (xmax, ymax, zmax)), m."""
    def select_objects(self, names: Sequence[str]) -> "Mesh": ...
    def flipped(self) -> "Mesh": ...
    def translated(self, offset: _Vec3) -> "Mesh": ...
    def transformed(
        self, *, scale: float = 1.0, rotate_deg: _Vec3 = (0.0, 0.0, 0.0), translate_m: _Vec3 = (0.0, 0.0, 0.0)
    ) -> "Mesh":
        """Scaled, turned about x then y then z (degrees), then moved (m): a scene file's transform."""
    def merged(self, others: Sequence["Mesh"]) -> "Mesh": ...
    def __len__(self) -> int: ...

def rectangle(width: float, height: float, nx: int = 1, ny: int = 1) -> Mesh: ...
def disk(radius: float, rings: int = 8, segments: int = 64) -> Mesh: ...
def geodesic_sphere(radius: float, subdivisions: int = 8) -> Mesh: ...
def cylinder(radius: float, length: float, segments: int = 64, rings: int = 8, capped: bool = True) -> Mesh: ...
def box_mesh(size: _Vec3, cells: Tuple[int, int, int] = (1, 1, 1), inward: bool = False) -> Mesh: ...
def object_area(mesh: Mesh, name: str) -> float:
    """Area of object `name`, m² (0 without it)."""

# Lamps -----------------------------------------------------------------------------------------

class Lamp:
    """A parametric lamp of `lampyr lamp`: options in mm, the mesh in m."""

    def __init__(
        self,
        kind: str,
        preset: Optional[str] = None,
        *,
        tube_diameter_mm: Optional[float] = None,
        t_number: Optional[float] = None,
        coil_diameter_mm: Optional[float] = None,
        pitch_mm: Optional[float] = None,
        turns: Optional[float] = None,
        winding: Optional[str] = None,
        leg_length_mm: Optional[float] = None,
        bend_radius_mm: Optional[float] = None,
        limbs: Optional[int] = None,
        limb_length_mm: Optional[float] = None,
        limb_spacing_mm: Optional[float] = None,
        layout: Optional[str] = None,
        bridge_height_mm: Optional[float] = None,
        bridge_bend_radius_mm: Optional[float] = None,
        length_mm: Optional[float] = None,
        diameter_mm: Optional[float] = None,
        base: Optional[bool] = None,
        base_diameter_mm: Optional[float] = None,
        base_gap_mm: Optional[float] = None,
        segments_around: Optional[int] = None,
        segments_along: Optional[int] = None,
        edge_length_mm: Optional[float] = None,
    ) -> None: ...
    @staticmethod
    def presets(kind: str) -> list[str]: ...
    def mesh(self) -> Mesh: ...
    @property
    def kind(self) -> str: ...
    @property
    def preset(self) -> Optional[str]: ...
    @property
    def emitter_object(self) -> str: ...
    @property
    def emitter_area_m2(self) -> float:
        """2π r L of a tube, 4π R² of a globe (the exact shape), m²."""
    @property
    def nominal_flux_lm(self) -> Optional[float]: ...
    @property
    def parameters(self) -> dict: ...

# Form factors ----------------------------------------------------------------------------------

def view_factor(
    from_mesh: Mesh,
    to_mesh: Mesh,
    blockers: Sequence[Mesh] = ...,
    method: str = "analytic",
    resolution: int = 256,
    samples: int = 16384,
    seed: int = 0,
    source_subdivision: Optional[int] = None,
) -> float:
    """F from `from_mesh` to `to_mesh`, averaged over from_mesh's front area (dimensionless)."""
def point_form_factors(
    points: npt.ArrayLike,
    normals: npt.ArrayLike,
    to_mesh: Mesh,
    blockers: Sequence[Mesh] = ...,
    method: str = "analytic",
    resolution: int = 256,
    samples: int = 16384,
    seed: int = 0,
) -> _Floats:
    """F_{dA→mesh} at each point; times the exitance M (lm/m²) it is the illuminance in lx."""
def view_factor_matrix(
    meshes: Sequence[Mesh],
    patch_size: Optional[float] = None,
    method: str = "analytic",
    resolution: int = 256,
    samples: int = 16384,
    seed: int = 0,
    tolerance: Optional[float] = None,
) -> Tuple[_Floats, _Floats]:
    """(F, areas): F[i, j] from patch i to patch j; areas in m²."""
def view_factor_matrix_sparse(
    meshes: Sequence[Mesh],
    patch_size: Optional[float] = None,
    method: str = "analytic",
    resolution: int = 256,
    samples: int = 16384,
    seed: int = 0,
    tolerance: Optional[float] = None,
    threshold: float = 0.0,
) -> dict:
    """data, indices, indptr (CSR), areas, row_sums, dropped, estimated_error, n, stats."""
def validate(methods: Optional[Sequence[str]] = None) -> list[dict]: ...

# Light from lamps ------------------------------------------------------------------------------

class PointSource:
    """E = I(ω) cos θ / d² where nothing blocks the segment to it."""

    def __init__(
        self,
        position: _Vec3,
        intensity_cd: Optional[float] = None,
        *,
        distribution: Optional["IntensityDistribution"] = None,
        photometry: Optional[_Path] = None,
        flux_lm: Optional[float] = None,
        rotate_deg: _Vec3 = (0.0, 0.0, 0.0),
        name: str = "point source",
    ) -> None: ...
    @property
    def position(self) -> _Vec3: ...
    @property
    def distribution(self) -> "IntensityDistribution": ...
    @property
    def flux_lm(self) -> float: ...
    @property
    def rotation(self) -> _Floats:
        """(3, 3) rotation from the photometric frame into the world."""
    @property
    def name(self) -> str: ...

def illuminance(
    points: npt.ArrayLike,
    normals: npt.ArrayLike,
    emitter: Optional[Mesh] = None,
    *,
    flux_lm: Optional[float] = None,
    exitance: Union[float, npt.ArrayLike, None] = None,
    luminance: Optional[float] = None,
    emit_objects: Optional[Sequence[str]] = None,
    reflectance: Union[float, npt.ArrayLike, None] = None,
    transmittance: Union[float, npt.ArrayLike, None] = None,
    blockers: Sequence[Mesh] = ...,
    point_sources: Sequence[PointSource] = ...,
    method: str = "auto",
    resolution: int = 384,
    samples: int = 16384,
    seed: int = 0,
    rays_per_patch: int = 4096,
    tolerance: float = 1e-3,
    quantity: str = "planar",
    facing: Optional[_Vec3] = None,
    with_error: bool = False,
    progress: _Progress = None,
) -> Union[_Floats, Tuple[_Floats, Optional[_Floats]]]:
    """E = Σ_t M_t F_t + Σ_s I_s cos θ / d² at each point, lx: an (N,) array."""

class Interception:
    """Self-interception and escape efficiency, per patch and in all."""

    @property
    def self_interception(self) -> float:
        """S = Σ Φ_p S_p / Σ Φ_p."""
    @property
    def geometric_escape_efficiency(self) -> float:
        """1 − S."""
    @property
    def escape_efficiency(self) -> float:
        """Φ_esc / Φ with reflectance and transmittance."""
    @property
    def emitted_flux_lm(self) -> float: ...
    @property
    def escaped_flux_lm(self) -> float: ...
    @property
    def absorbed_flux_lm(self) -> float: ...
    @property
    def patch_of_triangle(self) -> npt.NDArray[np.uint32]: ...
    @property
    def patch_area_m2(self) -> _Floats: ...
    @property
    def patch_self_interception(self) -> _Floats: ...
    @property
    def triangle_self_interception(self) -> _Floats: ...
    @property
    def exitance(self) -> _Floats:
        """B of each triangle after the interreflection, lm/m²."""
    @property
    def patches(self) -> int: ...
    @property
    def rays(self) -> int: ...
    @property
    def iterations(self) -> int: ...
    @property
    def residual(self) -> float: ...

def self_interception(
    emitter: Mesh,
    *,
    flux_lm: Optional[float] = None,
    exitance: Union[float, npt.ArrayLike, None] = None,
    luminance: Optional[float] = None,
    emit_objects: Optional[Sequence[str]] = None,
    reflectance: Union[float, npt.ArrayLike, None] = None,
    transmittance: Union[float, npt.ArrayLike, None] = None,
    rays_per_patch: int = 4096,
    patch_size: Optional[float] = None,
    seed: int = 0,
    tolerance: float = 1e-12,
    max_iterations: int = 10000,
    progress: _Progress = None,
) -> Interception: ...
def intensity_distribution(
    emitter: Mesh,
    *,
    flux_lm: Optional[float] = None,
    exitance: Union[float, npt.ArrayLike, None] = None,
    luminance: Optional[float] = None,
    emit_objects: Optional[Sequence[str]] = None,
    reflectance: Union[float, npt.ArrayLike, None] = None,
    transmittance: Union[float, npt.ArrayLike, None] = None,
    c_step: float = 5.0,
    gamma_step: float = 5.0,
    resolution: int = 384,
    rotate_deg: Optional[_Vec3] = None,
    rays_per_patch: int = 4096,
    seed: int = 0,
    tolerance: float = 1e-3,
    progress: _Progress = None,
) -> "IntensityDistribution":
    """I(C, γ) = Σ_t (M_t/π) A_t max(n_t·ω, 0) v_t(ω), cd."""

class DistanceCurve:
    @property
    def c_deg(self) -> float: ...
    @property
    def gamma_deg(self) -> float: ...
    @property
    def intensity_cd(self) -> float: ...
    @property
    def distance_m(self) -> _Floats: ...
    @property
    def near_field_lx(self) -> _Floats: ...
    @property
    def far_field_lx(self) -> _Floats: ...
    @property
    def photometric_distance_m(self) -> Optional[float]: ...
    @property
    def dark(self) -> bool: ...

class PhotometricDistance:
    @property
    def tolerance(self) -> float: ...
    @property
    def distance_m(self) -> Optional[float]: ...
    @property
    def curves(self) -> list[DistanceCurve]: ...

def photometric_distance(
    emitter: Mesh,
    *,
    flux_lm: Optional[float] = None,
    exitance: Union[float, npt.ArrayLike, None] = None,
    luminance: Optional[float] = None,
    emit_objects: Optional[Sequence[str]] = None,
    reflectance: Union[float, npt.ArrayLike, None] = None,
    transmittance: Union[float, npt.ArrayLike, None] = None,
    directions: Optional[Sequence[Tuple[float, float]]] = None,
    samples: int = 24,
    tolerance: float = 0.01,
    method: str = "auto",
    resolution: int = 384,
    rotate_deg: Optional[_Vec3] = None,
    rays_per_patch: int = 4096,
    seed: int = 0,
    progress: _Progress = None,
) -> PhotometricDistance: ...

# Photometry ------------------------------------------------------------------------------------

class IntensityDistribution:
    """I(C, γ) on a grid, cd; γ = 0 down (−z), C = 0 along +x, C = 90 along +y."""

    def __init__(
        self, c_angles: Sequence[float], gamma_angles: Sequence[float], values: npt.ArrayLike, symmetry: str = "none"
    ) -> None: ...
    @staticmethod
    def uniform(intensity_cd: float) -> "IntensityDistribution": ...
    @property
    def symmetry(self) -> str: ...
    @property
    def c_angles(self) -> _Floats: ...
    @property
    def gamma_angles(self) -> _Floats: ...
    @property
    def values(self) -> _Floats:
        """(len(c_angles), len(gamma_angles)), cd."""
    @property
    def max_intensity_cd(self) -> float: ...
    @property
    def total_flux_lm(self) -> float:
        """Φ = ∮ I dω, lm."""
    @property
    def downward_fraction(self) -> float: ...
    @property
    def upward_fraction(self) -> float: ...
    @property
    def full_c_angles(self) -> _Floats: ...
    def intensity_at(self, c: npt.ArrayLike, gamma: npt.ArrayLike) -> Union[float, _Floats]: ...
    def intensity(self, directions: npt.ArrayLike) -> _Floats: ...
    def zonal_flux(self, gamma_from: float, gamma_to: float) -> float: ...
    def zonal_fluxes(self, zone_width: float = 10.0) -> list[Tuple[float, float, float]]: ...
    def scaled(self, factor: float) -> "IntensityDistribution": ...
    def to_cd_per_klm(self, lamp_flux_lm: float) -> "IntensityDistribution": ...
    def from_cd_per_klm(self, lamp_flux_lm: float) -> "IntensityDistribution": ...
    def to_no_symmetry(self) -> "IntensityDistribution": ...

class IesFile:
    """IES LM-63 (read 1986–2019, written LM-63-2019)."""

    def __init__(
        self, distribution: IntensityDistribution, keywords: Optional[dict] = None, luminaire: str = ""
    ) -> None: ...
    @staticmethod
    def read(path: _Path) -> "IesFile": ...
    @staticmethod
    def parse(text: Union[str, bytes], name: str = "<string>") -> "IesFile": ...
    distribution: IntensityDistribution
    lumens_per_lamp: float
    ballast_factor: float
    input_watts: float
    opening: _Vec3
    def luminaire_distribution(self) -> IntensityDistribution: ...
    @property
    def version(self) -> str: ...
    @property
    def keywords(self) -> list[Tuple[str, str]]: ...
    def keyword(self, name: str) -> Optional[str]: ...
    def set_keyword(self, name: str, value: str) -> None: ...
    @property
    def lamp_count(self) -> int: ...
    @property
    def is_absolute(self) -> bool: ...
    @property
    def file_generation_type(self) -> float: ...
    def to_string(self) -> str: ...
    def write(self, path: _Path) -> None: ...

class LdtFile:
    """EULUMDAT, intensities stored in cd/klm of the first lamp set's flux."""

    def __init__(
        self,
        distribution: IntensityDistribution,
        lamp_flux_lm: float,
        lamp_type: str = "",
        lamp_count: int = 1,
        wattage_w: float = 0.0,
        luminaire_name: str = "",
        company: str = "lampyr",
    ) -> None: ...
    @staticmethod
    def read(path: _Path) -> "LdtFile": ...
    @staticmethod
    def parse(text: Union[str, bytes], name: str = "<string>") -> "LdtFile": ...
    company: str
    luminaire_name: str
    file_name: str
    luminaire_dimensions_mm: _Vec3
    @property
    def intensities(self) -> IntensityDistribution: ...
    def luminous_intensity(self) -> IntensityDistribution: ...
    @property
    def lamp_sets(self) -> list[dict]: ...
    @property
    def type_indicator(self) -> int: ...
    @property
    def downward_flux_fraction(self) -> float: ...
    @property
    def light_output_ratio(self) -> float: ...
    @property
    def conversion_factor(self) -> float: ...
    @property
    def tilt(self) -> float: ...
    @property
    def direct_ratios(self) -> _Floats: ...
    @property
    def luminous_area_mm(self) -> Tuple[float, float]: ...
    def to_string(self) -> str: ...
    def write(self, path: _Path) -> None: ...

def read_photometry(path: _Path) -> IntensityDistribution: ...
def write_photometry(
    path: _Path,
    distribution: IntensityDistribution,
    flux_lm: Optional[float] = None,
    name: str = "lamp",
    emitter: Optional[Mesh] = None,
) -> None: ...
def ies_required_keywords() -> list[str]: ...

# Pictures ----------------------------------------------------------------------------------------

def colour_map_table() -> npt.NDArray[np.uint8]:
    """The colour map of lampyr's pictures: (256, 3) sRGB, 0 to 255, low end first
    (``lampyr.plot.colormap()`` makes it a matplotlib colour map)."""

# Glare -------------------------------------------------------------------------------------------

def ugr_table(path: _Path, spacing_to_height: float = 0.25) -> dict:
    """A luminaire's UGR table (CIE 190) from its .ies or .ldt file: ``values`` (19, 10) ndarray
    (NaN where no luminaire is seen), ``rooms``, ``columns``, ``flux_lm``, ``spacing_to_height``,
    ``luminaire``."""

# Ray files (IES TM-25) ---------------------------------------------------------------------------

_Floats32 = npt.NDArray[np.float32]

class RayFile:
    """An IES TM-25 ray file: rays as the file holds them (start points in mm) and its header."""

    def __len__(self) -> int: ...
    @property
    def items(self) -> list[str]: ...
    @property
    def data(self) -> _Floats32:
        """Every item of every ray, shape (rays, items)."""
    @property
    def positions_mm(self) -> _Floats32: ...
    @property
    def positions_m(self) -> _Floats: ...
    @property
    def directions(self) -> _Floats32: ...
    @property
    def flux(self) -> _Floats32:
        """Luminous flux (lm) of each ray where the file carries it, else radiant flux (W)."""
    @property
    def photometric(self) -> bool: ...
    @property
    def luminous_flux_lm(self) -> Optional[float]: ...
    @property
    def radiant_flux_w(self) -> Optional[float]: ...
    def total_flux(self) -> float: ...
    def source_flux(self) -> float:
        """The header's total flux where it gives one above zero, else the rays' sum."""
    @property
    def header(self) -> dict: ...
    def far_field(self, c_step: float = 5.0, gamma_step: float = 5.0) -> Tuple["IntensityDistribution", _Floats]:
        """The rays' flux binned by direction (cd), and each value's standard error."""
    def write(self, path: _Path) -> None: ...

def read_rayfile(path: _Path) -> RayFile: ...
def write_rayfile(
    path: _Path,
    positions_m: npt.ArrayLike,
    directions: npt.ArrayLike,
    flux_lm: Union[float, npt.ArrayLike],
    *,
    name: str = "unknown",
    manufacturer: str = "unknown",
    description: Optional[dict] = None,
) -> RayFile: ...
def lamp_rays(
    emitter: Mesh,
    *,
    rays: int = 1_000_000,
    flux_lm: Optional[float] = None,
    exitance: Union[float, npt.ArrayLike, None] = None,
    luminance: Optional[float] = None,
    emit_objects: Optional[Sequence[str]] = None,
    reflectance: Union[float, npt.ArrayLike, None] = None,
    transmittance: Union[float, npt.ArrayLike, None] = None,
    rays_per_patch: int = 4096,
    seed: int = 0,
    name: Optional[str] = None,
    progress: _Progress = None,
) -> RayFile:
    """Rays that leave a lamp mesh, its self-interception and the tube's ρ and τ included."""

# Scenes and the main job -----------------------------------------------------------------------

class Scene:
    @property
    def source(self) -> Optional[PathLike[str]]:
        """The scene file as given (a pathlib.Path), None for the built-in default."""
    @property
    def radiometric(self) -> bool: ...
    @property
    def seed(self) -> int: ...
    @property
    def surface_names(self) -> list[str]: ...
    @property
    def receiver_names(self) -> list[str]: ...
    @property
    def point_source_names(self) -> list[str]: ...
    def surface_mesh(self, name: str) -> Mesh: ...
    def surface_emitting(self, name: str) -> npt.NDArray[np.bool_]: ...
    def receiver_points(self, name: str) -> Tuple[_Floats, _Floats, _Floats]: ...
    @property
    def analysis(self) -> dict: ...
    @property
    def output(self) -> dict: ...
    def with_analysis(
        self,
        *,
        self_interception: Optional[bool] = None,
        intensity: Optional[bool] = None,
        c_step_deg: Optional[float] = None,
        gamma_step_deg: Optional[float] = None,
        photometric_distance: Optional[bool] = None,
        illuminance_method: Optional[str] = None,
        resolution: Optional[int] = None,
        tolerance: Optional[float] = None,
        rays_per_patch: Optional[int] = None,
        maintenance_factor: Optional[float] = None,
    ) -> "Scene": ...
    def with_output(
        self,
        *,
        report: Optional[bool] = None,
        ies: Optional[bool] = None,
        ldt: Optional[bool] = None,
        png: Optional[bool] = None,
        csv: Optional[bool] = None,
        ply: Optional[bool] = None,
        html: Optional[bool] = None,
    ) -> "Scene": ...
    def run(self, out: Optional[_Path] = None, progress: _Progress = None) -> "Report": ...

def load_scene(path: _Path) -> Scene: ...
def parse_scene(text: str, path: _Path = "scene.toml") -> Scene: ...
def default_scene() -> Scene: ...

class LampReport:
    @property
    def surfaces(self) -> list[str]: ...
    @property
    def mesh(self) -> Mesh: ...
    @property
    def flux_lm(self) -> float: ...
    @property
    def emitting_area_m2(self) -> float: ...
    @property
    def mean_exitance_lm_m2(self) -> float: ...
    @property
    def mean_luminance_cd_m2(self) -> float: ...
    @property
    def self_interception(self) -> Optional[float]: ...
    @property
    def geometric_escape_efficiency(self) -> Optional[float]: ...
    @property
    def escape_efficiency(self) -> Optional[float]: ...
    @property
    def escaped_flux_lm(self) -> float: ...
    @property
    def absorbed_flux_lm(self) -> Optional[float]: ...
    @property
    def interception(self) -> Optional[Interception]: ...
    @property
    def exitance(self) -> _Floats: ...

class ReceiverReport:
    @property
    def name(self) -> str: ...
    @property
    def kind(self) -> str: ...
    @property
    def quantity(self) -> str:
        """"planar", "vertical", "cylindrical" or "semi-cylindrical"."""
    @property
    def facing(self) -> Optional[_Vec3]: ...
    @property
    def points(self) -> _Floats: ...
    @property
    def normals(self) -> _Floats: ...
    @property
    def areas_m2(self) -> _Floats: ...
    @property
    def illuminance_lx(self) -> _Floats: ...
    @property
    def min_lx(self) -> float: ...
    @property
    def mean_lx(self) -> float: ...
    @property
    def max_lx(self) -> float: ...
    @property
    def uniformity(self) -> float: ...
    @property
    def estimated_error(self) -> Optional[Tuple[float, float]]: ...
    @property
    def requirement(self) -> Optional[dict]:
        """The scene file's `requirement`, checked as report.json gives it; None where none."""
    @property
    def flux_lm(self) -> Optional[float]: ...
    @property
    def utilisation(self) -> Optional[float]: ...
    @property
    def grid_shape(self) -> Optional[Tuple[int, int]]: ...
    @property
    def grid_lx(self) -> Optional[_Floats]:
        """(ny, nx) illuminance of a grid, lx."""
    @property
    def grid_uv_m(self) -> Optional[Tuple[_Floats, _Floats]]: ...
    @property
    def grid_frame(self) -> Optional[dict]: ...
    @property
    def grid_view(self) -> Optional[dict]: ...
    @property
    def direct_lx(self) -> Optional[_Floats]:
        """With interreflection: the direct light alone at each point, lx."""
    @property
    def direct_mean_lx(self) -> Optional[float]: ...
    @property
    def direct_uniformity(self) -> Optional[float]: ...
    @property
    def mesh(self) -> Optional[Mesh]: ...

class Report:
    @property
    def lamp(self) -> Optional[LampReport]: ...
    @property
    def intensity(self) -> Optional[IntensityDistribution]: ...
    @property
    def intensity_flux_lm(self) -> Optional[float]: ...
    @property
    def photometric_distance(self) -> Optional[PhotometricDistance]: ...
    @property
    def receivers(self) -> list[ReceiverReport]: ...
    def receiver(self, name: str) -> ReceiverReport: ...
    @property
    def point_source_flux_lm(self) -> float: ...
    @property
    def radiometric(self) -> bool: ...
    @property
    def method(self) -> Tuple[str, int]: ...
    @property
    def timings_s(self) -> dict: ...
    @property
    def files(self) -> list[str]: ...
    def to_dict(self) -> dict: ...
    @property
    def energy(self) -> Optional[dict]:
        """With interreflection: emitted, absorbed, escaped and unshot flux (lm), per surface too."""
    @property
    def radiosity(self) -> Optional[dict]:
        """With interreflection: the solver, residual, iterations, convergence, memory and timings."""
    @property
    def observers(self) -> list[dict]:
        """The observers' UGR, background luminance and the luminaires each sees (report.json's)."""
    def patch_radiosity(self) -> Optional[Tuple[list[str], _Floats, _Floats]]:
        """With interreflection: (surface name, B lm/m², area m²) of every patch's front side."""
    def write(self, folder: _Path) -> list[str]: ...

def run(scene: Union[Scene, _Path, None] = None, out: Optional[_Path] = None, progress: _Progress = None) -> Report:
    """The main job of `lampyr run`: a Scene, a scene file, or the built-in default."""

class SweepPlan:
    """The variants of a design study: ``keys`` and one dict a variant in ``jobs``."""
    @property
    def keys(self) -> list[str]: ...
    @property
    def jobs(self) -> list[dict]: ...
    def missing(self, out: _Path) -> list[int]: ...
    def __len__(self) -> int: ...

def read_sweep(path: _Path) -> SweepPlan: ...
def batch_plan(paths: list[_Path]) -> SweepPlan: ...
def run_variant(
    scene_text: str, scene_path: _Path, keys: list[str], values: list[str], out: _Path, threads: Optional[int] = None
) -> Tuple[str, bool]: ...
def write_sweep_table(plan: SweepPlan, out: _Path) -> dict: ...
def remove_stale_sweep_variants(out: _Path) -> int: ...
def sweep_local(plan: SweepPlan, out: _Path, progress: _Progress = None) -> dict: ...
