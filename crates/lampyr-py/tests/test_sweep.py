"""Design studies: the same table locally and on a Dask LocalCluster (2 worker processes on
loopback), a worker killed mid-sweep, an interrupted sweep restarted, and studies refused before
anything runs."""

import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

import lampyr

distributed = pytest.importorskip("distributed", reason="the design-study tests need dask.distributed")

#: A small spiral lamp over a 3 × 3 grid, its studies coarse enough for a fraction of a second.
BASE = """[[surface]]
name = "lamp"
generator = { kind = "spiral", preset = "23W", segments_around = 6, edge_length_mm = 12 }
emit = { flux_lm = 1500 }

[[receiver]]
name = "ceiling"
kind = "grid"
centre_m = [0, 0, 1.2]
normal = [0, 0, -1]
size_m = [2, 2]
spacing_m = 0.7

[analysis]
c_step_deg = 90
gamma_step_deg = 45
rays_per_patch = RAYS
resolution = 32
tolerance = 0.05
photometric_distance = false

[output]
png = false
ply = false
ies = false
ldt = false
"""

#: Six variants: three pitches × two tube diameters.
STUDY = """base = "scene.toml"

[vary]
"surface[0].generator.pitch_mm" = [26, 30, 34]
"surface[0].generator.tube_diameter_mm" = { start = 9, stop = 10, step = 1 }
"""


def write_study(folder: Path, rays=16, study=STUDY) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "scene.toml").write_text(BASE.replace("RAYS", str(rays)))
    path = folder / "study.toml"
    path.write_text(study)
    return path


@pytest.fixture(scope="module")
def cluster():
    """A LocalCluster of 2 single-threaded worker processes on loopback, and its client."""
    from distributed import Client, LocalCluster

    with LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=":0"
    ) as c, Client(c) as client:
        yield c, client


def numbers_of(report_path: Path) -> dict:
    """A report's results, without what depends on where and when it ran."""
    report = json.loads(report_path.read_text())
    return {k: report[k] for k in ("lamp", "intensity", "receivers")}


def test_a_sweep_gives_the_same_table_locally_and_on_a_cluster(tmp_path, cluster, cli):
    study = write_study(tmp_path / "study")
    local = lampyr.sweep(study, out=tmp_path / "local", progress=False)
    assert (local.ran, local.reused, local.failed) == (6, 0, 0)
    _, client = cluster
    remote = lampyr.sweep(study, out=tmp_path / "remote", client=client, progress=False)
    assert (remote.ran, remote.reused, remote.failed) == (6, 0, 0)
    table = Path(local.csv).read_bytes()
    assert Path(remote.csv).read_bytes() == table
    lines = table.decode().splitlines()
    assert len(lines) == 7
    assert lines[0].startswith("variant,surface[0].generator.pitch_mm,surface[0].generator.tube_diameter_mm,status")
    assert [l.split(",")[1:3] for l in lines[1:]] == [["26", "9"], ["26", "10"], ["30", "9"], ["30", "10"], ["34", "9"], ["34", "10"]]
    # Escape efficiency rises with the pitch (the turns hide less of each other) and falls with
    # the tube's diameter.
    escape = [r["escape_efficiency"] for r in local.rows]
    assert escape[0] < escape[2] < escape[4] and escape[1] < escape[3] < escape[5]
    assert all(escape[k] > escape[k + 1] for k in (0, 2, 4))
    for name in ("sweep_escape_efficiency_map.png", "sweep.parquet"):
        assert name in local.files and (tmp_path / "local" / name).is_file()
    import pyarrow.parquet

    parquet = pyarrow.parquet.read_table(tmp_path / "local" / "sweep.parquet")
    assert parquet.column("variant").to_pylist() == [r["id"] for r in local.rows]
    assert parquet.column("surface[0].generator.pitch_mm").to_pylist()[:2] == ["26", "26"]
    assert parquet.column("escape_efficiency").to_pylist() == escape

    # Each variant as `lampyr run` gives it alone, to the bit.
    for row in local.rows[:2]:
        folder = tmp_path / "local" / "variants" / row["id"]
        alone = tmp_path / "alone" / row["id"]
        # The variant's scene, read as the base scene is (the same folder for relative paths).
        scene = tmp_path / "study" / f"variant-{row['id']}.toml"
        scene.write_text((folder / "scene.toml").read_text())
        cli("run", scene, "--out", alone)
        assert numbers_of(alone / "report.json") == numbers_of(folder / "report.json")

    # The command line on the same study writes the same table.
    cli("sweep", study, "--out", tmp_path / "command-line")
    assert (tmp_path / "command-line" / "sweep.csv").read_bytes() == table

    # `python -m lampyr sweep --scheduler`, and `lampyr sweep --scheduler` handing over to it.
    c, _ = cluster
    subprocess.run(
        [sys.executable, "-m", "lampyr", "sweep", str(study), "--scheduler", c.scheduler_address, "--out", str(tmp_path / "module")],
        check=True,
        capture_output=True,
    )
    assert (tmp_path / "module" / "sweep.csv").read_bytes() == table
    env = dict(os.environ, LAMPYR_PYTHON=sys.executable)
    binary = os.environ["LAMPYR_CLI"]  # the `cli` fixture has checked it
    out = subprocess.run(
        [binary, "sweep", str(study), "--scheduler", c.scheduler_address, "--out", str(tmp_path / "handed")],
        capture_output=True,
        text=True,
        env=env,
    )
    assert out.returncode == 0, out.stderr
    assert (tmp_path / "handed" / "sweep.csv").read_bytes() == table


def test_a_scheduler_without_dask_says_what_to_install(tmp_path, cli):
    study = write_study(tmp_path)
    binary = os.environ.get("LAMPYR_CLI") or pytest.skip("set LAMPYR_CLI to the lampyr binary")
    # A Python without lampyr's package: the system's, run with -I so it ignores this venv.
    bare = tmp_path / "bare-python"
    bare.write_text(f"#!/bin/sh\nexec {sys.executable} -I -c 'import sys; sys.exit(1)'\n")
    bare.chmod(0o755)
    out = subprocess.run(
        [binary, "sweep", str(study), "--scheduler", "tcp://127.0.0.1:1", "--out", str(tmp_path / "o")],
        capture_output=True,
        text=True,
        env=dict(os.environ, LAMPYR_PYTHON=str(bare)),
    )
    assert out.returncode != 0
    assert "pip install 'lampyr[dask]'" in out.stderr, out.stderr
    assert not (tmp_path / "o" / "sweep.csv").exists()


def test_a_worker_killed_mid_sweep_has_its_variants_run_elsewhere(tmp_path):
    from distributed import Client, LocalCluster

    # Eight variants of about a second each: a worker is killed while it runs one.
    study = write_study(
        tmp_path / "study",
        rays=2048,
        study=STUDY.replace("[26, 30, 34]", "[24, 26, 28, 30]"),
    )
    out = tmp_path / "out"
    with LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=":0"
    ) as c, Client(c) as client:
        pids = client.run(os.getpid)
        result = {}

        def run():
            result["sweep"] = lampyr.sweep(study, out=out, client=client, progress=False)

        thread = threading.Thread(target=run)
        thread.start()
        variants = out / "variants"
        # Once a variant is done, the worker that is running one is killed mid-task.
        victim = None
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and victim is None:
            if any(p.name[0] != "." for p in variants.glob("*")):
                busy = [w for w, keys in client.processing().items() if keys]
                victim = busy[0] if busy else None
            time.sleep(0.02)
        assert victim is not None, "no worker was running a variant"
        lost = set(client.processing()[victim])
        os.kill(pids[victim], signal.SIGKILL)
        thread.join(timeout=300)
        assert not thread.is_alive()
    assert lost, "the killed worker held no task"
    sweep = result["sweep"]
    assert len(sweep.rows) == 8 and sweep.failed == 0
    assert sorted(p.name for p in variants.iterdir()) == sorted(r["id"] for r in sweep.rows)
    assert len(Path(sweep.csv).read_text().splitlines()) == 9


def test_an_interrupted_sweep_runs_only_the_missing_variants(tmp_path):
    study = write_study(tmp_path / "study", rays=1024)
    out = tmp_path / "out"
    binary = os.environ.get("LAMPYR_CLI") or pytest.skip("set LAMPYR_CLI to the lampyr binary")
    process = subprocess.Popen([binary, "sweep", str(study), "--out", str(out)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    variants = out / "variants"
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and not any(p.name[0] != "." for p in variants.glob("*")):
        time.sleep(0.02)
    process.send_signal(signal.SIGINT)
    _, err = process.communicate(timeout=60)
    assert process.returncode == 130, err
    assert "the same command again runs only the others" in err
    done = [p for p in variants.iterdir() if not p.name.startswith(".")]
    assert 1 <= len(done) < 6, "the sweep ended before it was interrupted: give its variants more work"
    assert not (out / "sweep.csv").exists()
    # Started again (from Python this time): only the missing variants run.
    again = lampyr.sweep(study, out=out, progress=False)
    assert (again.ran, again.reused) == (6 - len(done), len(done))
    assert len(again.rows) == 6 and again.failed == 0
    assert not [p for p in variants.iterdir() if p.name.startswith(".")], "a half-written variant was left"


def test_a_bad_study_is_refused_at_its_line_before_anything_runs(tmp_path):
    cases = {
        '"surface[0].generator.pich_mm" = [24]': "unknown field `pich_mm`",
        '"surface[0].generator.limbs" = [2, 3]': "does not apply to a spiral generator",
        '"surface[0].generator.pitch_mm" = { start = 30, stop = 20, step = 2 }': "is empty",
    }
    for vary, message in cases.items():
        study = write_study(tmp_path, study=f'base = "scene.toml"\n\n[vary]\n{vary}\n')
        with pytest.raises(lampyr.SceneError, match=message) as info:
            lampyr.sweep(study, out=tmp_path / "never", progress=False)
        assert f"study.toml:4: vary." in str(info.value)
        assert not (tmp_path / "never").exists()


def test_a_failing_variant_is_recorded_and_the_others_run(tmp_path):
    study = write_study(tmp_path, study='base = "scene.toml"\n[vary]\n"surface[0].generator.pitch_mm" = [8, 30]\n')
    result = lampyr.sweep(study, out=tmp_path / "out", progress=False)
    assert (result.ran, result.failed) == (2, 1)
    bad, good = result.rows
    assert "neighbouring rings would touch" in bad["error"] and good["error"] is None
    assert (bad["status"], good["status"]) == ("failed", "ok")
    assert good["values"] == {"surface[0].generator.pitch_mm": "30"}
    row = Path(result.csv).read_text().splitlines()[1]
    assert ",8,failed," in row


def test_a_batch_runs_each_scene_file(tmp_path):
    write_study(tmp_path)
    second = tmp_path / "second.toml"
    second.write_text((tmp_path / "scene.toml").read_text().replace("flux_lm = 1500", "flux_lm = 3000"))
    with pytest.raises(TypeError, match="a list of scene files"):
        lampyr.batch(second, out=tmp_path / "out")
    with pytest.raises(lampyr.ParameterError, match="at least one scene file"):
        lampyr.batch([], out=tmp_path / "out")
    # One scene has one name however its path is written.
    (tmp_path / "sub").mkdir()
    with pytest.raises(lampyr.ParameterError, match="given twice"):
        lampyr.batch([second, tmp_path / "sub" / ".." / "second.toml"], out=tmp_path / "out")
    result = lampyr.batch([tmp_path / "scene.toml", second], out=tmp_path / "out", progress=False)
    assert result.ran == 2 and result.failed == 0
    header, first, other = Path(result.csv).read_text().splitlines()
    assert header.startswith("variant,scene,status")
    assert first.split(",")[1].endswith("scene.toml") and other.split(",")[1].endswith("second.toml")
    mean = header.split(",").index("ceiling mean_lx")
    assert float(other.split(",")[mean]) == pytest.approx(2 * float(first.split(",")[mean]), rel=1e-12)
