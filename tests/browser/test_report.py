"""lampyr's report.html, end to end, in headless Chromium with the network cut off.

Runs the real binary ($LAMPYR_CLI, by default target/release/lampyr) twice: `lampyr run` (the
built-in lamp study) and `lampyr room --patch-size 0.5` (a room with interreflection), then opens
each folder's report.html from disk and checks that it loads without an error or a request for
anything outside the file, that its 3D view draws and turns, and that every number it shows
under a `data-key` is the number at that JSON pointer in report.json, rounded as shown. Last,
`lampyr report FOLDER --pdf` and the browser's own print must give a PDF that speaks of
illuminance, with a page for each of the report's sections. The module skips itself where there
is no binary.
"""

from __future__ import annotations

import json
import math
import os
import re
import shutil
import subprocess
from pathlib import Path

import pytest

import cdp
from test_viewer import MIN_DIFFERENCE, MIN_VARIANCE

ROOT = Path(__file__).resolve().parents[2]
CLI = Path(os.environ.get("LAMPYR_CLI") or ROOT / "target/release/lampyr")
STUDY_TIMEOUT_S = 600

if not (CLI.is_file() and os.access(CLI, os.X_OK)):
    pytest.skip(f"no lampyr binary at {CLI} (set LAMPYR_CLI)", allow_module_level=True)

# A flat panel facing down, radiometric, over a floor with a requirement it meets: its page is in
# W/m² and its 3D view is a one-sided lamp seen from above.
PANEL_SCENE = """
[[surface]]
name = "panel"
generator = { kind = "rectangle", width_m = 0.6, height_m = 0.6 }
transform = { rotate_deg = [180, 0, 0], translate_m = [0, 0, 2] }
emit = { flux_w = 20 }

[[receiver]]
name = "floor"
kind = "grid"
centre_m = [0, 0, 0]
size_m = [2, 2]
cells = [8, 8]
requirement = { maintained_w_m2 = 0.5, uniformity = 0.1 }

[analysis]
self_interception = false
photometric_distance = false
"""

STUDIES = {
    "run": ["run"],
    "room": ["room", "--patch-size", "0.5"],
    "panel": ["run", "panel.toml"],
}


@pytest.fixture(scope="module")
def studies(tmp_path_factory) -> dict[str, Path]:
    """Runs both studies once; skips the module where the binary writes no report.html."""
    base = tmp_path_factory.mktemp("studies")
    (base / "panel.toml").write_text(PANEL_SCENE, encoding="utf-8")
    folders = {}
    for name, args in STUDIES.items():
        folder = base / name
        done = subprocess.run([str(CLI), *args, "-o", str(folder)], capture_output=True, text=True,
                              timeout=STUDY_TIMEOUT_S, cwd=base)
        assert done.returncode == 0, f"lampyr {' '.join(args)} failed:\n{done.stderr[-4000:]}"
        folders[name] = folder
    for name, folder in folders.items():
        assert (folder / "report.html").is_file(), f"lampyr {name} wrote no report.html"
    return folders


@pytest.fixture(scope="module")
def chromium():
    if cdp.find_browser() is None:
        pytest.skip("no Chromium on this machine (tests/browser/run.sh installs one)")
    with cdp.Browser(timeout=60) as browser:
        yield browser


def open_report(chromium: cdp.Browser, studies: dict[str, Path], name: str) -> Path:
    report = studies[name] / "report.html"
    assert report.is_file(), f"lampyr {' '.join(STUDIES[name])} wrote no report.html"
    chromium.problems.clear()
    chromium.open(str(report))
    chromium.next_frames()
    return report


def assert_clean(chromium: cdp.Browser) -> None:
    chromium.drain(0.5)
    assert not chromium.problems, "\n".join(map(str, chromium.problems))


@pytest.mark.parametrize("name", STUDIES)
def test_report_loads_offline_without_errors(chromium, studies, name):
    open_report(chromium, studies, name)
    assert_clean(chromium)
    assert chromium.evaluate("document.title")


@pytest.mark.parametrize("name", STUDIES)
def test_3d_view_draws_and_turns(chromium, studies, name):
    open_report(chromium, studies, name)
    message = chromium.evaluate("(document.querySelector('p.view-message') || {}).textContent || null")
    assert message is None, f"the 3D view says: {message}"
    rect = chromium.rect("#view3d")
    assert rect and rect["width"] > 100 and rect["height"] > 100, rect
    before = cdp.decode_png(chromium.screenshot(rect))
    variance = cdp.pixel_variance(before)
    assert variance > MIN_VARIANCE, f"pixel variance {variance:.1f}: the 3D view is blank"

    first = chromium.evaluate("Object.assign({}, window.lampyrView)")
    x, y = rect["x"] + rect["width"] / 2, rect["y"] + rect["height"] / 2
    chromium.drag((x - 60, y), (x + 60, y + 20), steps=8)
    chromium.next_frames()
    after = cdp.decode_png(chromium.screenshot(chromium.rect("#view3d")))
    turned = chromium.evaluate("Object.assign({}, window.lampyrView)")
    difference = cdp.mean_absolute_difference(before, after)
    assert difference > MIN_DIFFERENCE, f"mean absolute difference {difference:.2f} after a drag"
    assert turned["azimuth"] != first["azimuth"] and turned["frames"] > first["frames"], (first, turned)
    assert_clean(chromium)


def json_pointer(document, pointer: str):
    """The value at an RFC 6901 JSON pointer ("/receivers/0/mean_lx")."""
    if pointer == "":
        return document
    assert pointer.startswith("/"), f"{pointer!r} is not a JSON pointer"
    value = document
    for token in pointer[1:].split("/"):
        token = token.replace("~1", "/").replace("~0", "~")
        if isinstance(value, list):
            assert token.isdigit() and int(token) < len(value), f"{pointer}: no element {token}"
            value = value[int(token)]
        else:
            assert isinstance(value, dict) and token in value, f"{pointer}: no member {token!r}"
            value = value[token]
    return value


# A number as the page shows it: sign, digits, decimals, exponent, then an optional unit.
SHOWN_NUMBER = re.compile(r"^([-+]?\d+(?:\.(\d*))?)(?:[eE]([-+]?\d+))?(?:\s*(\S.*))?$", re.S)
SEPARATOR_BETWEEN_DIGITS = re.compile(r"(?<=\d)[,\u2009\u202f\u00a0](?=\d)")


def shown_number(text: str) -> tuple[float, float, str]:
    """(value, half a unit of its last digit, unit) of a number as shown: "1 234.5 lx" gives
    (1234.5, 0.05, "lx"). Thousands separators are thin spaces, narrow no-break spaces or commas."""
    text = SEPARATOR_BETWEEN_DIGITS.sub("", text.strip().replace("\u2212", "-"))
    match = SHOWN_NUMBER.match(text)
    assert match, f"{text!r} is not a number with an optional unit"
    mantissa, decimals, exponent, unit = match.groups()
    scale = 10.0 ** int(exponent or 0)
    return float(mantissa) * scale, 0.5 * 10.0 ** -len(decimals or "") * scale, (unit or "").strip()


@pytest.mark.parametrize("name", STUDIES)
def test_numbers_shown_are_report_json(chromium, studies, name):
    open_report(chromium, studies, name)
    report = json.loads((studies[name] / "report.json").read_text(encoding="utf-8"))
    elements = chromium.evaluate(
        "[...document.querySelectorAll('[data-key]')].map(e => ({key: e.getAttribute('data-key'),"
        " value: e.getAttribute('data-value'), scale: e.getAttribute('data-scale'), text: e.textContent}))"
    )
    assert len(elements) >= 5, f"only {len(elements)} elements with data-key"
    wrong = []
    for element in elements:
        key, value, text = element["key"], element["value"], element["text"]
        expected = json_pointer(report, key)
        if value is None:
            wrong.append(f"{key}: no data-value")
            continue
        if expected is None or (isinstance(expected, float) and math.isnan(expected)):
            if value != "null" and not math.isnan(float(value)):
                wrong.append(f"{key}: data-value {value}, report.json has null")
            continue
        if isinstance(expected, bool) or not isinstance(expected, (int, float)):
            wrong.append(f"{key}: report.json has {expected!r}, not a number")
            continue
        if not math.isclose(float(value), expected, rel_tol=1e-12, abs_tol=0.0):
            wrong.append(f"{key}: data-value {value}, report.json has {expected!r}")
        # The text is the value (times its data-scale: 100 for a percentage) rounded to the
        # decimals it shows.
        shown, half_unit, _ = shown_number(text)
        scaled = expected * float(element["scale"] or 1)
        if abs(shown - scaled) > half_unit * (1 + 1e-9) + 1e-12 * abs(scaled):
            wrong.append(f"{key}: shows {text.strip()!r}, report.json has {expected!r}")
    assert not wrong, "\n".join(wrong)


def pdf_pages(path: Path) -> int:
    info = subprocess.run(["pdfinfo", str(path)], capture_output=True, text=True, timeout=60, check=True).stdout
    match = re.search(r"^Pages:\s+(\d+)", info, re.M)
    assert match, info
    return int(match.group(1))


def pdf_text(path: Path) -> str:
    return subprocess.run(["pdftotext", str(path), "-"], capture_output=True, text=True, timeout=60,
                          check=True).stdout


needs_poppler = pytest.mark.skipif(shutil.which("pdfinfo") is None or shutil.which("pdftotext") is None,
                                   reason="pdfinfo and pdftotext (poppler-utils) are not installed")


@needs_poppler
@pytest.mark.parametrize("name", STUDIES)
def test_lampyr_report_pdf_has_a_page_for_each_section(chromium, studies, name):
    folder = studies[name]
    env = dict(os.environ)
    env.setdefault("LAMPYR_CHROMIUM", str(cdp.find_browser()))
    done = subprocess.run([str(CLI), "report", str(folder), "--pdf"], capture_output=True, text=True,
                          timeout=STUDY_TIMEOUT_S, env=env)
    assert done.returncode == 0, f"lampyr report --pdf failed:\n{done.stderr[-2000:]}"
    pdf = folder / "report.pdf"
    assert pdf.is_file(), "lampyr report --pdf succeeded but wrote no report.pdf"
    assert not [p.name for p in folder.iterdir() if p.name.endswith(".partial")], "temporary files left"
    open_report(chromium, studies, name)
    sections = chromium.evaluate("document.querySelectorAll('section.page').length")
    assert sections >= 3
    # Each section starts a page; a long one may take more.
    pages = pdf_pages(pdf)
    assert sections <= pages <= 3 * sections, f"{pages} pages for {sections} sections"
    text = pdf_text(pdf).lower()
    assert "illuminance" in text and "summary" in text


@needs_poppler
def test_browser_prints_the_room_report(chromium, studies, tmp_path):
    open_report(chromium, studies, "room")
    pdf = tmp_path / "printed.pdf"
    pdf.write_bytes(chromium.print_pdf())
    assert pdf.read_bytes().startswith(b"%PDF-")
    assert pdf_pages(pdf) >= 1
    assert "illuminance" in pdf_text(pdf).lower()
    assert_clean(chromium)


def test_a_radiometric_page_is_in_its_units_and_says_the_requirement_is_met(chromium, studies):
    open_report(chromium, studies, "panel")
    text = chromium.evaluate("document.body.innerText")
    assert "W/m²" in text and " lx" not in text, text[:2000]
    assert chromium.evaluate("document.querySelectorAll('.requirement .pass').length") == 2
    assert chromium.evaluate("document.querySelectorAll('.fail').length") == 0
    report = json.loads((studies["panel"] / "report.json").read_text(encoding="utf-8"))
    assert report["requirements"] == {"checked": 1, "pass": True, "failed": []}
    assert_clean(chromium)


SVG = "{http://www.w3.org/2000/svg}"


@pytest.mark.parametrize("name", STUDIES)
def test_svgs_parse_as_xml_and_hold_their_labels_as_text(studies, name):
    import xml.etree.ElementTree as ElementTree

    svgs = sorted(studies[name].glob("*.svg"))
    assert svgs, "no SVG written"
    for svg in svgs:
        root = ElementTree.parse(svg).getroot()
        assert root.tag == SVG + "svg", svg.name
        texts = [t.text for t in root.iter(SVG + "text")]
        assert texts, f"{svg.name} has no text element"
        if svg.name.startswith(("illuminance_", "irradiance_")):
            assert "x (m)" in texts and ("lx" in texts or "W/m²" in texts), (svg.name, texts)
            assert any(t.endswith(" m") for t in texts), f"{svg.name}: no scale bar"
        if svg.name == "intensity_polar.svg":
            assert "C0 – C180" in texts and "90°" in texts, texts


@pytest.mark.parametrize("name", STUDIES)
def test_png_text_is_anti_aliased(studies, name):
    # The title of a receiver's map: its box holds more than two grey levels (a bitmap font or
    # text drawn without anti-aliasing has black and white only).
    png = next(studies[name].glob("i*_floor.png"), None) or next(studies[name].glob("illuminance_*.png"))
    image = cdp.decode_png(png.read_bytes())
    greys = set()
    for y in range(0, 40):
        for x in range(image.width):
            r, g, b = image.pixel(x, y)[:3]
            if r == g == b and 0 < r < 255:
                greys.add(r)
    assert len(greys) > 2, f"{png.name}: {len(greys)} grey levels in the title"
