"""Closest-hit rays per second: lampyr's BVH (the `trace_rays` example) against Embree (embreex).

Two meshes and ray sets, each written as `.npy` files (vertices and rays rounded to f32, so both
engines see exactly the same input):

- `sphere`: the criterion benchmark's 100,820-triangle bumpy geodesic sphere with incoherent rays
  (origins uniform in its bounding box, directions uniform on the sphere), written by the
  `export_rays` example;
- `spiral`: the spiral lamp of the illuminance case (20,904 triangles) with the rays of an
  illuminance calculation: from the receiver grid towards points drawn uniformly on the tube;
- `bundles`: the same lamp with coherent rays, as its self-interception casts them: bundles of 64
  rays, each from one tube triangle (points uniform on it, lifted 20 µm off it so that the rounding
  to f32 cannot put them behind it) into the cosine-weighted hemisphere stratified 8 × 8.

embreex's `EmbreeScene.run` loops over the rays with `rtcIntersect1` on the calling thread and holds
the GIL, so it runs on one thread; lampyr runs on one thread and on every core. Both are timed on
the query alone (lampyr's report of its own loop; embreex around `run`, after a first query that
commits the scene, whose time is given as its build). The hit triangle ids are compared.
"""

import os
import re
import time
from pathlib import Path

import numpy as np

from common import Log, median, rotated, run
from illuminance import triangulated_groups

SPIRAL_RAY_SEED = 20904
BUNDLE_SIZE = 64
BUNDLE_LIFT_M = 2e-5


def write_rays(out: Path, vertices, triangles, origins, directions):
    """Writes a mesh and its rays as the peers read them: float32 points, int32 corners."""
    out.mkdir(parents=True, exist_ok=True)
    np.save(out / "vertices.npy", vertices.astype(np.float32))
    np.save(out / "triangles.npy", triangles.astype(np.int32))
    np.save(out / "origins.npy", origins.astype(np.float32))
    np.save(out / "directions.npy", directions.astype(np.float32))


def spiral_rays(obj: Path, count: int, out: Path):
    """Writes the spiral lamp's mesh and `count` rays from the grid of z = 0 towards its tube."""
    vertices, groups = triangulated_groups(obj.read_text())
    triangles = np.array([t for _, _, tris in groups for t in tris])
    tube = np.concatenate([np.full(len(tris), name == "tube") for name, _, tris in groups])
    rng = np.random.default_rng(SPIRAL_RAY_SEED)
    emitting = np.nonzero(tube)[0]
    a, b, c = (vertices[triangles[emitting, k]] for k in range(3))
    area = 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1)
    pick = rng.choice(len(emitting), count, p=area / area.sum())
    u, v = rng.random(count), rng.random(count)
    flip = u + v > 1.0
    u[flip], v[flip] = 1.0 - u[flip], 1.0 - v[flip]
    targets = a[pick] + u[:, None] * (b[pick] - a[pick]) + v[:, None] * (c[pick] - a[pick])
    origins = np.c_[rng.uniform(-1.0, 1.0, (count, 2)), np.zeros(count)]
    directions = targets - origins
    directions /= np.linalg.norm(directions, axis=1)[:, None]
    write_rays(out, vertices, triangles, origins, directions)


def spiral_bundles(obj: Path, count: int, out: Path):
    """Writes the spiral lamp's mesh and `count` rays in bundles leaving its tube triangles."""
    vertices, groups = triangulated_groups(obj.read_text())
    triangles = np.array([t for _, _, tris in groups for t in tris])
    tube = np.concatenate([np.full(len(tris), name == "tube") for name, _, tris in groups])
    rng = np.random.default_rng(SPIRAL_RAY_SEED + 1)
    emitting = np.nonzero(tube)[0]
    a, b, c = (vertices[triangles[emitting, k]] for k in range(3))
    cross = np.cross(b - a, c - a)
    area = 0.5 * np.linalg.norm(cross, axis=1)
    bundles = -(-count // BUNDLE_SIZE)
    pick = np.repeat(rng.choice(len(emitting), bundles, p=area / area.sum()), BUNDLE_SIZE)[:count]
    u, v = rng.random(count), rng.random(count)
    flip = u + v > 1.0
    u[flip], v[flip] = 1.0 - u[flip], 1.0 - v[flip]
    normal = cross[pick] / np.linalg.norm(cross[pick], axis=1)[:, None]
    origins = a[pick] + u[:, None] * (b[pick] - a[pick]) + v[:, None] * (c[pick] - a[pick])
    origins += BUNDLE_LIFT_M * normal
    # Cosine-weighted directions, stratified on an 8 × 8 grid within each bundle.
    side = int(round(BUNDLE_SIZE ** 0.5))
    cell = np.arange(count) % BUNDLE_SIZE
    s1 = (cell % side + rng.random(count)) / side
    s2 = (cell // side + rng.random(count)) / side
    radius, phi = np.sqrt(s1), 2.0 * np.pi * s2
    local = np.c_[radius * np.cos(phi), radius * np.sin(phi), np.sqrt(np.maximum(0.0, 1.0 - s1))]
    helper = np.where(np.abs(normal[:, :1]) < 0.9, [[1.0, 0.0, 0.0]], [[0.0, 1.0, 0.0]])
    t1 = np.cross(normal, helper)
    t1 /= np.linalg.norm(t1, axis=1)[:, None]
    t2 = np.cross(normal, t1)
    directions = local[:, :1] * t1 + local[:, 1:2] * t2 + local[:, 2:] * normal
    directions /= np.linalg.norm(directions, axis=1)[:, None]
    write_rays(out, vertices, triangles, origins, directions)


def embree_scene(data: Path):
    """The embreex scene of a ray folder, its rays, and the seconds of building it."""
    from embreex import rtcore_scene as rtcs
    from embreex.mesh_construction import TriangleMesh

    vertices = np.load(data / "vertices.npy")
    triangles = np.load(data / "triangles.npy")
    origins = np.ascontiguousarray(np.load(data / "origins.npy"))
    directions = np.ascontiguousarray(np.load(data / "directions.npy"))
    start = time.perf_counter()
    scene = rtcs.EmbreeScene()
    TriangleMesh(scene, vertices, triangles)
    scene.run(origins[:1], directions[:1])  # the first query commits the scene (builds the BVH)
    return scene, origins, directions, len(triangles), time.perf_counter() - start


def time_embree(scene, origins, directions):
    """Rays per second of wall time and of CPU time, and the hit triangle ids (−1: miss)."""
    start, cpu_start = time.perf_counter(), time.process_time()
    ids = scene.run(origins, directions)
    wall, cpu = time.perf_counter() - start, time.process_time() - cpu_start
    return len(origins) / wall, len(origins) / max(cpu, 1e-3), np.asarray(ids)


def run_lampyr(trace_rays: Path, data: Path, threads: int, log: Log):
    """Rays per second of wall time and of CPU time, and the BVH build seconds, of trace_rays."""
    out = run([trace_rays, data, threads, 1, 0, 1], log).stdout
    rate = float(re.search(r"median (\d+) rays/s", out).group(1))
    cpu_rate = float(re.search(r"(\d+) rays per CPU-second", out).group(1))
    build = float(re.search(r"build ([0-9.]+) ms", out).group(1)) / 1e3
    return rate, cpu_rate, build


def measure(examples: Path, spiral_obj: Path, count: int, rounds: int, out: Path,
            log: Log, baseline: Path | None = None) -> list[dict]:
    """Both engines on every ray set, alternating round by round; with `baseline` (the examples
    folder of another build of lampyr, such as the commit before a change) its `trace_rays` on one
    thread as well, as the engine `baseline`."""
    sphere, spiral, bundles = out / "sphere", out / "spiral", out / "bundles"
    run([examples / "export_rays", sphere, count], log)
    spiral_rays(spiral_obj, count, spiral)
    spiral_bundles(spiral_obj, count, bundles)
    threads = sorted({1, os.cpu_count() or 1})
    results = []
    for name, data, title in [("sphere", sphere, "bumpy sphere, incoherent rays"),
                              ("spiral", spiral, "spiral lamp, rays from the receiver grid to the tube"),
                              ("bundles", bundles, "spiral lamp, coherent bundles of 64 rays from tube triangles")]:
        scene, origins, directions, triangles, build = embree_scene(data)
        rates = {"embreex": [], **{f"lampyr_{t}": [] for t in threads}, **({"baseline_1": []} if baseline else {})}
        cpu_rates = {k: [] for k in rates}
        builds = {k: [] for k in rates if k != "embreex"}
        embree_ids = None
        for r in range(rounds):
            log.write(f"# rays on the {name}: round {r + 1} of {rounds}", echo=True)
            for tool in rotated(list(rates), r):
                if tool == "embreex":
                    rate, cpu_rate, embree_ids = time_embree(scene, origins, directions)
                    log.write(f"embreex: {rate:.0f} rays/s, {cpu_rate:.0f} rays per CPU-second")
                else:
                    folder = baseline if tool.startswith("baseline") else examples
                    rate, cpu_rate, b = run_lampyr(folder / "trace_rays", data, int(tool.split("_")[1]), log)
                    builds[tool].append(b)
                    log.write(f"{tool}: {rate:.0f} rays/s, {cpu_rate:.0f} rays per CPU-second")
                rates[tool].append(rate)
                cpu_rates[tool].append(cpu_rate)
        lampyr_ids = np.load(data / "lampyr_ids.npy")  # written by the last lampyr run of the case
        same = int(np.count_nonzero(lampyr_ids == embree_ids))
        results.append({
            "name": name,
            "title": title,
            "triangles": triangles,
            "rays": len(origins),
            "hits": int(np.count_nonzero(lampyr_ids >= 0)),
            "same_hit": same,
            "rows": [{
                "engine": tool,
                "threads": 1 if tool == "embreex" else int(tool.split("_")[1]),
                "rays_per_s": median(rates[tool]),
                "rays_per_cpu_s": median(cpu_rates[tool]),
                "build_s": build if tool == "embreex" else median(builds[tool]),
                "rates": rates[tool],
            } for tool in rates],
        })
        if same < 0.999 * len(origins):
            raise SystemExit(f"rays on the {name}: lampyr and embreex disagree on {len(origins) - same} rays")
    return results


def main():
    """The rays cases alone, and optionally a second build of lampyr beside them."""
    import argparse
    import sys

    from common import machine
    from illuminance import write_spiral
    from report import rays_section

    parser = argparse.ArgumentParser(description="Rays per second: lampyr against embreex (and a baseline build).")
    parser.add_argument("--root", type=Path, default=Path(__file__).resolve().parents[2], help="the repository root")
    parser.add_argument("--rays", type=int, default=1_000_000, help="rays per case")
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--baseline", type=Path,
                        help="the examples folder (target/release/examples) of another build, run on one thread")
    args = parser.parse_args()
    root = args.root.resolve()
    out = root / "benches/peers/out"
    log = Log(out / "rays-log.txt", root)
    log.write(f"rays, {machine()}", echo=True)
    write_spiral(root / "target/release/lampyr", out / "illuminance", log)
    results = measure(root / "target/release/examples", out / "illuminance/spiral.obj", args.rays, args.rounds,
                      out / "rays", log, args.baseline)
    print(rays_section(results))
    sys.exit(0)


if __name__ == "__main__":
    main()
