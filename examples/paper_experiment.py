"""The paper's experiment (Dashkevich & Anisimov 2013): a spiral compact fluorescent lamp hung
base-up 1 m above a 2 m x 2 m receiver plane; the light its tube sends onto the plane by form
factors from each receiving point to the tube, with the lamp shadowing itself:

- by the paper's hemicube, which counts covered pixels ("pixel-count");
- by the hemicube with the correct weighting of each pixel by its delta form factor
  (Cohen & Greenberg 1985);
- exactly: Lambert's formula on the visible part of every triangle ("focused"; with --analytic
  also by beam clipping, the slow reference).

E = M F (lx) with M = Φ / A the tube's exitance (lm/m²); the energy received is Φ_plane = Σ E A
(lm). The lamp's efficiency is its escape efficiency 1 − S, S the share of its light that lands
on the lamp itself.

    python examples/paper_experiment.py            # 25 x 25 points, hemicube 256 pixels
    python examples/paper_experiment.py --quick    # a coarse lamp and 5 x 5 points, seconds
    python examples/paper_experiment.py --json results.json --plot results.png

Set LAMPYR_EXAMPLE_QUICK=1 for --quick. The plot needs matplotlib (pip install 'lampyr[plot]');
without it the numbers are still printed.
"""

from __future__ import annotations

import argparse
import json
import os
import sys

import numpy as np

import lampyr

#: Height of the middle of the tube above the plane, m.
MOUNTING_HEIGHT_M = 1.0


def hung_lamp(segments_around: int) -> tuple[lampyr.Lamp, lampyr.Mesh]:
    """The 23 W spiral preset turned base-up, the middle of its tube MOUNTING_HEIGHT_M above z = 0."""
    lamp = lampyr.Lamp("spiral", "23W", segments_around=segments_around)
    mesh = lamp.mesh().transformed(rotate_deg=(180.0, 0.0, 0.0))
    low, high = mesh.select_objects(["tube"]).bounds
    return lamp, mesh.transformed(translate_m=(0.0, 0.0, MOUNTING_HEIGHT_M - 0.5 * (low[2] + high[2])))


def experiment(quick: bool, analytic: bool) -> dict:
    """Runs the experiment; returns its numbers."""
    cells, resolution, segments = (5, 64, 8) if quick else (25, 256, 16)
    lamp, mesh = hung_lamp(segments)
    tube = mesh.select_objects(["tube"])
    rest = mesh.select_objects(["tube-ends", "base"])
    flux = lamp.nominal_flux_lm
    exitance = flux / tube.area
    plane = lampyr.grid(centre=(0.0, 0.0, 0.0), size=(2.0, 2.0), cells=(cells, cells), normal=(0.0, 0.0, 1.0))

    # Form factors from every point of the plane to the tube, the rest of the lamp blocking.
    results = {}
    for method in ["pixel-count", "hemicube"] + (["analytic"] if analytic else []):
        factors = lampyr.point_form_factors(
            plane.points, plane.normals, tube, blockers=[rest], method=method, resolution=resolution
        )
        results[method] = exitance * factors
    # Exact: the tube's image from each point, every visible part by Lambert's formula.
    results["exact"] = lampyr.illuminance(plane.points, plane.normals, mesh, flux_lm=flux, resolution=192)

    # The lamp's efficiency: how much of its light escapes it.
    interception = lampyr.self_interception(mesh, flux_lm=flux, rays_per_patch=256 if quick else 4096)

    exact_energy = float(np.sum(results["exact"]) * plane.cell_area)
    methods = {}
    for method, lux in results.items():
        energy = float(np.sum(lux) * plane.cell_area)
        methods[method] = {
            "energy_lm": energy,
            "mean_lx": float(np.mean(lux)),
            "max_lx": float(np.max(lux)),
            "relative_error": energy / exact_energy - 1.0,
            "illuminance_lx": lux.tolist(),
        }
    return {
        "lamp": {
            "preset": lamp.preset,
            "triangles": len(mesh),
            "tube_area_m2": tube.area,
            "flux_lm": flux,
            "exitance_lm_m2": exitance,
            "self_interception": interception.self_interception,
            "escape_efficiency": interception.escape_efficiency,
            "escaped_flux_lm": interception.escaped_flux_lm,
        },
        "plane": {"cells": [cells, cells], "size_m": [2.0, 2.0], "u_m": plane.u.tolist(), "v_m": plane.v.tolist()},
        "hemicube_resolution": resolution,
        "methods": methods,
        "utilisation": exact_energy / flux,
    }


def report(numbers: dict) -> str:
    lamp = numbers["lamp"]
    lines = [
        f"spiral lamp {lamp['preset']}: {lamp['triangles']} triangles, tube {lamp['tube_area_m2'] * 1e4:.2f} cm², "
        f"{lamp['flux_lm']:.0f} lm, M = {lamp['exitance_lm_m2']:.0f} lm/m²",
        f"self-interception S = {lamp['self_interception']:.4f}; efficiency 1 - S = {lamp['escape_efficiency']:.4f} "
        f"({lamp['escaped_flux_lm']:.1f} lm escape)",
        f"receiver plane 2 m x 2 m, {numbers['plane']['cells'][0]} x {numbers['plane']['cells'][1]} points; "
        f"hemicube {numbers['hemicube_resolution']} pixels",
        f"{'method':<12} {'energy, lm':>11} {'mean, lx':>9} {'max, lx':>9} {'vs exact':>9}",
    ]
    for method, m in numbers["methods"].items():
        lines.append(
            f"{method:<12} {m['energy_lm']:11.3f} {m['mean_lx']:9.3f} {m['max_lx']:9.3f} {100 * m['relative_error']:8.2f}%"
        )
    lines.append(f"the plane receives {100 * numbers['utilisation']:.2f} % of the lamp's flux")
    return "\n".join(lines)


def plot(numbers: dict, path: str) -> bool:
    """The exact illuminance map and the energy by each method, into `path`; False without matplotlib."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed (pip install 'lampyr[plot]'): no plot", file=sys.stderr)
        return False
    import lampyr.plot

    u, v = np.array(numbers["plane"]["u_m"]), np.array(numbers["plane"]["v_m"])
    exact = np.array(numbers["methods"]["exact"]["illuminance_lx"]).reshape(len(v), len(u))
    figure, (left, right) = plt.subplots(1, 2, figsize=(11, 4.5))
    lampyr.plot.illuminance_map(u, v, exact, ax=left)
    left.set_title("exact illuminance on the plane")
    names = list(numbers["methods"])
    right.bar(names, [numbers["methods"][n]["energy_lm"] for n in names], color="0.5")
    right.set_ylabel("energy received, lm")
    right.set_title(f"efficiency 1 - S = {numbers['lamp']['escape_efficiency']:.3f}")
    figure.tight_layout()
    figure.savefig(path, dpi=100)
    plt.close(figure)
    return True


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", default=bool(os.environ.get("LAMPYR_EXAMPLE_QUICK")),
                        help="a coarse lamp and 5 x 5 points (also LAMPYR_EXAMPLE_QUICK=1)")
    parser.add_argument("--analytic", action="store_true", help="also the exact beam-clipping reference (slow)")
    parser.add_argument("--json", metavar="PATH", help="write the numbers as JSON")
    parser.add_argument("--plot", metavar="PNG", default="paper_experiment.png", help="the picture's file")
    parser.add_argument("--no-plot", action="store_true", help="no picture")
    args = parser.parse_args(argv)

    numbers = experiment(args.quick, args.analytic)
    print(report(numbers))
    if args.json:
        with open(args.json, "w", encoding="utf-8") as f:
            json.dump(numbers, f, indent=1)
    if not args.no_plot and plot(numbers, args.plot):
        print(f"plot: {args.plot}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
