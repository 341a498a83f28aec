"""Peer benchmark: lampyr against Radiance (illuminance), pyviewfactor (view-factor matrices) and
Embree (rays), in one run.

Run through `benches/peers/run.sh`, which makes the virtual environment and builds lampyr. Writes
the inputs and outputs to benches/peers/out, the raw results to
benches/runs/<date>-<machine>/peers (peers-quick for --quick), and the tables into
docs/benchmarks.md between the markers <!-- peers:begin --> and <!-- peers:end -->.
"""

import argparse
import datetime
import platform
import subprocess
import sys
import time
from pathlib import Path

import illuminance
import matrix
import rays
import report
from common import Log, git_commit, machine, machine_slug, package_version, write_json

FULL = {"flat_grid": 300, "spiral_grid": 32, "reference_points": 40, "cubes": [4, 8, 16, 24],
        "rays": 1_000_000, "rounds": 5}
QUICK = {"flat_grid": 100, "spiral_grid": 16, "reference_points": 8, "cubes": [4, 8, 16],
         "rays": 200_000, "rounds": 1}
PYVIEWFACTOR_LIMIT_S = 60.0


def versions(root: Path) -> dict:
    env = illuminance.radiance_env()
    rtrace = subprocess.run(["rtrace", "-version"], check=False, capture_output=True, text=True, env=env)
    return {
        "lampyr": git_commit(root),
        "radiance": (rtrace.stdout or rtrace.stderr).strip().splitlines()[0],
        "pyradiance": package_version("pyradiance"),
        "pyviewfactor": package_version("pyviewfactor"),
        "numba": package_version("numba"),
        "embreex": package_version("embreex"),
        "pyvista": package_version("pyvista"),
        "numpy": package_version("numpy"),
        "python": platform.python_version(),
    }


def check_illuminance(summary: dict):
    """Stops the run when lampyr's exact method strays from the closed form, its focused view by more
    than 1 %, or a peer's mean error passes 5 % (as a broken set-up's would: the Radiance scene in
    metres loses 20 % of the spiral's light)."""
    for row in summary["rows"]:
        if not row["timed"]:
            continue
        if row["tool"] == "lampyr":
            limit, error = (1e-9 if row["short"] == "analytic" else 0.01), row["largest_error"]
        else:
            limit, error = 0.05, row["mean_error"]
        if not error <= limit:
            raise SystemExit(f"{summary['name']}: {row['tool']} {row['settings']} is off the reference by "
                             f"{100 * error:.3g} % (limit {100 * limit:.3g} %)")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--root", type=Path, required=True, help="the repository root")
    parser.add_argument("--rounds", type=int, help="rounds per case (default 5; 1 with --quick)")
    parser.add_argument("--quick", action="store_true", help="one round and smaller sizes: a smoke test")
    parser.add_argument("--command", default="benches/peers/run.sh", help="the command line, for the report")
    args = parser.parse_args()

    sizes = dict(QUICK if args.quick else FULL)
    if args.rounds:
        sizes["rounds"] = args.rounds
    root = args.root.resolve()
    out = root / "benches/peers/out"
    today = datetime.date.today().isoformat()
    raw_rel = Path("benches/runs") / f"{today}-{machine_slug()}" / ("peers-quick" if args.quick else "peers")
    raw = root / raw_rel
    log = Log(raw / "log.txt", root)
    lampyr = root / "target/release/lampyr"
    examples = root / "target/release/examples"
    started = time.perf_counter()
    data = {"command": args.command, "date": today, "quick": args.quick, "rounds": sizes["rounds"],
            "sizes": sizes, "raw_dir": str(raw_rel) + "/", "machine": machine(), "versions": versions(root)}
    log.write(f"peer benchmark, {data['machine']}, {data['versions']}, sizes {sizes}", echo=True)

    cases = illuminance.build_cases(lampyr, out / "illuminance", sizes["flat_grid"], sizes["spiral_grid"],
                                    sizes["reference_points"], log)
    data["illuminance"] = []
    for case in cases:
        configs = illuminance.measure(case, lampyr, sizes["rounds"], log)
        summary = illuminance.summarise(case, configs, len(case.reference))
        check_illuminance(summary)
        data["illuminance"].append(summary)
    data["matrix"] = matrix.measure(lampyr, sizes["cubes"], sizes["rounds"], out / "matrix", log,
                                    PYVIEWFACTOR_LIMIT_S)
    data["rays"] = rays.measure(examples, out / "illuminance/spiral.obj", sizes["rays"], sizes["rounds"],
                                out / "rays", log)
    data["seconds"] = time.perf_counter() - started

    section = report.document(data)
    write_json(raw / "results.json", data)
    (raw / "benchmarks-section.md").write_text(section)
    doc = root / "docs/benchmarks.md"
    doc.write_text(report.splice(doc.read_text(), section))
    log.write(f"done in {data['seconds']:.0f} s; wrote {doc} and {raw}", echo=True)


if __name__ == "__main__":
    sys.exit(main())
