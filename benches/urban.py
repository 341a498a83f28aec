"""The view-factor matrix of an urban block: buildings on open ground, as a city model gives them.

    python3 benches/urban.py [--buildings 6] [--cell 2.0] [--tolerance 1e-4] [--threshold 1e-6]
                             [--out benches/urban-out] [--lampyr target/release/lampyr] [--dome]
                             [--offset EAST NORTH]

The block: `--buildings` × `--buildings` box buildings with 20 m × 20 m footprints, streets 12 m
wide between them and round the block, heights drawn from 9 m to 45 m in whole storeys of 3 m
(fixed seed), flat roofs. Every surface is cut into square patches of `--cell` metres (which must
divide 20 m and 12 m; the top row of a wall is shorter where the height is not whole cells),
facing outward (walls and roofs) and up (the ground between the buildings; none under them).
The defaults give 28,324 patches. Written as OBJ quadrilaterals (one patch a face), objects
`ground` and `building_K`. `--offset EAST NORTH` moves the block by that many metres along x and y,
as a city model in projected coordinates gives it (e.g. `--offset 450000 5200000`, UTM).

The open block's sky view factor of a patch is 1 − Σ_j F_ij, so rows alone cannot check the sum.
With `--dome`, a closed check: a hemisphere of quadrilaterals facing inward over the block, twice
its half-diagonal in radius (object `sky`), is added, so that every ray from a patch ends on a
surface, and each row of the scene's patches must sum to 1 (lampyr's row sums include what the
threshold left out, which is computed before it is dropped). The largest |row sum − 1| over the
scene's patches is reported.

It runs `lampyr view-factor-matrix --tolerance T --threshold H -o F.npz`, timed whole-process, with
the peak resident memory of the process (getrusage of the child), and reads back the rows file.
Prints one JSON object; writes it and the command's output to `--out`.
"""

import argparse
import json
import os
import resource
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

FOOTPRINT_M = 20.0
STREET_M = 12.0
STOREY_M = 3.0
STOREYS = (3, 15)
SEED = 22000


def cells(length: float, cell: float) -> int:
    """Whole number of cells along a side; refuses sizes that do not divide it."""
    n = round(length / cell)
    if n < 1 or abs(n * cell - length) > 1e-9 * max(1.0, length):
        raise SystemExit(f"--cell {cell}: {length} m is not a whole number of cells")
    return n


class Obj:
    """Vertices (deduplicated on exact coordinates) and quadrilaterals by object."""

    def __init__(self):
        self.index, self.vertices, self.objects = {}, [], []

    def vertex(self, p) -> int:
        key = tuple(round(float(c), 9) for c in p)
        if key not in self.index:
            self.index[key] = len(self.vertices) + 1
            self.vertices.append(key)
        return self.index[key]

    def grid(self, name: str, origin, u, v, nu: int, nv, keep=lambda i, j: True):
        """Quadrilaterals origin + (i u + s_j v) for i < nu and the rows of `nv`: a number of
        rows of height |v|, or a list of the rows' ends s_j in units of v; facing u × v."""
        o, u, v = np.asarray(origin, float), np.asarray(u, float), np.asarray(v, float)
        ends = [0.0] + (list(nv) if isinstance(nv, (list, tuple)) else list(range(1, nv + 1)))
        faces = []
        for i in range(nu):
            for j in range(len(ends) - 1):
                if keep(i, j):
                    a, b = ends[j], ends[j + 1]
                    corners = [o + i * u + a * v, o + (i + 1) * u + a * v, o + (i + 1) * u + b * v,
                               o + i * u + b * v]
                    faces.append([self.vertex(c) for c in corners])
        self.objects.append((name, faces))

    def faces(self) -> int:
        return sum(len(f) for _, f in self.objects)

    def write(self, path: Path, offset=(0.0, 0.0)):
        with open(path, "w") as f:
            f.write("# lampyr urban block (benches/urban.py)\n")
            for x, y, z in self.vertices:
                f.write("v %.15g %.15g %.15g\n" % (x + offset[0], y + offset[1], z))
            for name, faces in self.objects:
                f.write(f"o {name}\n")
                for q in faces:
                    f.write("f " + " ".join(map(str, q)) + "\n")


def urban_block(buildings: int, cell: float, dome: bool) -> tuple[Obj, float]:
    """The block's OBJ and its side, m."""
    rng = np.random.default_rng(SEED)
    side = buildings * FOOTPRINT_M + (buildings + 1) * STREET_M
    obj = Obj()
    starts = [STREET_M + k * (FOOTPRINT_M + STREET_M) for k in range(buildings)]
    n_side, n_foot = cells(side, cell), cells(FOOTPRINT_M, cell)

    def on_street(i: int, j: int) -> bool:
        x, y = (i + 0.5) * cell, (j + 0.5) * cell
        return not any(s < x < s + FOOTPRINT_M for s in starts) or not any(s < y < s + FOOTPRINT_M for s in starts)

    obj.grid("ground", (0, 0, 0), (cell, 0, 0), (0, cell, 0), n_side, n_side, on_street)
    k = 0
    for x0 in starts:
        for y0 in starts:
            h = STOREY_M * int(rng.integers(STOREYS[0], STOREYS[1] + 1))
            # Rows of one cell up the wall, the last one shorter where the height is not whole cells.
            n_h = [min(h / cell, j) for j in range(1, int(np.ceil(h / cell - 1e-9)) + 1)]
            x1, y1 = x0 + FOOTPRINT_M, y0 + FOOTPRINT_M
            name = f"building_{k}"
            # Walls facing −y, +x, +y, −x (u × v outward), then the roof facing up.
            obj.grid(name, (x0, y0, 0), (cell, 0, 0), (0, 0, cell), n_foot, n_h)
            obj.grid(name, (x1, y0, 0), (0, cell, 0), (0, 0, cell), n_foot, n_h)
            obj.grid(name, (x1, y1, 0), (-cell, 0, 0), (0, 0, cell), n_foot, n_h)
            obj.grid(name, (x0, y1, 0), (0, -cell, 0), (0, 0, cell), n_foot, n_h)
            obj.grid(name, (x0, y0, h), (cell, 0, 0), (0, cell, 0), n_foot, n_foot)
            k += 1
    # Merge each building's five grids into one object.
    merged, seen = [], {}
    for name, faces in obj.objects:
        if name in seen:
            merged[seen[name]][1].extend(faces)
        else:
            seen[name] = len(merged)
            merged.append((name, list(faces)))
    obj.objects = merged
    if dome:
        add_dome(obj, (side / 2, side / 2), side * 2 ** 0.5)
    return obj, side


def add_dome(obj: Obj, centre, radius: float, rings: int = 12, segments: int = 48):
    """A hemisphere of quadrilaterals (triangles at the pole) facing its centre, with its rim on
    the ground plane and a flat annulus of ground from the block out to the rim, so that the
    enclosure is closed."""
    cx, cy = centre
    faces = []

    def point(ring: int, s: int):
        theta = 0.5 * np.pi * ring / rings  # from the horizon up
        phi = 2 * np.pi * s / segments
        return (cx + radius * np.cos(theta) * np.cos(phi), cy + radius * np.cos(theta) * np.sin(phi),
                radius * np.sin(theta))

    for r in range(rings):
        for s in range(segments):
            a, b = obj.vertex(point(r, s)), obj.vertex(point(r, s + 1))
            c, d = obj.vertex(point(r + 1, s + 1)), obj.vertex(point(r + 1, s))
            # Inward: seen from the centre the corners turn counter-clockwise.
            faces.append([a, d, c, b] if r + 1 < rings else [a, d, b])
    obj.objects.append(("sky", faces))
    # The ground from the block's edge (a square of half-side h) out to the rim, one quadrilateral
    # a segment; with `segments` a multiple of 8 the square's corners are segment ends.
    h = min(cx, cy)
    ring = []
    for s in range(segments):
        inner = [obj.vertex(square_point(cx, cy, h, t, segments)) for t in (s, s + 1)]
        outer = [obj.vertex(point(0, t)) for t in (s, s + 1)]
        ring.append([inner[0], outer[0], outer[1], inner[1]])
    obj.objects.append(("outer_ground", ring))


def square_point(cx: float, cy: float, h: float, s: int, segments: int):
    """The point of the square of half-side h round (cx, cy) at the angle of segment s."""
    phi = 2 * np.pi * s / segments
    c, d = np.cos(phi), np.sin(phi)
    r = h / max(abs(c), abs(d))
    return (cx + r * c, cy + r * d, 0.0)


def main():
    root = Path(__file__).resolve().parents[1]
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--buildings", type=int, default=6)
    parser.add_argument("--cell", type=float, default=2.0)
    parser.add_argument("--tolerance", type=float, default=1e-4)
    parser.add_argument("--threshold", type=float, default=1e-6)
    parser.add_argument("--out", type=Path, default=root / "benches/urban-out")
    parser.add_argument("--lampyr", type=Path, default=root / "target/release/lampyr")
    parser.add_argument("--dome", action="store_true")
    parser.add_argument("--offset", type=float, nargs=2, default=(0.0, 0.0), metavar=("EAST", "NORTH"),
                        help="move the block by this many metres along x and y (projected coordinates)")
    parser.add_argument("--write-only", action="store_true", help="write the OBJ and stop")
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    obj, side = urban_block(args.buildings, args.cell, args.dome)
    mesh = args.out / ("urban-dome.obj" if args.dome else "urban.obj")
    obj.write(mesh, args.offset)
    counts = {name: len(f) for name, f in obj.objects}
    scene_patches = sum(n for name, n in counts.items() if name not in ("sky", "outer_ground"))
    print(f"{mesh}: {obj.faces()} faces ({scene_patches} of the block), block {side:g} m", file=sys.stderr)
    if args.write_only:
        return
    if not args.lampyr.is_file():
        raise SystemExit(f"{args.lampyr}: no lampyr binary there; build it with `cargo build --release` "
                         "or name one with --lampyr")
    out = args.out / "F.npz"
    command = [str(args.lampyr), "view-factor-matrix", str(mesh), "--tolerance", str(args.tolerance),
               "--threshold", str(args.threshold), "-o", str(out)]
    start = time.perf_counter()
    process = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    wall = time.perf_counter() - start
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    (args.out / "lampyr-output.txt").write_text(process.stdout + process.stderr)
    if process.returncode != 0:
        raise SystemExit(f"lampyr failed ({process.returncode}):\n{process.stderr[-2000:]}")
    data = np.load(out)
    row_sums, dropped, sky = data["row_sums"], data["dropped"], data["sky_view_factor"]
    labels = data["labels"]
    scene = np.array([not str(l).endswith((":sky", ":outer_ground")) for l in labels])
    result = {
        "command": " ".join(command),
        "patches": int(len(labels)),
        "block_patches": int(scene.sum()),
        "cpus": os.cpu_count(),
        "wall_s": round(wall, 2),
        "cpu_s": round(usage.ru_utime + usage.ru_stime, 2),
        "peak_rss_gib": round(usage.ru_maxrss / 2**20, 3),
        "stored_entries": int(data["indices"].shape[0]),
        "largest_dropped": float(dropped.max()),
        "mean_sky_view_factor_ground": float(sky[[str(l).endswith(":ground") for l in labels]].mean()),
        "largest_row_error_estimate": float(data["estimated_error"].max()),
    }
    if args.dome:
        closure = np.abs(row_sums - 1.0)[scene]
        result["largest_closure_error"] = float(closure.max())
        result["worst_closure_patch"] = str(labels[scene][int(np.argmax(closure))])
    print(json.dumps(result, indent=1))
    (args.out / ("result-dome.json" if args.dome else "result.json")).write_text(json.dumps(result, indent=1) + "\n")


if __name__ == "__main__":
    main()
