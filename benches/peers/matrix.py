"""View-factor matrices of closed unit cubes: `lampyr view-factor-matrix` against pyviewfactor.

Each face of the unit cube is cut into n × n square patches facing inward (6 n² patches). Both
tools get the same quadrilaterals: lampyr from an OBJ file (one patch per face of the file),
pyviewfactor as the cells of a pyvista PolyData.

pyviewfactor's `compute_viewfactor_matrix` (SA-30 semi-analytic contour integration, parallel
over pairs with Numba) is called without obstacles, so it makes no obstruction test: none is
needed in a convex enclosure, where every pair of patches that face each other sees the other
whole. Its vectorised test of facing pairs stays on. Numba compiles its kernels on a small cube
before the timings.

Row-sum error: max_i |Σ_j F_ij − 1|, F_ij the share of patch i's light that reaches patch j (a
closed enclosure's rows sum to 1). pyviewfactor returns F[i, j] = F(j → i), so its row sums are
its column sums.
"""

import re
import time
from pathlib import Path

import numpy as np

from common import Log, median, rotated, run


def cube_patches(n: int):
    """Vertices and inward-facing quadrilaterals (counter-clockwise seen from inside) of the unit
    cube [0, 1]³ with n × n patches a face."""
    vertices, quads = [], []
    s = np.linspace(0.0, 1.0, n + 1)
    for axis in range(3):
        u, v = (axis + 1) % 3, (axis + 2) % 3
        for side in (0.0, 1.0):
            base = len(vertices)
            for j in range(n + 1):
                for i in range(n + 1):
                    p = [0.0, 0.0, 0.0]
                    p[axis], p[u], p[v] = side, s[i], s[j]
                    vertices.append(p)
            for j in range(n):
                for i in range(n):
                    a, b = base + j * (n + 1) + i, base + j * (n + 1) + i + 1
                    c, d = b + n + 1, a + n + 1
                    # (u, v, axis) is right-handed: a→b→c→d turns about +axis. On the low side the
                    # inward normal is +axis; on the high side reverse the loop.
                    quads.append([a, b, c, d] if side == 0.0 else [a, d, c, b])
    return np.array(vertices), np.array(quads)


def write_cube_obj(path: Path, vertices: np.ndarray, quads: np.ndarray):
    with path.open("w") as f:
        f.write("o cube\n")
        for v in vertices:
            f.write(f"v {v[0]:.17g} {v[1]:.17g} {v[2]:.17g}\n")
        for q in quads:
            f.write("f " + " ".join(str(i + 1) for i in q) + "\n")


def row_sum_error(f: np.ndarray) -> float:
    return float(np.max(np.abs(f.sum(axis=1) - 1.0)))


def pyvista_mesh(vertices: np.ndarray, quads: np.ndarray):
    import pyvista as pv

    return pv.PolyData(vertices, np.c_[np.full(len(quads), 4), quads].ravel())


def pyviewfactor_matrix(mesh):
    """Seconds and the matrix F_ij (from i to j) of pyviewfactor."""
    import pyviewfactor as pvf

    start = time.perf_counter()
    f = pvf.compute_viewfactor_matrix(mesh)
    return time.perf_counter() - start, f.T


def lampyr_matrix(lampyr: Path, obj: Path, out: Path, log: Log):
    """Seconds of the matrix itself (lampyr's own report: the scene and the matrix, without reading
    and writing files), the whole process's seconds, and F."""
    timed = run([lampyr, "view-factor-matrix", obj, "--method", "analytic", "-o", out], log)
    seconds = float(re.search(r"matrix in ([0-9.]+) s", timed.stderr).group(1))
    return seconds, timed.wall_s, np.load(out)


def measure(lampyr: Path, sizes, rounds: int, out: Path, log: Log, pvf_limit_s: float) -> list[dict]:
    """Both tools on each cube size, alternating round by round. pyviewfactor runs once (not every
    round) on sizes whose first run took longer than `pvf_limit_s`."""
    out.mkdir(parents=True, exist_ok=True)
    pyviewfactor_matrix(pyvista_mesh(*cube_patches(2)))  # Numba compiles here
    results = []
    for n in sizes:
        vertices, quads = cube_patches(n)
        obj = out / f"cube_{n}.obj"
        write_cube_obj(obj, vertices, quads)
        mesh = pyvista_mesh(vertices, quads)
        times = {"lampyr": [], "lampyr_process": [], "pyviewfactor": []}
        f_lampyr = f_pvf = None
        for r in range(rounds):
            log.write(f"# cube {n}x{n}: round {r + 1} of {rounds}", echo=True)
            for tool in rotated(["lampyr", "pyviewfactor"], r):
                if tool == "lampyr":
                    seconds, process, f_lampyr = lampyr_matrix(lampyr, obj, out / f"cube_{n}_F.npy", log)
                    times["lampyr"].append(seconds)
                    times["lampyr_process"].append(process)
                elif r == 0 or times["pyviewfactor"][0] <= pvf_limit_s:
                    seconds, f_pvf = pyviewfactor_matrix(mesh)
                    log.write(f"pyviewfactor compute_viewfactor_matrix, {len(quads)} patches: {seconds:.3f} s")
                    times["pyviewfactor"].append(seconds)
        results.append({
            "n": n,
            "patches": len(quads),
            "lampyr_s": median(times["lampyr"]),
            "lampyr_process_s": median(times["lampyr_process"]),
            "pyviewfactor_s": median(times["pyviewfactor"]),
            "pyviewfactor_runs": len(times["pyviewfactor"]),
            "lampyr_row_sum_error": row_sum_error(f_lampyr),
            "pyviewfactor_row_sum_error": row_sum_error(f_pvf),
            "largest_difference": float(np.max(np.abs(f_lampyr - f_pvf))),
            "times": times,
        })
    return results
