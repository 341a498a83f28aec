"""View-factor matrices of a jittered closed unit cube: `lampyr view-factor-matrix` against NIST
View3D 4.0 (github.com/jasondegraw/View3D).

Each face of the unit cube [0, 1]³ is cut into n × n quadrilaterals facing inward (6 n² patches,
the vertex order and orientation of `cube_patches` in matrix.py: counter-clockwise seen from inside,
which is also what View3D wants: "counter-clockwise as viewed from the front of the surface"). Each
interior grid point of a face is moved within the face plane by a uniform random amount of up to
±`--jitter` of a cell in each of its two coordinates (fixed seed), so the patches are general convex
quadrilaterals of different sizes; points on the cube's edges stay put, so the faces still meet, and
neighbouring quadrilaterals share their vertices. With `--jitter-lines` whole grid lines move
instead (every patch stays a rectangle).

Both tools get the same quadrilaterals: lampyr as an OBJ file (one face per patch), View3D as a .vs3
file (format F=3: `V` vertex lines, `S` surface lines with four vertex numbers).

Runs, interleaved round by round (the order rotates each round):
- lampyr at its default tolerance (no extra arguments, 1e-9): the reference matrix;
- lampyr with each `--lampyr-args "..."` set (e.g. "--tolerance 1e-6");
- View3D at each `--view3d-eps` (default 1e-6 and 1e-4), with encl=0 (no enclosure normalisation,
  which would force the row sums to 1 and hide the integration error), emit=0, out=1 (binary
  output: float32 areas and the full float32 matrix; the text output, out=0, has only 6 decimals).

For each run: the median whole-process wall time, the children's CPU time (resource.getrusage), the
tool's own time of the matrix (lampyr: "matrix in X s"; View3D: "X seconds to compute view
factors", CPU time), the largest |row sum − 1|, the largest relative entry error against the
reference over the entries with reference F_ij > 1e-9, the largest absolute entry error, and the
largest reciprocity error |A_i F_ij − A_j F_ji| / max(A_i F_ij, A_j F_ji) over the same entries
(exact polygon areas from this script). F_ij is the share of patch i's light that reaches patch j;
View3D's row m holds F(m → n) (its manual, and checked: the script also reports its distance to
the reference's transpose).
"""

import argparse
import json
import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

import numpy as np

here = Path(__file__).resolve().parent
sys.path.insert(0, str(here))
from common import Log, git_commit, median, rotated, run, write_json  # noqa: E402
from matrix import cube_patches, write_cube_obj  # noqa: E402

REFERENCE_FLOOR = 1e-9


def jittered_cube(n: int, jitter: float, seed: int, lines: bool = False):
    """`cube_patches(n)` with each face's interior grid points moved in the face plane."""
    vertices, quads = cube_patches(n)
    rng = np.random.default_rng(seed)
    h = 1.0 / n
    per_face = (n + 1) ** 2
    for face in range(6):
        axis = face // 2
        u, v = (axis + 1) % 3, (axis + 2) % 3
        block = vertices[face * per_face:(face + 1) * per_face].reshape(n + 1, n + 1, 3)  # [j, i]
        if lines:
            du = np.zeros(n + 1)
            dv = np.zeros(n + 1)
            du[1:n] = rng.uniform(-jitter, jitter, n - 1) * h
            dv[1:n] = rng.uniform(-jitter, jitter, n - 1) * h
            block[:, :, u] += du[None, :]
            block[:, :, v] += dv[:, None]
        else:
            d = rng.uniform(-jitter, jitter, (n - 1, n - 1, 2)) * h
            block[1:n, 1:n, u] += d[:, :, 0]
            block[1:n, 1:n, v] += d[:, :, 1]
    return vertices, quads


def quad_areas(vertices: np.ndarray, quads: np.ndarray) -> np.ndarray:
    p = vertices[quads]
    return 0.5 * np.linalg.norm(np.cross(p[:, 2] - p[:, 0], p[:, 3] - p[:, 1]), axis=1)


def write_vs3(path: Path, vertices, quads, eps: float, encl: int, title: str):
    with path.open("w") as f:
        f.write(f"T {title}\n")
        f.write(f"C eps={eps:g} maxU=12 maxO=8 minO=0 row=0 col=0 encl={encl} emit=0 out=1 list=0\n")
        f.write("F 3\n")
        for k, p in enumerate(vertices, 1):
            f.write(f"V {k} {p[0]:.17g} {p[1]:.17g} {p[2]:.17g}\n")
        for k, q in enumerate(quads, 1):
            a, b, c, d = (int(i) + 1 for i in q)
            f.write(f"S {k} {a} {b} {c} {d} 0 0 0.9 s{k}\n")
        f.write("End of data\n")


def read_view3d_binary(path: Path):
    """View3D's out=1 file: a 32-byte header, N float32 areas, N × N float32 factors (row m: from
    surface m), N float32 emittances."""
    raw = path.read_bytes()
    header = raw[:32].decode("ascii", errors="replace").strip("\x00\r\n ")
    n = int(header.split()[-1])
    data = np.frombuffer(raw, dtype="<f4", offset=32)
    if data.size != n * n + 2 * n:
        raise RuntimeError(f"{path}: {data.size} values for N = {n} ({header!r})")
    areas = data[:n].astype(np.float64)
    f = data[n:n + n * n].reshape(n, n).astype(np.float64)
    return header, areas, f


def lampyr_run(lampyr: Path, obj: Path, out: Path, extra: list[str], log: Log):
    timed = run([lampyr, "view-factor-matrix", obj, *extra, "-o", out], log)
    m = re.search(r"matrix in ([0-9.eE+-]+) s", timed.stderr)
    f = np.load(out)
    areas = np.load(out.with_name(out.stem + "_areas.npy"))
    return timed, float(m.group(1)) if m else float("nan"), f, areas


def view3d_run(view3d: Path, vs3: Path, workdir: Path, log: Log):
    """Runs View3D in `workdir` (it writes View3D.log into the working directory)."""
    workdir.mkdir(parents=True, exist_ok=True)
    out = workdir / "F.bin"
    cwd = os.getcwd()
    os.chdir(workdir)
    try:
        timed = run([view3d, vs3, out], log)
    finally:
        os.chdir(cwd)
    m = re.search(r"([0-9.]+) seconds to compute view factors", timed.stderr)
    header, areas, f = read_view3d_binary(out)
    return timed, float(m.group(1)) if m else float("nan"), f, areas, header


def errors(f: np.ndarray, ref: np.ndarray, areas: np.ndarray) -> dict:
    mask = ref > REFERENCE_FLOOR
    rel = np.abs(f[mask] - ref[mask]) / ref[mask]
    af = areas[:, None] * f
    recip_mask = mask & mask.T
    big = np.maximum(af, af.T)
    recip = np.abs(af - af.T)[recip_mask] / big[recip_mask]
    return {
        "row_sum_error": float(np.max(np.abs(f.sum(axis=1) - 1.0))),
        "max_rel_error": float(rel.max()),
        "max_abs_error": float(np.max(np.abs(f - ref))),
        "max_rel_error_vs_transpose": float((np.abs(f.T[mask] - ref[mask]) / ref[mask]).max()),
        "reciprocity_error": float(recip.max()),
        "reference_entries": int(mask.sum()),
    }


def machine_info() -> dict:
    model = "unknown"
    try:
        for line in subprocess.run(["lscpu"], capture_output=True, text=True).stdout.splitlines():
            if line.startswith("Model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    try:
        nproc = int(subprocess.run(["nproc"], capture_output=True, text=True).stdout.strip())
    except (OSError, ValueError):
        nproc = os.cpu_count()
    return {"cpu": model, "nproc": nproc, "load_at_start": [round(x, 2) for x in os.getloadavg()]}


def view3d_commit(view3d: Path, given: str | None) -> str:
    if given:
        return given
    if os.environ.get("VIEW3D_COMMIT"):
        return os.environ["VIEW3D_COMMIT"]
    for parent in view3d.resolve().parents:
        f = parent / "COMMIT"
        if f.is_file():
            return f.read_text().strip()
    return "unknown"


def orientation_check(lampyr: Path, view3d: Path, out: Path, jitter: float, seed: int, log: Log) -> dict:
    """A 2 × 2 jittered cube in both tools: the row sums must be near 1 (a patch facing the wrong way
    sees nothing), and View3D's rows must match lampyr's rows, not its columns."""
    vertices, quads = jittered_cube(2, jitter, seed)
    d = out / "check_2"
    d.mkdir(parents=True, exist_ok=True)
    write_cube_obj(d / "cube.obj", vertices, quads)
    write_vs3(d / "cube.vs3", vertices, quads, 1e-6, 0, "jittered unit cube 2x2 (orientation check)")
    _, _, ref, _ = lampyr_run(lampyr, d / "cube.obj", d / "F_lampyr.npy", [], log)
    _, _, f, _, _ = view3d_run(view3d, d / "cube.vs3", d / "view3d", log)
    e = errors(f, ref, quad_areas(vertices, quads))
    result = {"lampyr_row_sum_error": float(np.max(np.abs(ref.sum(axis=1) - 1.0))),
              "view3d_row_sum_error": e["row_sum_error"],
              "view3d_rel_error_rows": e["max_rel_error"],
              "view3d_rel_error_transposed": e["max_rel_error_vs_transpose"]}
    log.write(f"# orientation check (2x2 jittered cube): {result}", echo=True)
    if result["lampyr_row_sum_error"] > 1e-3 or result["view3d_row_sum_error"] > 1e-3:
        raise RuntimeError(f"orientation check failed: {result}")
    if result["view3d_rel_error_rows"] > result["view3d_rel_error_transposed"]:
        raise RuntimeError(f"View3D's matrix looks transposed: {result}")
    return result


def fmt(x: float, spec: str = ".2e") -> str:
    return "—" if x != x else format(x, spec)


def table(results: list[dict]) -> str:
    lines = ["| patches | tool | wall (s) | CPU (s) | own matrix time (s) | max \\|row sum − 1\\| "
             "| max rel. error vs reference | max abs. error | max reciprocity error |",
             "|---:|---|---:|---:|---:|---:|---:|---:|---:|"]
    for r in results:
        for t in r["runs"]:
            e = t["errors"]
            lines.append(f"| {r['patches']:,} | {t['label']} | {t['wall_s']:.2f} | {t['cpu_s']:.2f} "
                         f"| {fmt(t['own_s'], '.2f')} | {fmt(e['row_sum_error'])} "
                         f"| {'reference' if t['reference'] else fmt(e['max_rel_error'])} "
                         f"| {'—' if t['reference'] else fmt(e['max_abs_error'])} | {fmt(e['reciprocity_error'])} |")
    return "\n".join(lines)


def main():
    root = here.parents[1]
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--lampyr", type=Path, default=root / "target/release/lampyr")
    parser.add_argument("--view3d", type=Path, default=os.environ.get("VIEW3D", "/work/view3d-build/build/src/view3d"))
    parser.add_argument("--view3d-commit", help="View3D's git commit (default: $VIEW3D_COMMIT or a COMMIT file above the binary)")
    parser.add_argument("--sizes", type=int, nargs="+", default=[16, 24], help="patches per face edge")
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--lampyr-args", action="append", default=[],
                        help="an extra lampyr run with these arguments (repeatable), e.g. \"--tolerance 1e-6\"")
    parser.add_argument("--view3d-eps", type=float, nargs="*", default=[1e-6, 1e-4])
    parser.add_argument("--view3d-encl", type=int, default=0, choices=[0, 1],
                        help="View3D's encl (1: it normalises the rows to sum 1); default 0")
    parser.add_argument("--jitter", type=float, default=0.25, help="largest move, in cells")
    parser.add_argument("--jitter-lines", action="store_true", help="move whole grid lines (rectangles)")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--out", type=Path, default=Path("/tmp/view3d-bench"))
    args = parser.parse_args()

    lampyr, view3d, out = args.lampyr.resolve(), args.view3d.resolve(), args.out.resolve()
    out.mkdir(parents=True, exist_ok=True)
    log = Log(out / "log.txt", root)
    lampyr_version = subprocess.run([lampyr, "--version"], capture_output=True, text=True).stdout.strip()
    data = {
        "command": " ".join(shlex.quote(a) for a in sys.argv),
        "machine": machine_info(),
        "lampyr": {"binary": str(lampyr), "version": lampyr_version, "repo_commit": git_commit(root)},
        "view3d": {"binary": str(view3d), "commit": view3d_commit(view3d, args.view3d_commit),
                   "control": f"maxU=12 maxO=8 minO=0 encl={args.view3d_encl} emit=0 out=1 list=0"},
        "cube": {"jitter_cells": args.jitter, "jitter_mode": "lines" if args.jitter_lines else "vertices",
                 "seed": args.seed},
        "rounds": args.rounds,
        "reference_floor": REFERENCE_FLOOR,
    }
    log.write(f"# {data['machine']}, lampyr {lampyr_version}, View3D {data['view3d']['commit']}", echo=True)
    data["orientation_check"] = orientation_check(lampyr, view3d, out, args.jitter, args.seed, log)

    configs = [{"label": "lampyr default (1e-9)", "tool": "lampyr", "args": [], "reference": True}]
    for k, a in enumerate(args.lampyr_args, 1):
        configs.append({"label": f"lampyr {a}", "tool": "lampyr", "args": shlex.split(a), "reference": False, "k": k})
    for eps in args.view3d_eps:
        configs.append({"label": f"View3D eps={eps:g}", "tool": "view3d", "eps": eps, "reference": False})

    results = []
    for n in args.sizes:
        vertices, quads = jittered_cube(n, args.jitter, args.seed, args.jitter_lines)
        areas = quad_areas(vertices, quads)
        d = out / f"cube_{n}"
        d.mkdir(parents=True, exist_ok=True)
        obj = d / "cube.obj"
        write_cube_obj(obj, vertices, quads)
        for c in configs:
            if c["tool"] == "view3d":
                c["vs3"] = d / f"cube_eps{c['eps']:g}.vs3"
                write_vs3(c["vs3"], vertices, quads, c["eps"], args.view3d_encl, f"jittered unit cube {n}x{n}")
        times = {c["label"]: {"wall": [], "cpu": [], "own": []} for c in configs}
        matrices, tool_areas, headers = {}, {}, {}
        for r in range(args.rounds):
            log.write(f"# cube {n}x{n} ({len(quads)} patches): round {r + 1} of {args.rounds}", echo=True)
            for c in rotated(configs, r):
                if c["tool"] == "lampyr":
                    name = "F_reference.npy" if c["reference"] else f"F_args{c['k']}.npy"
                    timed, own, f, a = lampyr_run(lampyr, obj, d / name, c["args"], log)
                else:
                    timed, own, f, a, headers[c["label"]] = view3d_run(view3d, c["vs3"], d / f"view3d_eps{c['eps']:g}", log)
                t = times[c["label"]]
                t["wall"].append(timed.wall_s)
                t["cpu"].append(timed.cpu_s)
                t["own"].append(own)
                log.write(f"{c['label']}: wall {timed.wall_s:.3f} s, cpu {timed.cpu_s:.3f} s, own {own:.3f} s", echo=True)
                matrices[c["label"]], tool_areas[c["label"]] = f, a
        ref = matrices["lampyr default (1e-9)"]
        runs = []
        for c in configs:
            t = times[c["label"]]
            runs.append({
                "label": c["label"],
                "reference": c["reference"],
                "wall_s": median(t["wall"]),
                "cpu_s": median(t["cpu"]),
                "own_s": median(t["own"]),
                "times": t,
                "errors": errors(matrices[c["label"]], ref, areas),
                "areas_max_rel_diff": float(np.max(np.abs(tool_areas[c["label"]] - areas) / areas)),
                **({"view3d_header": headers[c["label"]]} if c["label"] in headers else {}),
            })
        results.append({"n": n, "patches": len(quads), "runs": runs})
        write_json(out / "results.json", {**data, "results": results})

    text = table(results)
    print()
    print(text)
    (out / "table.md").write_text(text + "\n")
    write_json(out / "results.json", {**data, "results": results})
    print(f"\nresults: {out / 'results.json'}, {out / 'table.md'}, log {out / 'log.txt'}")


if __name__ == "__main__":
    main()
