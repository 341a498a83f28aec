"""Shared helpers: the command line (LAMPYR_CLI) and small meshes with closed-form answers."""

import os
import subprocess

import numpy as np
import pytest

import lampyr


@pytest.fixture
def cli():
    """Runs the `lampyr` binary named by LAMPYR_CLI and returns its stdout (skips without it)."""
    binary = os.environ.get("LAMPYR_CLI")
    if not binary:
        pytest.skip("set LAMPYR_CLI to the lampyr binary")

    def run(*args, cwd=None):
        out = subprocess.run([binary, *map(str, args)], capture_output=True, text=True, cwd=cwd)
        assert out.returncode == 0, out.stderr
        return out.stdout

    return run


SQUARE_OBJ = "v -0.5 -0.5 1\nv 0.5 -0.5 1\nv 0.5 0.5 1\nv -0.5 0.5 1\nf 1 4 3 2\n"


@pytest.fixture
def square_file(tmp_path):
    """A 1 m × 1 m square at z = 1 facing down, as OBJ."""
    path = tmp_path / "square.obj"
    path.write_text(SQUARE_OBJ)
    return path


def square_emitter(cells=1):
    """A 1 m × 1 m square at z = 1 facing down, `cells` × `cells` cells."""
    return lampyr.rectangle(1.0, 1.0, cells, cells).transformed(rotate_deg=(180.0, 0.0, 0.0), translate_m=(0.0, 0.0, 1.0))


#: Points on z = 0 facing up, and the illuminance a 1,000 lm square 1 m above gives there, lx.
SQUARE_POINTS = np.array([[0.0, 0.0, 0.0], [0.5, 0.0, 0.0], [1.0, 1.0, 0.0]])
SQUARE_LUX = np.array([239.456, 180.369, 39.583])
