"""Illuminance at a grid of points: lampyr's `illuminance` command against Radiance's `rtrace -I`.

Three cases, all with receiver points on a 2 m × 2 m grid in the plane z = 0, facing up:

- `flat`: a 0.6 m × 0.6 m Lambertian square of 1,000 lm at z = 1 m facing down. Reference: Lambert's
  contour formula for a polygon seen from a point, in closed form.
- `blocker`: the same with an opaque 0.2 m × 0.2 m square at z = 0.5 m, parallel to the emitter.
  Seen from a point, the blocker hides the part of the emitter inside its central projection onto
  the emitter's plane: a square twice its size, so the visible part is the emitter less an
  axis-aligned rectangle, and the reference is still closed form.
- `spiral`: the 23 W spiral lamp (`lampyr lamp spiral --preset 23W --segments-around 17`,
  20,904 triangles, 1,500 lm from its tube) hung base-up 1 m above the plane, as in
  `crates/lampyr/examples/lamp_illuminance.rs`. Its turns hide one another. Reference: lampyr's
  exact beam clipping (`--method analytic`) at a subset of the points; the flat cases check that
  method against the closed form.

Radiance gets the same triangles: the OBJ files lampyr reads are converted with `obj2rad`, the
emitting material made a grey `light` of radiance L = Φ / (π A) per channel, so that `rtrace -I`
reports illuminance in lx directly (0.265 R + 0.670 G + 0.065 B = R for grey). The Radiance scene
is in millimetres: Radiance 6's ray-polygon test misses part of millimetre-sized triangles given in
metres (the spiral loses about 20 % of its light that way; scaled by 1,000 it agrees with the
reference), and illuminance does not change with the unit of length.
"""

import math
import os
import subprocess
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from common import Log, median, rotated, run

FLAT_SIDE = 0.6
FLAT_HEIGHT = 1.0
FLAT_FLUX = 1000.0
BLOCKER_SIDE = 0.2
BLOCKER_CENTRE = (0.15, 0.1, 0.5)
SPIRAL_FLUX = 1500.0
MM = 1000.0


@dataclass
class Case:
    """One illuminance case: its files, points and reference values."""

    name: str
    title: str
    emitter: Path
    flux: float
    points: Path
    points_mm: Path
    one_point: Path
    one_point_mm: Path
    octree: Path
    reference: np.ndarray
    reference_subset: np.ndarray  # indices of the points that have a reference value
    reference_name: str
    blockers: list = field(default_factory=list)
    metres_octree: Path | None = None


@dataclass
class Config:
    """A tool and its settings, as one row of a table."""

    tool: str
    label: str
    short: str
    args: list
    walls: list = field(default_factory=list)
    cpus: list = field(default_factory=list)
    startups: list = field(default_factory=list)
    values: np.ndarray | None = None


def grid_points(n: int) -> np.ndarray:
    """n × n points at the centres of the cells of [-1, 1]² in z = 0, normals +z: rows x y z nx ny nz."""
    c = -1.0 + (np.arange(n) + 0.5) * 2.0 / n
    x, y = np.meshgrid(c, c)
    pts = np.zeros((n * n, 6))
    pts[:, 0], pts[:, 1], pts[:, 5] = x.ravel(), y.ravel(), 1.0
    return pts


def write_points(path: Path, points: np.ndarray, scale: float = 1.0):
    """Points in rtrace's input format (also lampyr's), positions times `scale`."""
    scaled = points.copy()
    scaled[:, :3] *= scale
    np.savetxt(path, scaled, fmt="%.17g")


def write_obj(path: Path, vertices: np.ndarray, groups, scale: float = 1.0):
    """An OBJ file; `groups` is a list of (object name, material name, faces of 0-based indices)."""
    with path.open("w") as f:
        for v in vertices * scale:
            f.write(f"v {v[0]:.17g} {v[1]:.17g} {v[2]:.17g}\n")
        for name, material, faces in groups:
            f.write(f"o {name}\nusemtl {material}\n")
            for face in faces:
                f.write("f " + " ".join(str(i + 1) for i in face) + "\n")


def lambert_factor(points: np.ndarray, polygon: np.ndarray) -> np.ndarray:
    """Point-to-polygon form factor at each point (x y z nx ny nz) of a polygon wholly in front of it
    (Lambert's formula: 1/2π Σ_k γ_k n·(r_k × r_k+1)/|r_k × r_k+1|)."""
    r = polygon[None, :, :] - points[:, None, :3]
    r_next = np.roll(r, -1, axis=1)
    cross = np.cross(r, r_next)
    length = np.linalg.norm(cross, axis=2)
    angle = np.arctan2(length, np.einsum("pki,pki->pk", r, r_next))
    terms = np.einsum("pki,pi->pk", cross / length[..., None] * angle[..., None], points[:, 3:])
    return np.abs(terms.sum(axis=1)) / (2.0 * math.pi)


def square(centre, side: float) -> np.ndarray:
    """Corners of an axis-aligned square in a plane z = const, counter-clockwise seen from below."""
    cx, cy, cz = centre
    h = side / 2.0
    return np.array([[cx - h, cy - h, cz], [cx - h, cy + h, cz], [cx + h, cy + h, cz], [cx + h, cy - h, cz]])


def flat_reference(points: np.ndarray, blocked: bool) -> np.ndarray:
    """Closed-form illuminance (lx) of the flat emitter, without or with the blocker."""
    exitance = FLAT_FLUX / FLAT_SIDE**2
    emitter = square((0.0, 0.0, FLAT_HEIGHT), FLAT_SIDE)
    factor = lambert_factor(points, emitter)
    if blocked:
        bx, by, bz = BLOCKER_CENTRE
        for k, p in enumerate(points):
            # The blocker's shadow on the emitter's plane, seen from p: scaled about p.
            scale = (FLAT_HEIGHT - p[2]) / (bz - p[2])
            lo = p[:2] + scale * (np.array([bx, by]) - BLOCKER_SIDE / 2 - p[:2])
            hi = p[:2] + scale * (np.array([bx, by]) + BLOCKER_SIDE / 2 - p[:2])
            lo, hi = np.maximum(lo, -FLAT_SIDE / 2), np.minimum(hi, FLAT_SIDE / 2)
            if np.all(hi > lo):
                hidden = np.array([[lo[0], lo[1]], [lo[0], hi[1]], [hi[0], hi[1]], [hi[0], lo[1]]])
                hidden = np.c_[hidden, np.full(4, FLAT_HEIGHT)]
                factor[k] -= lambert_factor(p[None, :], hidden)[0]
    return exitance * factor


def radiance_env() -> dict:
    """The environment for pyradiance's Radiance binaries: its bin on PATH, RAYPATH its lib."""
    import pyradiance

    package = Path(pyradiance.__file__).parent
    env = dict(os.environ)
    env["PATH"] = f"{package / 'bin'}{os.pathsep}{env.get('PATH', '')}"
    env["RAYPATH"] = str(package / "lib")
    return env


def radiance_scene(obj: Path, light_material: str, exitance: float, out: Path, log: Log, env) -> Path:
    """An octree of `obj` (converted by obj2rad) with `light_material` a grey light of exitance
    `exitance` (lm/m²) and every other material an opaque black plastic."""
    materials = sorted({line.split()[1] for line in obj.read_text().splitlines() if line.startswith("usemtl")})
    radiance = exitance / math.pi
    text = f"void light {light_material}\n0\n0\n3 {radiance:.10g} {radiance:.10g} {radiance:.10g}\n"
    for m in materials:
        if m != light_material:
            text += f"\nvoid plastic {m}\n0\n0\n5 0 0 0 0 0\n"
    mat = out.with_suffix(".mat.rad")
    mat.write_text(text)
    rad, octree = out.with_suffix(".rad"), out.with_suffix(".oct")
    run(["obj2rad", obj], log, stdout_path=rad, env=env)
    run(["oconv", mat, rad], log, stdout_path=octree, env=env)
    return octree


def triangulated_groups(obj_text: str):
    """Vertices and (object, material, triangles) of an OBJ, polygons fanned from their first corner."""
    vertices, groups, current = [], {}, ("default", "default")
    obj, mat = current
    for line in obj_text.splitlines():
        f = line.split()
        if not f:
            continue
        if f[0] == "v":
            vertices.append([float(x) for x in f[1:4]])
        elif f[0] == "o":
            obj = f[1]
        elif f[0] == "usemtl":
            mat = f[1]
        elif f[0] == "f":
            idx = [int(s.split("/")[0]) - 1 for s in f[1:]]
            groups.setdefault((obj, mat), []).extend([idx[0], idx[k], idx[k + 1]] for k in range(1, len(idx) - 1))
    return np.array(vertices), [(o, m, tris) for (o, m), tris in groups.items()]


def triangle_area(vertices: np.ndarray, triangles) -> float:
    t = np.asarray(triangles)
    a, b, c = vertices[t[:, 0]], vertices[t[:, 1]], vertices[t[:, 2]]
    return 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1).sum()


def write_spiral(lampyr: Path, out: Path, log: Log):
    """Writes `out/spiral.obj`: lampyr's spiral lamp, turned base-up and lifted 1 m, polygons split
    into triangles so that every tool reads the same triangles. Returns its vertices and groups."""
    raw = out / "spiral_raw.obj"
    out.mkdir(parents=True, exist_ok=True)
    run([lampyr, "lamp", "spiral", "--preset", "23W", "--segments-around", "17", "-o", raw], log)
    vertices, groups = triangulated_groups(raw.read_text())
    vertices = np.c_[vertices[:, 0], -vertices[:, 1], 1.0 - vertices[:, 2]]  # rotation by π about x, +1 m
    write_obj(out / "spiral.obj", vertices, groups)
    return vertices, groups


def build_cases(lampyr: Path, out: Path, grid_flat: int, grid_spiral: int, reference_points: int,
                log: Log) -> list[Case]:
    """Writes every input file and computes the references."""
    env = radiance_env()
    out.mkdir(parents=True, exist_ok=True)
    cases = []

    flat_pts = grid_points(grid_flat)
    emitter = square((0.0, 0.0, FLAT_HEIGHT), FLAT_SIDE)
    blocker = square(BLOCKER_CENTRE, BLOCKER_SIDE)
    write_obj(out / "flat.obj", emitter, [("emitter", "glow", [[0, 1, 2, 3]])])
    write_obj(out / "flat_mm.obj", emitter, [("emitter", "glow", [[0, 1, 2, 3]])], MM)
    write_obj(out / "blocker.obj", blocker, [("blocker", "black", [[0, 1, 2, 3]])])
    write_obj(out / "flat_blocker_mm.obj", np.r_[emitter, blocker],
              [("emitter", "glow", [[0, 1, 2, 3]]), ("blocker", "black", [[4, 5, 6, 7]])], MM)
    write_points(out / "flat_points.txt", flat_pts)
    write_points(out / "flat_points_mm.txt", flat_pts, MM)
    write_points(out / "flat_one.txt", flat_pts[:1])
    write_points(out / "flat_one_mm.txt", flat_pts[:1], MM)
    exitance = FLAT_FLUX / FLAT_SIDE**2
    every = np.arange(len(flat_pts))
    cases.append(Case(
        "flat", f"Flat square emitter ({len(flat_pts):,} points)", out / "flat.obj", FLAT_FLUX,
        out / "flat_points.txt", out / "flat_points_mm.txt", out / "flat_one.txt", out / "flat_one_mm.txt",
        radiance_scene(out / "flat_mm.obj", "glow", exitance, out / "flat_mm", log, env),
        flat_reference(flat_pts, blocked=False), every, "closed form (Lambert's polygon formula)"))
    cases.append(Case(
        "blocker", f"Flat square emitter and a parallel square blocker ({len(flat_pts):,} points)",
        out / "flat.obj", FLAT_FLUX,
        out / "flat_points.txt", out / "flat_points_mm.txt", out / "flat_one.txt", out / "flat_one_mm.txt",
        radiance_scene(out / "flat_blocker_mm.obj", "glow", exitance, out / "flat_blocker_mm", log, env),
        flat_reference(flat_pts, blocked=True), every,
        "closed form (the emitter less the blocker's projection onto its plane)",
        blockers=[out / "blocker.obj"]))

    vertices, groups = write_spiral(lampyr, out, log)
    write_obj(out / "spiral_mm.obj", vertices, groups, MM)
    tube = next(g for g in groups if g[0] == "tube")
    tube_exitance = SPIRAL_FLUX / triangle_area(vertices, tube[2])
    spiral_pts = grid_points(grid_spiral)
    write_points(out / "spiral_points.txt", spiral_pts)
    write_points(out / "spiral_points_mm.txt", spiral_pts, MM)
    write_points(out / "spiral_one.txt", spiral_pts[:1])
    write_points(out / "spiral_one_mm.txt", spiral_pts[:1], MM)
    subset = np.unique(np.linspace(0, len(spiral_pts) - 1, reference_points).round().astype(int))
    reference = spiral_reference(lampyr, out / "spiral.obj", spiral_pts[subset], out, log)
    full_reference = np.full(len(spiral_pts), np.nan)
    full_reference[subset] = reference
    case = Case(
        "spiral", f"Self-shadowing spiral lamp, 20,904 triangles ({len(spiral_pts):,} points)",
        out / "spiral.obj", SPIRAL_FLUX,
        out / "spiral_points.txt", out / "spiral_points_mm.txt", out / "spiral_one.txt", out / "spiral_one_mm.txt",
        radiance_scene(out / "spiral_mm.obj", tube[1], tube_exitance, out / "spiral_mm", log, env),
        full_reference, subset, f"lampyr's exact beam clipping (`--method analytic`) at {len(subset)} of the points",
        metres_octree=radiance_scene(out / "spiral.obj", tube[1], tube_exitance, out / "spiral_m", log, env))
    cases.append(case)
    return cases


def spiral_reference(lampyr: Path, emitter: Path, points: np.ndarray, out: Path, log: Log) -> np.ndarray:
    """lampyr's exact method at `points`, split over one process per core (it parallelises over
    chunks of 64 points, so a few points would otherwise use one core)."""
    parts = np.array_split(np.arange(len(points)), min(os.cpu_count() or 1, len(points)))
    procs = []
    for k, part in enumerate(parts):
        path = out / f"spiral_reference_{k}.txt"
        write_points(path, points[part])
        command = [str(lampyr), "illuminance", str(emitter), "--flux", str(SPIRAL_FLUX), "--points", str(path),
                   "--method", "analytic"]
        log.write("$ " + " ".join(command) + "   (reference, in parallel)")
        procs.append(subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True))
    values = []
    for p in procs:
        stdout, stderr = p.communicate()
        if p.returncode:
            raise RuntimeError(f"lampyr reference failed: {stderr}")
        values.extend(float(v) for v in stdout.split())
    return np.array(values)


def configs_for(case: Case, ncpu: int) -> list[Config]:
    """The rows of a case: lampyr's methods and rtrace's sampling settings."""
    rows = [
        Config("lampyr", "focused view, 384², tolerance 1e-3 (default)", "focused 384²",
               ["--method", "focused", "--resolution", "384", "--tolerance", "1e-3"]),
        Config("lampyr", "analytic (exact beam clipping)", "analytic", ["--method", "analytic"]),
    ]
    exact = ["-dt", "0", "-dc", "1"]
    if case.name == "spiral":
        rows = [rows[0],
                Config("lampyr", "focused view, 384², tolerance 1e-2", "focused 384² at 1e-2",
                       ["--method", "focused", "--resolution", "384", "--tolerance", "1e-2"]),
                Config("lampyr", "focused view, 192², tolerance 1e-9 (every boundary triangle clipped)",
                       "focused 192² at 1e-9", ["--method", "focused", "--resolution", "192", "--tolerance", "1e-9"])]
        settings = [
            ("defaults: -ds 0.2 -dj 0 -dt 0.03 -dc 0.75", ["-ds", "0.2", "-dj", "0", "-dt", "0.03", "-dc", "0.75"]),
            ("-dj 0 -dt 0 -dc 1", ["-ds", "0.2", "-dj", "0"] + exact),
            ("-ds 0.002 -dj 0.7 -dt 0 -dc 1", ["-ds", "0.002", "-dj", "0.7"] + exact),
            ("-dj 0 -dt 0.1 -dc 0.75", ["-ds", "0.2", "-dj", "0", "-dt", "0.1", "-dc", "0.75"]),
        ]
    else:
        settings = [
            ("defaults: -ds 0.2 -dj 0 -dt 0.03 -dc 0.75", ["-ds", "0.2", "-dj", "0", "-dt", "0.03", "-dc", "0.75"]),
            ("-ds 0.5 -dj 0 -dt 0 -dc 1", ["-ds", "0.5", "-dj", "0"] + exact),
            ("-ds 0.2 -dj 0 -dt 0 -dc 1", ["-ds", "0.2", "-dj", "0"] + exact),
            ("-ds 0.05 -dj 0 -dt 0 -dc 1", ["-ds", "0.05", "-dj", "0"] + exact),
            ("-ds 0.02 -dj 0.7 -dt 0 -dc 1", ["-ds", "0.02", "-dj", "0.7"] + exact),
        ]
    common = ["-h", "-I", "-ab", "0", "-n", str(ncpu)]
    rows += [Config("rtrace", label, label, common + args) for label, args in settings]
    return rows


def run_config(config: Config, case: Case, lampyr: Path, log: Log, env, points: Path, octree: Path | None = None):
    """One timed run of a row on `points`; returns its values (lx) and timing."""
    if config.tool == "lampyr":
        command = [lampyr, "illuminance", case.emitter, "--flux", case.flux, "--points", points]
        for b in case.blockers:
            command += ["--blocker", b]
        timed = run(command + config.args, log)
        return np.array([float(v) for v in timed.stdout.split()]), timed
    timed = run(["rtrace", *config.args, octree or case.octree], log, stdin_path=points, env=env)
    rgb = np.array([[float(x) for x in line.split()] for line in timed.stdout.splitlines() if line.strip()])
    return rgb @ np.array([0.265, 0.670, 0.065]), timed


def measure(case: Case, lampyr: Path, rounds: int, log: Log) -> list[Config]:
    """Runs every row of the case `rounds` times in alternation, each round also timing a one-point
    run for the start-up; keeps the values of the last round."""
    env = radiance_env()
    configs = configs_for(case, os.cpu_count() or 1)
    for r in range(rounds):
        log.write(f"# {case.name}: round {r + 1} of {rounds}", echo=True)
        for config in rotated(configs, r):
            mm = config.tool == "rtrace"
            _, one = run_config(config, case, lampyr, log, env, case.one_point_mm if mm else case.one_point)
            config.values, timed = run_config(config, case, lampyr, log, env, case.points_mm if mm else case.points)
            config.walls.append(timed.wall_s)
            config.cpus.append(timed.cpu_s)
            config.startups.append(one.wall_s)
    if case.metres_octree is not None:
        metres = Config("rtrace", "scene in metres, -dj 0 -dt 0 -dc 1 (not timed)", "metres",
                        ["-h", "-I", "-ab", "0", "-n", str(os.cpu_count() or 1), "-ds", "0.2", "-dj", "0",
                         "-dt", "0", "-dc", "1"])
        metres.values, _ = run_config(metres, case, lampyr, log, env, case.points, case.metres_octree)
        configs.append(metres)
    return configs


def summarise(case: Case, configs: list[Config], points: int) -> dict:
    """Errors against the reference and median rates of each row."""
    rows = []
    ref = case.reference[case.reference_subset]
    for c in configs:
        rel = c.values[case.reference_subset] / ref - 1.0
        wall, startup = median(c.walls), median(c.startups)
        net = wall - startup
        rows.append({
            "tool": c.tool,
            "settings": c.label,
            "short": c.short,
            "command": " ".join(str(a) for a in c.args),
            "largest_error": float(np.max(np.abs(rel))),
            "mean_error": float(np.mean(np.abs(rel))),
            "signed_mean_error": float(np.mean(rel)),
            "wall_s": wall,
            "startup_s": startup,
            "cpu_s": median(c.cpus),
            "points_per_s": points / net if c.walls and net > 0 else float("nan"),
            "points_per_s_whole_run": points / wall if c.walls else float("nan"),
            "walls": c.walls,
            "startups": c.startups,
            "timed": bool(c.walls),
        })
    return {"name": case.name, "title": case.title, "reference": case.reference_name, "points": points,
            "reference_points": len(case.reference_subset), "rows": rows}
