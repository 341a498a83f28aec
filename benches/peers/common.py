"""Shared helpers of the peer benchmark: timed commands, medians, the machine and the versions."""

import json
import os
import platform
import re
import resource
import statistics
import subprocess
import time
from dataclasses import dataclass
from pathlib import Path


@dataclass
class Timed:
    """One finished command: wall-clock and CPU seconds (its children included) and its output."""

    wall_s: float
    cpu_s: float
    stdout: str
    stderr: str


class Log:
    """Appends every command and its timing to the raw log of the run, and echoes a line to the
    terminal."""

    def __init__(self, path: Path, root: Path):
        self.path, self.root = path, f"{root}/"
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text("")

    def write(self, text: str, echo: bool = False):
        """Appends `text`, with the repository's path left out of file names."""
        text = text.replace(self.root, "")
        with self.path.open("a") as f:
            f.write(text.rstrip("\n") + "\n")
        if echo:
            print(text, flush=True)


def children_cpu_seconds() -> float:
    """User + system CPU seconds of all finished and waited-for child processes."""
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def run(command, log: Log, stdin_path: Path | None = None, stdout_path: Path | None = None, env=None) -> Timed:
    """Runs `command` (a list), raising on a non-zero exit; logs the command line and timing. Its
    standard input comes from `stdin_path` and its output goes to `stdout_path` where given."""
    command = [str(c) for c in command]
    stdin = stdin_path.open("rb") if stdin_path else subprocess.DEVNULL
    stdout = stdout_path.open("wb") if stdout_path else subprocess.PIPE
    try:
        cpu0, t0 = children_cpu_seconds(), time.perf_counter()
        done = subprocess.run(command, check=False, stdin=stdin, stdout=stdout, stderr=subprocess.PIPE, env=env)
        wall, cpu = time.perf_counter() - t0, children_cpu_seconds() - cpu0
    finally:
        for f, path in ((stdin, stdin_path), (stdout, stdout_path)):
            if path:
                f.close()
    stdout_text = "" if stdout_path else done.stdout.decode()
    stderr_text = done.stderr.decode(errors="replace")
    redirect = (f" < {stdin_path}" if stdin_path else "") + (f" > {stdout_path}" if stdout_path else "")
    log.write(f"$ {' '.join(command)}{redirect}\n  wall {wall:.3f} s, cpu {cpu:.3f} s, exit {done.returncode}")
    if stderr_text.strip():
        lines = stderr_text.strip().splitlines()
        shown = lines[:5] + ([f"  ... {len(lines) - 5} more lines of stderr"] if len(lines) > 5 else [])
        log.write("\n".join("  stderr: " + line for line in shown))
    if done.returncode != 0:
        raise RuntimeError(f"{command[0]} failed ({done.returncode}): {stderr_text.strip()[-2000:]}")
    return Timed(wall, cpu, stdout_text, stderr_text)


def median(values):
    return statistics.median(values) if values else float("nan")


def rotated(items, round_index: int):
    """`items` rotated by the round number, so that no tool always runs first in a round."""
    k = round_index % len(items) if items else 0
    return items[k:] + items[:k]


def cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def memory_gib() -> float:
    try:
        for line in Path("/proc/meminfo").read_text().splitlines():
            if line.startswith("MemTotal:"):
                return int(line.split()[1]) / (1 << 20)
    except OSError:
        pass
    return float("nan")


def machine() -> dict:
    """The machine the run is on, and its load when the run starts."""
    load = os.getloadavg() if hasattr(os, "getloadavg") else (float("nan"),) * 3
    return {
        "cpu": cpu_model(),
        "logical_cpus": os.cpu_count(),
        "memory_gib": round(memory_gib(), 1),
        "os": f"{platform.system()} {platform.release()}",
        "load_at_start": [round(x, 2) for x in load],
    }


def machine_slug() -> str:
    """A short name of the machine for the runs folder, e.g. `xeon-2cpu`."""
    words = re.sub(r"\((R|TM)\)", " ", cpu_model()).lower().split()
    skip = {"intel", "amd", "processor", "cpu", "core"}
    name = next((w for w in words if w not in skip and w.isalnum()), "cpu")
    return f"{name}-{os.cpu_count()}cpu"


def package_version(name: str) -> str:
    from importlib import metadata

    try:
        return metadata.version(name)
    except metadata.PackageNotFoundError:
        return "not installed"


def git_commit(root: Path) -> str:
    try:
        commit = subprocess.run(
            ["git", "rev-parse", "--short=12", "HEAD"], cwd=root, capture_output=True, text=True, check=True
        ).stdout.strip()
        # The benchmark writes docs/benchmarks.md and benches/runs itself: changes there do not count.
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no", "--", ".",
                                ":!docs/benchmarks.md", ":!benches/runs"], cwd=root, capture_output=True,
                               text=True, check=True).stdout.strip()
        return commit + (" (with uncommitted changes)" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def write_json(path: Path, data):
    path.write_text(json.dumps(data, indent=1, default=float) + "\n")
