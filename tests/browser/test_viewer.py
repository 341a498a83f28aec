"""The report's WebGL viewer (crates/lampyr-study/src/study/html/viewer.js) in headless Chromium.

Each test writes a page like the report's: the canvas, the model as a base64 GLB that the test
builds itself, and viewer.js inlined. The model is a cube over [2, 3] x [-1, 0] x [0, 1] with one
colour per face; its POSITION and COLOR_0 are interleaved in one buffer view (byteStride 24, the
colours at accessor byteOffset 12) behind a view of a custom _ILLUMINANCE_LX attribute, so the
reader must honour every offset and stride. The first view looks from the front right, above
(azimuth -50°, elevation 30°), so it shows the faces +x, -y and +z and hides the other three.
"""

from __future__ import annotations

import base64
import json
import math
import struct
from pathlib import Path

import pytest

import cdp

ROOT = Path(__file__).resolve().parents[2]
VIEWER = ROOT / "crates/lampyr-study/src/study/html/viewer.js"

# A blank or one-colour canvas has a variance of exactly 0. A mesh covering a share f of the
# canvas with a contrast of Δ levels against the background gives about f (1 - f) Δ²: 200 level²
# is passed by anything covering 5 % of the canvas at a contrast of 70 levels, and failed by a
# speck (1 % at 100 levels gives 99). The cube below gives several thousand.
MIN_VARIANCE = 200.0
# Two draws of the same view are identical, bit for bit, so any difference is the view's. A
# 150-pixel drag turns the cube by 60°, which moves every edge on the canvas; 2 levels on average
# is far below what that does and far above nothing.
MIN_DIFFERENCE = 2.0

BACKGROUND = (247, 247, 245)  # the viewer's clear colour (0.97, 0.97, 0.96) in 8 bits
# Face colours, linear RGB, by outward normal.
FACES = {
    "+x": ((1, 0, 0), (0.80, 0.02, 0.02)),  # red
    "-x": ((-1, 0, 0), (0.02, 0.60, 0.02)),  # green
    "+y": ((0, 1, 0), (0.02, 0.02, 0.80)),  # blue
    "-y": ((0, -1, 0), (0.80, 0.60, 0.02)),  # yellow
    "+z": ((0, 0, 1), (0.02, 0.60, 0.80)),  # cyan
    "-z": ((0, 0, -1), (0.60, 0.02, 0.60)),  # magenta
}
CUBE_LOW = (2.0, -1.0, 0.0)


def to_srgb(linear: float) -> float:
    """IEC 61966-2-1 transfer function, 0..1 to 0..1."""
    return 12.92 * linear if linear <= 0.0031308 else 1.055 * linear ** (1 / 2.4) - 0.055


def cube_glb(index_type: int = 5125, **breakage) -> bytes:
    """A GLB of the cube: 24 vertices (4 per face), 12 triangles, indices of `index_type`
    (5125 unsigned int, 5123 unsigned short). `breakage` spoils it for the malformed-file tests:
    bad_index=True names vertex 24 of 24, short_view=True makes the colour accessor run past the
    end of its buffer view."""
    positions, colours, illuminance, indices = [], [], [], []
    for normal, colour in FACES.values():
        axis = next(k for k in range(3) if normal[k])
        u, v = [k for k in range(3) if k != axis]
        base = len(positions)
        for a, b in ((0, 0), (1, 0), (1, 1), (0, 1)):
            p = list(CUBE_LOW)
            p[axis] += 1.0 if normal[axis] > 0 else 0.0
            p[u] += a
            p[v] += b
            positions.append(p)
            colours.append(colour)
            illuminance.append(100.0 * (base + a + b))
        indices += [base, base + 1, base + 2, base, base + 2, base + 3]
    if breakage.get("bad_index"):
        indices[-1] = len(positions)

    # Buffer: _ILLUMINANCE_LX (96 bytes), then position and colour interleaved (24 x 24 bytes),
    # then the indices.
    illuminance_bytes = struct.pack(f"<{len(illuminance)}f", *illuminance)
    interleaved = b"".join(struct.pack("<6f", *p, *c) for p, c in zip(positions, colours))
    index_format = {5125: "I", 5123: "H"}[index_type]
    index_bytes = struct.pack(f"<{len(indices)}{index_format}", *indices)
    index_bytes += b"\0" * (-len(index_bytes) % 4)
    offsets = [0, len(illuminance_bytes), len(illuminance_bytes) + len(interleaved)]
    binary = illuminance_bytes + interleaved + index_bytes
    low = [min(p[k] for p in positions) for k in range(3)]
    high = [max(p[k] for p in positions) for k in range(3)]
    gltf = {
        "asset": {"version": "2.0", "generator": "test_viewer.py"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{
            "attributes": {"_ILLUMINANCE_LX": 0, "POSITION": 1, "COLOR_0": 2},
            "indices": 3,
            "mode": 4,
        }]}],
        "buffers": [{"byteLength": len(binary)}],
        "bufferViews": [
            {"buffer": 0, "byteOffset": offsets[0], "byteLength": len(illuminance_bytes)},
            {"buffer": 0, "byteOffset": offsets[1],
             "byteLength": len(interleaved) - (12 if breakage.get("short_view") else 0),
             "byteStride": 24, "target": 34962},
            {"buffer": 0, "byteOffset": offsets[2], "byteLength": len(indices) * struct.calcsize(index_format),
             "target": 34963},
        ],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": len(illuminance), "type": "SCALAR"},
            {"bufferView": 1, "byteOffset": 0, "componentType": 5126, "count": len(positions), "type": "VEC3",
             "min": low, "max": high},
            {"bufferView": 1, "byteOffset": 12, "componentType": 5126, "count": len(colours), "type": "VEC3"},
            {"bufferView": 2, "componentType": index_type, "count": len(indices), "type": "SCALAR"},
        ],
    }
    return glb(gltf, binary)


def glb(gltf: dict | bytes, binary: bytes) -> bytes:
    """A GLB file (glTF 2.0, section 4.4) of a JSON document (or of bytes in its place) and its
    binary buffer."""
    text = gltf if isinstance(gltf, bytes) else json.dumps(gltf).encode()
    text += b" " * (-len(text) % 4)
    binary += b"\0" * (-len(binary) % 4)
    chunks = struct.pack("<II", len(text), 0x4E4F534A) + text + struct.pack("<II", len(binary), 0x004E4942) + binary
    return struct.pack("<III", 0x46546C67, 2, 12 + len(chunks)) + chunks


def page(folder: Path, model: bytes | str | None, *, before: str = "", viewer: bool = True,
         spacer: int = 0) -> Path:
    """Writes a page like the report's and returns its path. `model` is GLB bytes (written as
    base64 in lines of 76 characters, as the report may), or text to put in #model as it is, or
    None for no #model. `before` is a script run before the viewer; `spacer` puts that many
    pixels of page above the figure, so that it must be scrolled to."""
    viewer_source = VIEWER.read_text(encoding="utf-8")
    assert "</script" not in viewer_source.lower(), "viewer.js must be safe to inline in <script>"
    if isinstance(model, bytes):
        encoded = base64.b64encode(model).decode()
        model = "\n".join(encoded[i : i + 76] for i in range(0, len(encoded), 76))
    model_element = (
        "" if model is None
        else f'<script id="model" type="application/octet-stream" data-encoding="base64">\n{model}\n</script>'
    )
    html = f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>viewer test</title>
<style>body {{ margin: 0; background: #fff; }} figure {{ margin: 16px; }} canvas {{ display: block; }}</style>
</head><body>
<div style="height: {spacer}px"></div>
<figure id="view"><canvas id="view3d" width="800" height="600"></canvas><figcaption>The scene</figcaption></figure>
{model_element}
{f"<script>{before}</script>" if before else ""}
{f"<script>{viewer_source}</script>" if viewer else ""}
</body></html>
"""
    path = folder / "page.html"
    path.write_text(html, encoding="utf-8")
    return path


@pytest.fixture(scope="module")
def chromium():
    if cdp.find_browser() is None:
        pytest.skip("no Chromium on this machine (tests/browser/run.sh installs one)")
    with cdp.Browser() as browser:
        yield browser


@pytest.fixture
def browser(chromium):
    chromium.problems.clear()
    yield chromium


def canvas_image(browser: cdp.Browser) -> cdp.Image:
    """A screenshot of the canvas, after the frames it has asked for are drawn."""
    browser.next_frames()
    rect = browser.rect("#view3d")
    assert rect and rect["width"] == 800 and rect["height"] == 600, rect
    return cdp.decode_png(browser.screenshot(rect))


def canvas_centre(browser: cdp.Browser) -> tuple[float, float]:
    rect = browser.rect("#view3d")
    return rect["x"] + rect["width"] / 2, rect["y"] + rect["height"] / 2


def face_coverage(image: cdp.Image) -> dict[str, float]:
    """The share of the canvas that shows each face: pixels within 10 levels of the face's sRGB
    colour times a shade in [0.75, 1], the range of the viewer's headlight term."""
    colours = {name: [255 * to_srgb(c) for c in linear] for name, (_n, linear) in FACES.items()}
    counts = dict.fromkeys(colours, 0)
    values = image.rgb()
    seen: dict[tuple[int, int, int], str | None] = {}
    for i in range(0, len(values), 3):
        pixel = (values[i], values[i + 1], values[i + 2])
        if pixel not in seen:
            seen[pixel] = None
            for name, colour in colours.items():
                shade = sum(p * c for p, c in zip(pixel, colour)) / sum(c * c for c in colour)
                shade = min(max(shade, 0.75), 1.0)
                if math.dist(pixel, [shade * c for c in colour]) < 10:
                    seen[pixel] = name
        if seen[pixel]:
            counts[seen[pixel]] += 1
    total = image.width * image.height
    return {name: count / total for name, count in counts.items()}


def assert_clean(browser: cdp.Browser) -> None:
    browser.drain()
    assert not browser.problems, "\n".join(map(str, browser.problems))


def view_state(browser: cdp.Browser) -> dict | None:
    return browser.evaluate("window.lampyrView ? Object.assign({}, window.lampyrView) : null")


@pytest.mark.parametrize("index_type", [5125, 5123], ids=["u32", "u16"])
def test_draws_the_cube_from_the_front_right_above(browser, tmp_path, index_type):
    browser.open(str(page(tmp_path, cube_glb(index_type))))
    image = canvas_image(browser)
    assert_clean(browser)

    variance = cdp.pixel_variance(image)
    assert variance > MIN_VARIANCE, f"pixel variance {variance:.1f} (blank or nearly blank canvas)"
    assert cdp.distinct_colours(image) >= 4, "expected the background and three faces"
    # The corners are background; the centre of the bounding box is at the centre of the canvas.
    for x, y in ((2, 2), (797, 2), (2, 597), (797, 597)):
        assert all(abs(a - b) <= 2 for a, b in zip(image.pixel(x, y), BACKGROUND)), (x, y, image.pixel(x, y))
    assert max(abs(a - b) for a, b in zip(image.pixel(400, 300), BACKGROUND)) > 60, image.pixel(400, 300)
    # From azimuth -50°, elevation 30°, the faces +x, -y, +z face the camera, the others do not.
    coverage = face_coverage(image)
    for name in ("+x", "-y", "+z"):
        assert coverage[name] > 0.03, coverage
    for name in ("-x", "+y", "-z"):
        assert coverage[name] < 0.001, coverage

    state = view_state(browser)
    assert state["azimuth"] == -50 and state["elevation"] == 30 and state["frames"] >= 1, state
    # The bounding sphere (radius √3/2 m) fits the 40° vertical field of view.
    assert state["distance"] > math.sqrt(3) / 2 / math.sin(math.radians(20)), state


def test_drag_turns_wheel_zooms_double_click_resets(browser, tmp_path):
    # Below the fold, as in a report: the page scrolls to the canvas before each screenshot.
    browser.open(str(page(tmp_path, cube_glb(), spacer=1500)))
    before = canvas_image(browser)
    first = view_state(browser)
    assert browser.evaluate("scrollY") > 0
    x, y = canvas_centre(browser)

    browser.drag((x - 75, y), (x + 75, y - 40), steps=12)
    after = canvas_image(browser)
    turned = view_state(browser)
    difference = cdp.mean_absolute_difference(before, after)
    assert difference > MIN_DIFFERENCE, f"mean absolute difference {difference:.2f} after a drag"
    # 150 px to the right at 0.4°/px turns the azimuth by -60°; 40 px up lowers the elevation 16°.
    assert turned["azimuth"] == pytest.approx(first["azimuth"] - 60), turned
    assert turned["elevation"] == pytest.approx(first["elevation"] - 16), turned
    assert turned["frames"] > first["frames"], turned
    assert cdp.pixel_variance(after) > MIN_VARIANCE

    browser.wheel((x, y), 200)
    browser.next_frames()
    zoomed = view_state(browser)
    assert zoomed["distance"] == pytest.approx(turned["distance"] * math.exp(0.4)), zoomed
    assert cdp.mean_absolute_difference(after, canvas_image(browser)) > MIN_DIFFERENCE

    browser.wheel((x, y), 100000)  # clamped at eight times the first distance
    browser.next_frames()
    assert view_state(browser)["distance"] == pytest.approx(8 * first["distance"])

    browser.send("Input.dispatchMouseEvent", {"type": "mousePressed", "x": x, "y": y - browser.evaluate("scrollY"),
                                              "button": "left", "buttons": 1, "clickCount": 2})
    browser.send("Input.dispatchMouseEvent", {"type": "mouseReleased", "x": x, "y": y - browser.evaluate("scrollY"),
                                              "button": "left", "buttons": 0, "clickCount": 2})
    reset = canvas_image(browser)
    state = view_state(browser)
    assert (state["azimuth"], state["elevation"], state["distance"]) == (
        first["azimuth"], first["elevation"], first["distance"]), state
    assert cdp.mean_absolute_difference(before, reset) < 0.01
    assert_clean(browser)


def test_webgl1_without_webgl2(browser, tmp_path):
    no_webgl2 = """const getContext = HTMLCanvasElement.prototype.getContext;
HTMLCanvasElement.prototype.getContext = function (kind, options) {
  return kind === 'webgl2' ? null : getContext.call(this, kind, options); };"""
    browser.open(str(page(tmp_path, cube_glb(), before=no_webgl2)))
    image = canvas_image(browser)
    assert_clean(browser)
    assert browser.evaluate("document.getElementById('view3d').getContext('webgl') instanceof WebGLRenderingContext")
    coverage = face_coverage(image)
    assert min(coverage["+x"], coverage["-y"], coverage["+z"]) > 0.03, coverage


def message(browser: cdp.Browser) -> str | None:
    return browser.evaluate("(document.querySelector('#view p.view-message') || {}).textContent || null")


def test_without_model_says_so(browser, tmp_path):
    browser.open(str(page(tmp_path, None)))
    browser.next_frames()
    assert_clean(browser)
    assert message(browser) == "This report holds no 3D model."
    assert view_state(browser) is None
    assert browser.evaluate("getComputedStyle(document.getElementById('view3d')).display") == "none"


def test_blank_canvas_fails_the_variance_threshold(browser, tmp_path):
    # The same page with the viewer left out: the canvas is there and blank.
    browser.open(str(page(tmp_path, cube_glb(), viewer=False)))
    image = canvas_image(browser)
    assert cdp.pixel_variance(image) < MIN_VARIANCE / 100
    assert cdp.distinct_colours(image) == 1


def test_without_webgl_says_so(browser, tmp_path):
    no_webgl = "HTMLCanvasElement.prototype.getContext = function () { return null; };"
    browser.open(str(page(tmp_path, cube_glb(), before=no_webgl)))
    assert_clean(browser)
    assert message(browser) == "This browser offers no WebGL, so the 3D view cannot be shown."
    assert view_state(browser) is None


MALFORMED = {
    "not base64": ("%%% not base64 %%%", "not valid base64"),
    "not a GLB": (b"solid cube\nendsolid cube\n" * 4, "not a GLB file"),
    "truncated": (cube_glb()[:700], "the GLB header says"),
    "chunk past the end": (struct.pack("<III", 0x46546C67, 2, 700) + cube_glb()[12:700], "runs past the end"),
    "index out of range": (cube_glb(bad_index=True), "names vertex 24 of 24"),
    "accessor past its view": (cube_glb(short_view=True), "COLOR_0 runs past the end of its buffer view"),
    "JSON broken": (glb(b'{"asset": {"version": "2.0"}', b""), "JSON"),
    "glTF 1": (struct.pack("<III", 0x46546C67, 1, 20) + struct.pack("<II", 0, 0x4E4F534A), "version 1, not 2"),
    "no mesh": (glb({"asset": {"version": "2.0"}}, b""), "no mesh with positions"),
}


@pytest.mark.parametrize("model, expected", MALFORMED.values(), ids=MALFORMED.keys())
def test_malformed_model_shows_a_message_and_logs_nothing(browser, tmp_path, model, expected):
    browser.open(str(page(tmp_path, model)))
    browser.next_frames()
    assert_clean(browser)
    text = message(browser)
    assert text and text.startswith("The 3D model could not be read") and expected in text, text
    assert view_state(browser) is None


def test_the_harness_sees_errors_exceptions_and_requests(browser, tmp_path):
    # So that "no problems" above means something: each kind of problem is caught.
    path = tmp_path / "bad.html"
    path.write_text("""<!DOCTYPE html><html><body>
<img src="http://example.invalid/picture.png">
<script>console.error('an error'); console.assert(false, 'an assertion');</script>
<script>undefinedFunction();</script>
</body></html>""")
    browser.open(str(path))
    browser.drain(0.5)
    kinds = {problem.kind for problem in browser.problems}
    assert {"console.error", "console.assert", "exception", "network request"} <= kinds, browser.problems
