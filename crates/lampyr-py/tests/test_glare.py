"""Glare: a luminaire's UGR table against CIE 190's published one and the command line's, and an
observer's UGR in a scene re-summed here from the terms the report gives."""

import json
import math
import pathlib
import shutil

import numpy as np
import pytest

import lampyr

DATA = pathlib.Path(__file__).resolve().parents[2] / "lampyr" / "tests" / "data" / "ugr"


def published(name):
    """A published table: 19 rows of 10 cells ("<10.0" read as NaN)."""
    rows = [line.split(",") for line in (DATA / name).read_text().splitlines() if line.strip()]
    return np.array([[float("nan") if c.startswith("<") else float(c) for c in row] for row in rows])


def test_the_ugr_table_reproduces_cie_190s_example_and_relux():
    t = lampyr.ugr_table(DATA / "sample_11.ldt", spacing_to_height=1.0)
    assert t["values"].shape == (19, 10)
    assert t["rooms"][10] == (4.0, 8.0)
    assert t["columns"][0] == "crosswise 70/50/20" and t["columns"][9] == "endwise 30/30/20"
    assert t["spacing_to_height"] == 1.0
    assert abs(t["flux_lm"] - 650.0) < 1.0
    cie = published("ugr_table_11_cie190.csv")
    assert np.nanmax(np.abs(t["values"] - cie)) <= 0.2
    for n in (1, 4, 8):
        t = lampyr.ugr_table(DATA / f"sample_{n:02}.ldt")
        relux = published(f"ugr_table_{n:02}_Relux.csv")
        assert np.nanmax(np.abs(t["values"] - relux)) <= 0.5, n


def test_python_and_the_command_line_give_the_same_table(cli):
    t = lampyr.ugr_table(DATA / "sample_03.ldt")
    v = json.loads(cli("ugr", DATA / "sample_03.ldt", "--json"))
    assert np.allclose(t["values"], np.array([room["ugr"] for room in v["rooms"]]), rtol=0, atol=1e-12)
    assert v["columns"] == t["columns"]


def test_files_that_cannot_be_rated_are_refused(tmp_path):
    point = tmp_path / "point.ies"
    point.write_text("IESNA:LM-63-2002\nTILT=NONE\n1 1000 1 3 1 1 2 0 0 0\n1 1 100\n0 45 90\n0\n100 100 50\n")
    with pytest.raises(lampyr.PhotometryError, match="point.ies: its luminous opening is 0 × 0 × 0 m, a point: UGR needs"):
        lampyr.ugr_table(point)
    with pytest.raises(lampyr.ParameterError, match="spacing_to_height must be a positive number"):
        lampyr.ugr_table(DATA / "sample_03.ldt", spacing_to_height=0)
    with pytest.raises(lampyr.ParameterError, match="spacing-to-height ratio 0.3"):
        lampyr.ugr_table(DATA / "sample_03.ldt", spacing_to_height=0.3)


def test_an_observers_rating_is_the_sum_of_the_terms_it_reports(tmp_path):
    shutil.copy(DATA / "sample_11.ldt", tmp_path / "panel.ldt")
    scene = tmp_path / "scene.toml"
    scene.write_text(
        "[room]\nsize_m = [6, 8, 2.8]\n"
        '[[luminaire_array]]\nname = "panel"\nphotometry = "panel.ldt"\nrows = 4\ncolumns = 3\n'
        "spacing_m = [2, 2]\nmounting_height_m = 2.8\n"
        '[[observer]]\nname = "desk"\nposition_m = [3, 0.6, 1.2]\nline_of_sight = [0, 1, 0]\n'
        '[[observer]]\nname = "given"\nposition_m = [3, 0.6, 1.2]\nline_of_sight = [0, 1, 0]\n'
        "background_luminance_cd_m2 = 30\n"
    )
    report = lampyr.run(scene)
    desk, given = report.observers
    assert desk["background_from"] == "room flux transfer (CIE 190)"
    assert given["background_from"] == "given" and given["background_luminance_cd_m2"] == 30
    for o in (desk, given):
        seen = o["luminaires_seen"]
        assert 0 < len(seen) <= 12
        total = sum(s["luminance_cd_m2"] ** 2 * s["solid_angle_sr"] / s["position_index"] ** 2 for s in seen)
        ugr = 8 * math.log10(0.25 / o["background_luminance_cd_m2"] * total)
        assert abs(ugr - o["ugr"]) < 1e-9
        assert abs(sum(s["share"] for s in seen) - 1) < 1e-12
        assert o["ugr_within_cie_117_scale"] == (10 <= o["ugr"] <= 30)
        # No luminaire sits nearer the line of sight than on it.
        assert all(s["position_index"] >= 1 for s in seen)
    assert report.to_dict()["observers"] == report.observers
