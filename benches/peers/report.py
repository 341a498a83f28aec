"""The Markdown of the peer benchmark: tables per case, the targets, the machine and the versions."""

import math

BEGIN, END = "<!-- peers:begin -->", "<!-- peers:end -->"


def percent(x: float) -> str:
    if not math.isfinite(x):
        return "—"
    if x == 0.0:
        return "0"
    if x < 1e-9:
        return f"{x:.0e}"
    return f"{100 * x:.2g} %" if x < 0.01 else f"{100 * x:.3g} %"


def rate(x: float) -> str:
    if not math.isfinite(x):
        return "—"
    return f"{x:,.0f}" if x >= 100 else f"{x:.3g}"


def seconds(x: float) -> str:
    if not math.isfinite(x):
        return "—"
    return f"{x:.3f} s" if x < 10 else f"{x:.1f} s"


def table(header, rows, left: int = 2) -> str:
    """A Markdown table; columns after the first `left` are right-aligned."""
    align = ["---" if k < left else "---:" for k in range(len(header))]
    lines = ["| " + " | ".join(header) + " |", "| " + " | ".join(align) + " |"]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)


def best_lampyr_for(rows, peer_row):
    """The fastest lampyr row whose largest error is at most the peer row's, or None."""
    fits = [r for r in rows if r["tool"] == "lampyr" and r["timed"] and r["largest_error"] <= peer_row["largest_error"]]
    return max(fits, key=lambda r: r["points_per_s"], default=None)


def illuminance_section(case: dict) -> str:
    rows = []
    for r in case["rows"]:
        ratio = ""
        if r["tool"] != "lampyr" and r["timed"]:
            best = best_lampyr_for(case["rows"], r)
            ratio = f"{best['points_per_s'] / r['points_per_s']:.2f}× ({best['short']})" \
                if best else "no lampyr row as accurate"
        rows.append([r["tool"], f"`{r['settings']}`" if r["tool"] == "rtrace" else r["settings"],
                     percent(r["largest_error"]), percent(r["mean_error"]),
                     rate(r["points_per_s"]) if r["timed"] else "not timed",
                     rate(r["points_per_s_whole_run"]) if r["timed"] else "", ratio])
    header = ["tool", "settings", "largest error", "mean error", "points/s", "points/s, whole run",
              "lampyr ÷ this"]
    return (f"#### {case['title']}\n\nReference: {case['reference']}.\n\n" + table(header, rows) + "\n")


def illuminance_targets(case: dict):
    """(met, text) of the speed target of an illuminance case, and of accuracy where it shadows itself."""
    peers = [r for r in case["rows"] if r["tool"] == "rtrace" and r["timed"]]
    ratios = []
    for p in peers:
        best = best_lampyr_for(case["rows"], p)
        ratios.append((best["points_per_s"] / p["points_per_s"] if best else 0.0, p, best))
    worst = min(ratios, key=lambda x: x[0])
    met = worst[0] > 1.0
    if worst[2] is None:
        text = f"no lampyr row is as accurate as rtrace `{worst[1]['settings']}`"
    else:
        text = (f"slowest ratio {worst[0]:.2f}×: lampyr {worst[2]['short']} against rtrace "
                f"`{worst[1]['settings']}` ({percent(worst[1]['largest_error'])} largest error)")
    out = [(case["name"], f"{case['name']}: faster than rtrace at equal or lower error", met, text)]
    if case["name"] == "spiral":
        default = next(r for r in case["rows"] if r["tool"] == "lampyr")
        best_peer = min(peers, key=lambda r: r["largest_error"])
        out.append(("spiral", "spiral: more accurate than rtrace (self-shadowing)",
                    default["largest_error"] < best_peer["largest_error"],
                    (f"lampyr's default {percent(default['largest_error'])} against rtrace's best "
                     f"{percent(best_peer['largest_error'])} (largest error)")))
    return out


def matrix_section(results) -> str:
    rows = []
    for r in results:
        pvf = seconds(r["pyviewfactor_s"]) + ("" if r["pyviewfactor_runs"] > 1 else " (1 run)")
        rows.append([f"{r['n']} × {r['n']} a face", f"{r['patches']:,}", seconds(r["lampyr_s"]),
                     seconds(r["lampyr_process_s"]), pvf, f"{r['pyviewfactor_s'] / r['lampyr_s']:,.0f}×",
                     f"{r['lampyr_row_sum_error']:.1e}", f"{r['pyviewfactor_row_sum_error']:.1e}",
                     f"{r['largest_difference']:.1e}"])
    header = ["cube", "patches", "lampyr", "lampyr, whole process", "pyviewfactor", "pyviewfactor ÷ lampyr",
              "lampyr row-sum error", "pyviewfactor row-sum error", "largest difference"]
    return table(header, rows) + "\n"


def matrix_targets(results):
    out = []
    for r in results:
        met = r["lampyr_s"] < r["pyviewfactor_s"] and r["lampyr_row_sum_error"] <= r["pyviewfactor_row_sum_error"]
        out.append(("cube", f"cube {r['n']}×{r['n']}: faster than pyviewfactor at equal or lower error", met,
                    (f"{r['pyviewfactor_s'] / r['lampyr_s']:,.0f}× faster, row sums "
                     f"{r['lampyr_row_sum_error']:.0e} against {r['pyviewfactor_row_sum_error']:.0e}")))
    return out


def rays_section(results) -> str:
    parts = []
    for res in results:
        embree = next(r for r in res["rows"] if r["engine"] == "embreex")
        rows = []
        for r in res["rows"]:
            name = {"embreex": "embreex (`rtcIntersect1`)", "baseline": "lampyr, baseline build"}.get(
                r["engine"].split("_")[0], "lampyr (`closest_hit_batch`)")
            rows.append([name, r["threads"], rate(r["rays_per_s"]), f"{r['rays_per_s'] / embree['rays_per_s']:.2f}",
                         rate(r["rays_per_cpu_s"]), f"{r['rays_per_cpu_s'] / embree['rays_per_cpu_s']:.2f}",
                         f"{1e3 * r['build_s']:.0f} ms"])
        header = ["engine", "threads", "rays/s", "× embreex", "rays per CPU-second", "× embreex", "build"]
        parts.append(f"#### {res['title'].capitalize()}: {res['triangles']:,} triangles, {res['rays']:,} rays\n\n"
                     + table(header, rows)
                     + f"\n\nSame hit triangle for {res['same_hit']:,} of {res['rays']:,} rays "
                       f"({res['hits']:,} hits).\n")
    return "\n".join(parts)


def rays_targets(results):
    out = []
    for res in results:
        embree = next(r for r in res["rows"] if r["engine"] == "embreex")
        best = max((r for r in res["rows"] if r["engine"] != "embreex"), key=lambda r: r["rays_per_s"])
        out.append(("rays", f"rays, {res['name']}: faster than embreex", best["rays_per_s"] > embree["rays_per_s"],
                    (f"{best['rays_per_s'] / embree['rays_per_s']:.2f}× on {best['threads']} "
                     f"thread{'s' if best['threads'] > 1 else ''}; "
                     f"per core {best['rays_per_cpu_s'] / embree['rays_per_cpu_s']:.2f}×")))
    return out


WHY = {
    "flat": "lampyr's fastest method here is `analytic` (exact). Against rtrace's coarsest settings both "
            "spend much of a run parsing and printing text (lampyr makes one write call per point), and at "
            "small point counts a run lasts tens of milliseconds, so the ratio moves with the machine's load. "
            "The focused view renders 384² pixels at every point, hundreds of times slower than "
            "`analytic` on an emitter of two triangles (`auto`, the default, takes `analytic` there).",
    "blocker": "As for the flat emitter; `analytic` also clips the emitter by the blocker at every point.",
    "rays": "lampyr traces one ray at a time through four-wide f32 nodes with exact f64 triangle tests; "
            "Embree's kernels are hand-vectorised, so per core it traces more rays. lampyr is ahead only "
            "where it uses both cores and embreex (one thread under the GIL) cannot.",
    "spiral": "lampyr's focused view clips exactly the triangles that an occlusion boundary crosses, "
              "as many as its tolerance asks (at 1e-3 most of them, about a quarter of those facing the "
              "point: see \"Illuminance from a self-shadowing spiral lamp\" below). Radiance counts each triangle as wholly seen or wholly hidden from one sample "
              "(or a few, with a small `-ds`), which is cheaper and less accurate.",
}


def targets_section(items) -> str:
    rows = [[name, "met" if met else "**missed**", text] for _, name, met, text in items]
    return table(["target", "", "measured"], rows, left=3) + "\n"


TARGETS_INTRO = (
    "lampyr faster than every peer on every case at equal or lower error, and more accurate than every "
    "peer on the self-shadowing case."
)
ILLUMINANCE_INTRO = (
    "Both tools read the same triangles and the same points (`x y z nx ny nz`, 2 m × 2 m grid at z = 0, "
    "facing up) and use every core (`rtrace -n`). Errors are relative, |E / E_ref − 1|, over every point "
    "that has a reference. Points/s: the points over the run's time less that of the same command on one "
    "point (start-up: reading the scene, lampyr's BVH, Radiance's octree and sources); the whole run's "
    "rate is beside it. lampyr ÷ this: points/s of lampyr's fastest row at equal or lower largest error "
    "over this row's. Radiance's scene is in millimetres: in metres its ray-polygon test misses part of "
    "the millimetre-sized triangles of the lamp (the spiral table's untimed last row)."
)
MATRIX_INTRO = (
    "Unit cubes of n × n inward-facing square patches a face, the same quadrilaterals in both tools. "
    "lampyr: `lampyr view-factor-matrix cube.obj --method analytic -o F.npy`, timed by its own report of "
    "the matrix (the whole process beside it). pyviewfactor: `compute_viewfactor_matrix(mesh)` without "
    "obstacles (no obstruction test: every facing pair of a convex enclosure sees the other whole), after "
    "Numba has compiled. Row-sum error: max_i |Σ_j F_ij − 1|. Largest difference: "
    "max_ij |F_ij(lampyr) − F_ij(pyviewfactor)|. lampyr reports its time in milliseconds, so the smallest "
    "sizes' ratios are rough. pyviewfactor runs once on sizes where one run takes over a minute."
)
RAYS_INTRO = (
    "Closest hit, t in (0, ∞), the same f32 mesh and rays in both engines. embreex's `run` traces ray by "
    "ray on one thread under the GIL, so lampyr on every core is compared with Embree on one; the rays per "
    "CPU-second compare them core for core. Embree's own multi-threaded or packet interfaces, which "
    "embreex does not expose, would use every core too. The bumpy sphere is the mesh of the section "
    "\"Rays per second against Embree\" below."
)


def header_lines(data: dict) -> list:
    """The command, the machine, the versions and the rounds."""
    m, v = data["machine"], data["versions"]
    lines = [
        (f"Generated by `{data['command']}` on {data['date']}. The next run rewrites everything between the "
         f"markers. Raw output: `{data['raw_dir']}`."),
        "",
    ]
    if data["quick"]:
        lines += [("> **Quick run** (`--quick`: one round and smaller sizes). It checks that the benchmark "
                   "works; its numbers are not final."), ""]
    plural = "s" if data["rounds"] > 1 else ""
    lines += [
        (f"- Machine: {m['cpu']}, {m['logical_cpus']} logical CPUs, {m['memory_gib']} GiB, {m['os']}; "
         f"load average {m['load_at_start'][0]} at the start (the machine may be shared)."),
        (f"- Versions: lampyr {v['lampyr']}; {v['radiance']} (pyradiance {v['pyradiance']}); "
         f"pyviewfactor {v['pyviewfactor']} (numba {v['numba']}); embreex {v['embreex']}; "
         f"numpy {v['numpy']}; Python {v['python']}."),
        (f"- Medians of {data['rounds']} round{plural}; in each round every tool runs once, the order "
         "rotating from round to round."),
        "",
    ]
    return lines


def document(data: dict) -> str:
    """The whole generated section, markers included."""
    targets = []
    for case in data["illuminance"]:
        targets += illuminance_targets(case)
    targets += matrix_targets(data["matrix"]) + rays_targets(data["rays"])
    missed = sorted({key for key, _, met, _ in targets if not met})

    lines = [BEGIN, "## Side by side with Radiance, pyviewfactor and Embree", ""] + header_lines(data)
    lines += ["### Targets", "", TARGETS_INTRO, "", targets_section(targets)]
    lines += [f"- Why ({key}): {WHY.get(key, 'see its table below.')}" for key in missed]
    lines += [""] if missed else []
    lines += ["### Illuminance against Radiance (`rtrace -I -ab 0`)", "", ILLUMINANCE_INTRO, ""]
    lines += [illuminance_section(case) for case in data["illuminance"]]
    lines += ["### View-factor matrices of closed cubes against pyviewfactor", "", MATRIX_INTRO, "",
              matrix_section(data["matrix"])]
    lines += ["### Rays per second against Embree", "", RAYS_INTRO, "", rays_section(data["rays"]), END]
    return "\n".join(lines) + "\n"


def splice(doc_text: str, section: str) -> str:
    """`doc_text` with the text between the markers replaced by `section` (markers included). The
    markers must already be there."""
    start, end = doc_text.find(BEGIN), doc_text.find(END)
    if start < 0 or end < start:
        raise SystemExit(f"docs/benchmarks.md lacks the markers {BEGIN} and {END}")
    rest = doc_text[end + len(END):]
    return doc_text[:start] + section + rest.removeprefix("\n")
