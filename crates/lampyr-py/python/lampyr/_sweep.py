"""Design studies: ``sweep`` (the variants of a study file) and ``batch`` (many scene files), on
this machine or on a Dask cluster (``pip install 'lampyr[dask]'``).

Each variant runs as ``lampyr run`` would run its scene, into ``OUT/variants/ID/`` (ID a hash of
its scene), written whole or not at all; ``OUT/sweep.csv`` has a row a variant and is made from
those folders alone, so it is the same, byte for byte, however the variants ran. A study started
again runs only the variants whose folders are missing. A variant whose scene fails (a value out
of range for the lamp model) is recorded with its error, and the others go on.

On a cluster, a task carries the variant's scene text and values, never engine objects. The
workers write into the same ``OUT`` folder as the caller, which must be a folder they all see (a
``LocalCluster`` on one machine, or a shared file system); a worker lost mid-task has its task run
elsewhere (Dask's own retries), and a variant finished twice keeps the first folder.
"""

from __future__ import annotations

import hashlib
import json
import os
from dataclasses import dataclass, field
from typing import List, Optional, Sequence

from . import _lampyr
from ._progress import display

#: The study's table in the output folder.
SWEEP_CSV = "sweep.csv"
#: The table as Parquet, written beside the CSV when pyarrow is installed.
SWEEP_PARQUET = "sweep.parquet"

_DASK_MISSING = (
    "running on a Dask scheduler needs dask and distributed: pip install 'lampyr[dask]' "
    "(or leave the client/scheduler out to run on this machine)"
)


@dataclass
class SweepResult:
    """What a sweep or a batch did: ``ran`` variants now, ``reused`` from an earlier run,
    ``failed`` (their rows hold the error); ``rows``, one dict a variant in the study's order,
    what its ``summary.json`` holds: ``id`` (its folder's name, the table's ``variant``), ``values``
    (a dict from each varied key to its value as the study wrote it), ``status`` (``ok`` or
    ``failed``), ``error``, ``self_interception``, ``escape_efficiency`` (fractions),
    ``max_intensity`` (cd), ``photometric_distance_m`` (None where not asked for), ``receivers``
    (dicts of ``name``, ``mean``, ``min`` in lx and ``uniformity``), ``seconds``; ``files`` written
    into ``out`` (``sweep.csv``, the plots, ``sweep.parquet`` with pyarrow)."""

    out: str
    ran: int
    reused: int
    failed: int
    files: List[str] = field(default_factory=list)
    rows: List[dict] = field(default_factory=list)

    @property
    def csv(self) -> str:
        """The path of ``sweep.csv``."""
        return os.path.join(self.out, SWEEP_CSV)


def _run_variant_task(scene_text, scene_path, keys, values, out, threads_by_host=None):
    """A Dask task: one variant into its folder under ``out``, on its worker's share of the host's
    cores (``threads_by_host``: host to threads a task; every core where its host is not there);
    returns (row as JSON, whether it ran now)."""
    threads = None
    if threads_by_host:
        from distributed import get_worker
        from distributed.comm import get_address_host

        threads = threads_by_host.get(get_address_host(get_worker().address))
    return _lampyr.run_variant(scene_text, scene_path, list(keys), list(values), out, threads=threads)


def _usable_cores() -> int:
    """The cores this process may run on (a container's or a batch job's share, where it has one)."""
    try:
        return len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        return os.cpu_count() or 1


def _threads_by_host(client) -> dict:
    """Threads a task may take on each host of the cluster: the host's cores over the worker
    threads there (at least 1), so that the tasks running side by side fill the cores without
    crowding them."""
    import collections

    workers = client.scheduler_info().get("workers", {})
    cores = client.run(_usable_cores)
    slots = collections.Counter()
    for w in workers.values():
        slots[w["host"]] += w.get("nthreads", 1)
    return {
        w["host"]: max(1, (cores.get(address) or 1) // max(1, slots[w["host"]])) for address, w in workers.items()
    }


def _write_parquet(out: str, keys) -> Optional[str]:
    try:
        import pyarrow as pa
        import pyarrow.csv as pa_csv
        import pyarrow.parquet as pa_parquet
    except ImportError:
        return None
    # The variant's name, the keys' values (as the study wrote them), the status and the error are
    # text; the results are numbers.
    text = {name: pa.string() for name in ["variant", *keys, "status", "error"]}
    table = pa_csv.read_csv(
        os.path.join(out, SWEEP_CSV), convert_options=pa_csv.ConvertOptions(column_types=text)
    )
    target = os.path.join(out, SWEEP_PARQUET)
    partial = os.path.join(out, f".{SWEEP_PARQUET}.{os.getpid()}.partial")
    pa_parquet.write_table(table, partial)
    os.replace(partial, target)
    return SWEEP_PARQUET


def _row(summary: dict) -> dict:
    """A variant's summary as ``SweepResult.rows`` gives it: the values as a dict, and the status."""
    row = dict(summary)
    row["values"] = dict(row.get("values", []))
    row["status"] = "failed" if row.get("error") else "ok"
    return row


def _result(plan, out, ran, table) -> SweepResult:
    """The result of a sweep that ran ``ran`` variants now, from the ``files`` and ``rows`` of its
    table (``_lampyr.write_sweep_table``), with the Parquet table added where pyarrow is."""
    files = list(table["files"])
    parquet = _write_parquet(out, plan.keys)
    if parquet:
        files.append(parquet)
    rows = [_row(json.loads(r)) for r in table["rows"]]
    failed = sum(1 for r in rows if r["error"])
    return SweepResult(out=out, ran=ran, reused=len(plan.jobs) - ran, failed=failed, files=files, rows=rows)


def _run_on_client(plan, out, client, progress) -> SweepResult:
    try:
        from dask.distributed import as_completed
    except ImportError as e:  # pragma: no cover - depends on the installation
        raise ImportError(_DASK_MISSING) from e
    os.makedirs(out, exist_ok=True)
    _lampyr.remove_stale_sweep_variants(out)
    keys = list(plan.keys)
    jobs = plan.jobs
    todo = [jobs[i] for i in plan.missing(out)]
    # A task's key names its variant and its output folder: the same variant swept into another
    # folder is another task.
    folder = hashlib.sha256(out.encode()).hexdigest()[:12]
    threads = _threads_by_host(client)
    futures = [
        client.submit(
            _run_variant_task,
            j["scene_text"],
            j["scene_path"],
            keys,
            j["values"],
            out,
            threads,
            key=f"lampyr-variant-{j['id']}-{folder}",
            retries=2,
        )
        for j in todo
    ]
    shown = display(progress)
    ran = 0
    try:
        for done, future in enumerate(as_completed(futures), start=1):
            _row, did_run = future.result()
            ran += bool(did_run)
            if shown is not None:
                shown.update("variants", done, len(todo))
    except BaseException:
        client.cancel(futures)
        raise
    finally:
        if shown is not None:
            shown.close()
    # What workers killed mid-task left (their tasks ran again elsewhere).
    _lampyr.remove_stale_sweep_variants(out)
    return _result(plan, out, ran, _lampyr.write_sweep_table(plan, out))


def _run(plan, out, client, progress) -> SweepResult:
    out = os.path.abspath(os.fspath(out))
    if client is None:
        outcome = _lampyr.sweep_local(plan, out, progress=progress)
        return _result(plan, out, outcome["ran"], outcome)
    return _run_on_client(plan, out, client, progress)


def sweep(study, out="lampyr-sweep", client=None, progress=None) -> SweepResult:
    """Runs the design study in the file ``study`` (``docs/design-study.md``) into the folder
    ``out``: on every core of this machine, or, given a ``dask.distributed.Client``, on its
    cluster. The study is checked before anything runs (``SceneError`` naming the study file's
    line for an unknown key, a key that does not apply, an empty range). Returns a
    ``SweepResult``."""
    plan = _lampyr.read_sweep(os.fspath(study))
    return _run(plan, out, client, progress)


def batch(paths: Sequence, out="lampyr-batch", client=None, progress=None) -> SweepResult:
    """Runs each scene file of ``paths`` as ``lampyr run`` would, into ``out/variants/ID/``,
    with ``out/sweep.csv`` a row a scene (its path in the ``scene`` column); on this machine or,
    given a ``dask.distributed.Client``, on its cluster. Returns a ``SweepResult``."""
    if isinstance(paths, (str, bytes, os.PathLike)):
        raise TypeError("paths must be a list of scene files, not one path: batch([path])")
    plan = _lampyr.batch_plan([os.fspath(p) for p in paths])
    return _run(plan, out, client, progress)


def client_for(scheduler: str):
    """A ``dask.distributed.Client`` connected to ``scheduler`` (``tcp://HOST:8786``)."""
    try:
        from dask.distributed import Client
    except ImportError as e:
        raise ImportError(_DASK_MISSING) from e
    return Client(scheduler)
