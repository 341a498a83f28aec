"""Long calls: the GIL released while they run, progress reported, Ctrl-C raising KeyboardInterrupt,
and a panic in the engine raised as InternalError."""

import io
import os
import signal
import sys
import threading
import time

import numpy as np
import pytest

import lampyr


SCENE = """
[[surface]]
name = "globe"
generator = { kind = "globe", base = false, segments_around = 10 }
emit = { flux_lm = 100 }

[[receiver]]
name = "plane"
kind = "grid"
centre_m = [0, 0, -1]
size_m = [1, 1]
cells = [2, 2]

[analysis]
photometric_distance = false
c_step_deg = 90
gamma_step_deg = 45
rays_per_patch = 16
"""


def points_round(n, radius=0.3, seed=0):
    """`n` points on a sphere round the origin, facing it."""
    p = np.random.default_rng(seed).normal(size=(n, 3))
    p *= radius / np.linalg.norm(p, axis=1, keepdims=True)
    return p, -p


@pytest.fixture
def sigint():
    """Ctrl-C raises KeyboardInterrupt, even where the tests run with SIGINT ignored (a background
    job of a shell, nohup)."""
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, previous)


@pytest.fixture(scope="module")
def spiral():
    return lampyr.spiral_lamp("23W", segments_around=8)


@pytest.fixture(scope="module")
def globe():
    return lampyr.globe_lamp(segments_around=10, base=False)


def test_ctrl_c_stops_a_long_call_with_keyboard_interrupt(spiral, sigint):
    # About 7 ms a point on two cores: 20,000 points would take minutes.
    pts, nrm = points_round(20_000)
    timer = threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT))
    started = time.monotonic()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            lampyr.illuminance(pts, nrm, spiral, flux_lm=1500.0, resolution=64)
    finally:
        timer.cancel()
    assert time.monotonic() - started < 15.0
    # Nothing is left behind: the next call runs as usual.
    assert lampyr.illuminance(pts[:3], nrm[:3], spiral, flux_lm=1500.0, resolution=64).min() > 0


def test_ctrl_c_stops_a_study(spiral, sigint):
    scene = lampyr.default_scene().with_analysis(photometric_distance=False)
    timer = threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT))
    started = time.monotonic()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            scene.run()
    finally:
        timer.cancel()
    assert time.monotonic() - started < 15.0


def test_the_gil_is_released_while_the_engine_works(spiral):
    pts, nrm = points_round(60)
    result = {}
    worker = threading.Thread(target=lambda: result.update(e=lampyr.illuminance(pts, nrm, spiral, flux_lm=1500.0)))
    worker.start()
    count = 0
    while worker.is_alive():
        count += 1
    worker.join()
    assert result["e"].shape == (60,) and count > 1000


def test_progress_reaches_a_callable(globe):
    seen = []
    pts, nrm = points_round(640)
    lampyr.illuminance(pts, nrm, globe, flux_lm=1500.0, progress=lambda *a: seen.append(a))
    assert seen and {s for s, _, _ in seen} == {"illuminance"}
    done = [d for _, d, _ in seen]
    assert done == sorted(done) and seen[-1] == ("illuminance", 640, 640)
    # A reflecting tube first solves its interreflection, a stage of its own.
    stages = []
    lampyr.illuminance(pts[:64], nrm[:64], globe, flux_lm=1500.0, reflectance=0.3, rays_per_patch=64,
                       progress=lambda s, d, t: stages.append(s))
    assert stages[0] == "interreflection within the lamp" and stages[-1] == "illuminance"
    # A study's stages, each reported however short.
    study = []
    lampyr.parse_scene(SCENE).run(progress=lambda s, d, t: study.append(s))
    assert list(dict.fromkeys(study)) == ["scene", "self-interception", "intensity distribution", "illuminance on plane"]


def test_progress_true_draws_a_bar_on_stderr(globe, capsys, monkeypatch):
    pts, nrm = points_round(200)
    # Without tqdm: the bar of lampyr._progress.
    monkeypatch.setitem(sys.modules, "tqdm", None)
    monkeypatch.setitem(sys.modules, "tqdm.auto", None)
    lampyr.illuminance(pts, nrm, globe, flux_lm=1500.0, progress=True)
    last = capsys.readouterr().err.split("\r")[-1]
    assert last.startswith("illuminance") and "[==============================] 200/200" in last


def test_progress_is_shown_by_default_on_a_terminal_only(globe, monkeypatch):
    pts, nrm = points_round(200)
    monkeypatch.setitem(sys.modules, "tqdm", None)
    monkeypatch.setitem(sys.modules, "tqdm.auto", None)

    class Terminal(io.StringIO):
        def isatty(self):
            return True

    for stream, shown in [(Terminal(), True), (io.StringIO(), False)]:
        monkeypatch.setattr(sys, "stderr", stream)
        lampyr.illuminance(pts, nrm, globe, flux_lm=1500.0)
        assert ("200/200" in stream.getvalue()) == shown, stream.getvalue()
    # progress=False: none, on a terminal too.
    monkeypatch.setattr(sys, "stderr", Terminal())
    lampyr.illuminance(pts, nrm, globe, flux_lm=1500.0, progress=False)
    assert sys.stderr.getvalue() == ""


def test_a_progress_callback_that_raises_stops_the_call(spiral):
    pts, nrm = points_round(20_000)

    def fail(stage, done, total):
        raise RuntimeError(f"stop at {done} of {total}")

    started = time.monotonic()
    with pytest.raises(RuntimeError, match="stop at .* of 20000"):
        lampyr.illuminance(pts, nrm, spiral, flux_lm=1500.0, resolution=64, progress=fail)
    assert time.monotonic() - started < 15.0
    with pytest.raises(TypeError, match="progress must be"):
        lampyr.illuminance(pts[:1], nrm[:1], spiral, flux_lm=1500.0, progress="yes")


@pytest.mark.parametrize("in_worker", [True, False])
def test_a_panic_in_the_engine_is_an_internal_error(in_worker):
    with pytest.raises(lampyr.InternalError, match="a deliberate panic") as e:
        lampyr._lampyr._panic_for_tests(in_worker)
    assert isinstance(e.value, RuntimeError) and isinstance(e.value, Exception)
    assert lampyr.rectangle(1.0, 1.0).area == pytest.approx(1.0)
