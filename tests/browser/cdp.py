"""A small Chrome DevTools Protocol client over `--remote-debugging-pipe`, standard library only.

Chromium started with `--remote-debugging-pipe` reads commands from file descriptor 3 and writes
replies and events to file descriptor 4; each message is one JSON object followed by a NUL byte.
`Browser` starts a headless Chromium with a fresh profile and the network cut off, opens one page
and drives it: load a file:// URL, evaluate JavaScript, take a screenshot, drag the mouse, turn the
wheel, print to PDF. Every wait is bounded, and the browser is killed when the `with` block ends.

Everything a page should never do is collected in `Browser.problems`: console errors and failed
assertions, uncaught exceptions, error-level log entries, and requests to anything other than
file:, data: and blob: URLs.

`decode_png` reads the 8-bit RGB and RGBA non-interlaced PNG files that screenshots come as, and
`pixel_variance`, `distinct_colours` and `mean_absolute_difference` measure them.
"""

from __future__ import annotations

import base64
import fcntl
import json
import os
import select
import shutil
import signal
import struct
import subprocess
import tempfile
import time
import zlib
from dataclasses import dataclass, field

# Flags under which headless Chromium renders WebGL 1 and 2 on a machine without a graphics card:
# ANGLE on SwiftShader, a software Vulkan. Without `--enable-unsafe-swiftshader` Chromium still
# falls back to it, but logs a deprecation warning on every context; later versions are to drop
# that fallback. `--use-gl=swiftshader` leaves no WebGL at all in Chromium 156, and `--disable-gpu`
# is not wanted: it only works through the deprecated fallback.
WEBGL_FLAGS = ("--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--ignore-gpu-blocklist")

# Flags that keep the browser off the network and quiet: no proxy reachable, no name resolves,
# no background updates, first-run pages, crash reports or sign-in.
OFFLINE_FLAGS = (
    "--proxy-server=127.0.0.1:9",
    "--proxy-bypass-list=<-loopback>",
    "--host-resolver-rules=MAP * ~NOTFOUND",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-default-apps",
    "--disable-domain-reliability",
    "--disable-sync",
    "--disable-extensions",
    "--disable-breakpad",
    "--no-first-run",
    "--no-default-browser-check",
    "--metrics-recording-only",
    "--disable-features=Translate,OptimizationHints,MediaRouter,InterestFeedContentSuggestions",
)

BROWSER_NAMES = ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable")

# URL schemes a self-contained page may load from.
LOCAL_SCHEMES = ("file:", "data:", "blob:", "about:", "chrome-error:", "devtools:")


class CDPError(RuntimeError):
    """A command the browser answered with an error, or did not answer in time."""


def find_browser() -> str | None:
    """The Chromium to run: `$LAMPYR_CHROMIUM`, else the first of BROWSER_NAMES on the PATH.

    Debian's `/usr/bin/chromium` is a shell script that sources /etc/chromium.d (which loads
    extensions and adds flags); the binary behind it is used instead where it is there.
    """
    named = os.environ.get("LAMPYR_CHROMIUM")
    candidates = [named] if named else BROWSER_NAMES
    for name in candidates:
        path = name if os.path.isabs(name) and os.access(name, os.X_OK) else shutil.which(name)
        if path:
            behind = "/usr/lib/chromium/chromium"
            if os.path.realpath(path) == "/usr/bin/chromium" and os.access(behind, os.X_OK):
                return behind
            return path
    return None


def _above_four(fd: int) -> int:
    """The descriptor moved to a number above 4 (close-on-exec, as Python's own are)."""
    moved = fcntl.fcntl(fd, fcntl.F_DUPFD_CLOEXEC, 5)
    os.close(fd)
    return moved


@dataclass
class Problem:
    """Something a page did that a self-contained report must not: kind, and what it said."""

    kind: str
    text: str

    def __str__(self) -> str:
        return f"{self.kind}: {self.text}"


@dataclass
class Browser:
    """A headless Chromium with one page, driven over the DevTools pipe.

    Use it as a context manager: `with Browser() as browser: browser.open(path) ...`.
    `timeout` bounds every single wait, in seconds.
    """

    executable: str | None = None
    timeout: float = 30.0
    window: tuple[int, int] = (1280, 1000)
    extra_args: tuple[str, ...] = ()
    problems: list[Problem] = field(default_factory=list)
    events: list[dict] = field(default_factory=list)

    # Start-up ----------------------------------------------------------------------------------

    def __enter__(self) -> "Browser":
        self.start()
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def start(self) -> None:
        executable = self.executable or find_browser()
        if executable is None:
            raise FileNotFoundError("no Chromium found (tried $LAMPYR_CHROMIUM, " + ", ".join(BROWSER_NAMES) + ")")
        self._profile = tempfile.mkdtemp(prefix="lampyr-chromium-")
        self._process = None
        self._next_id = 0
        self._buffer = b""
        self._session = None
        args = [
            executable,
            "--headless=new",
            "--remote-debugging-pipe",
            f"--user-data-dir={self._profile}",
            f"--window-size={self.window[0]},{self.window[1]}",
            "--force-device-scale-factor=1",
            "--hide-scrollbars",
            "--mute-audio",
            *WEBGL_FLAGS,
            *OFFLINE_FLAGS,
            *self.extra_args,
        ]
        if os.geteuid() == 0:
            args.append("--no-sandbox")

        # Commands go parent -> child on fd 3, replies come back child -> parent on fd 4.
        # All four ends are first moved above 4, so that placing them at 3 and 4 in the child
        # can neither overwrite one another nor be a no-op dup2 that leaves close-on-exec set.
        command_read, self._command_write = (_above_four(fd) for fd in os.pipe())
        self._reply_read, reply_write = (_above_four(fd) for fd in os.pipe())

        def place_pipes() -> None:
            # In the child, before exec: put the two ends where Chromium expects them. dup2 makes
            # 3 and 4 inheritable; the originals are close-on-exec (PEP 446) and vanish at exec.
            os.dup2(command_read, 3)
            os.dup2(reply_write, 4)

        # pass_fds cannot do this: it keeps descriptors under their own numbers and implies
        # close_fds, which runs after preexec_fn and would close 3 and 4 again. Without close_fds
        # the child inherits only descriptors marked inheritable, which Python never does itself.

        try:
            with open(os.path.join(self._profile, "stderr.txt"), "wb") as stderr:
                self._process = subprocess.Popen(
                    args,
                    stdin=subprocess.DEVNULL,
                    stdout=subprocess.DEVNULL,
                    stderr=stderr,
                    close_fds=False,
                    preexec_fn=place_pipes,
                    start_new_session=True,  # its own process group, killed whole in close()
                )
        except BaseException:
            self.close()
            raise
        finally:
            os.close(command_read)  # the child's ends: only the child holds them now
            os.close(reply_write)
        try:
            self._open_page()
        except BaseException:
            self.close()
            raise

    def _open_page(self) -> None:
        """Opens one tab, attaches to it and turns on the domains whose events are collected."""
        self.version = self.send("Browser.getVersion")
        target = self.send("Target.createTarget", {"url": "about:blank"})["targetId"]
        self._session = self.send("Target.attachToTarget", {"targetId": target, "flatten": True})["sessionId"]
        for domain in ("Page", "Runtime", "Log", "Network"):
            self.send(f"{domain}.enable")
        try:
            self.send(
                "Network.emulateNetworkConditions",
                {"offline": True, "latency": 0, "downloadThroughput": -1, "uploadThroughput": -1},
            )
        except CDPError:
            pass  # a Chromium without it: the proxy and resolver flags keep the page offline anyway

    def close(self) -> None:
        """Kills the browser and its children and removes the profile; safe to call twice."""
        process = getattr(self, "_process", None)
        if process is not None:
            try:
                os.killpg(process.pid, signal.SIGKILL)  # the browser and every process it started
            except ProcessLookupError:
                pass
            try:
                process.wait(timeout=10)
            except subprocess.TimeoutExpired:
                pass
        self._process = None
        for name in ("_command_write", "_reply_read"):
            fd = getattr(self, name, None)
            if fd is not None:
                try:
                    os.close(fd)
                except OSError:
                    pass
                setattr(self, name, None)
        profile = getattr(self, "_profile", None)
        if profile:
            shutil.rmtree(profile, ignore_errors=True)
            self._profile = None

    def stderr(self) -> str:
        """What the browser wrote to its standard error so far (for failure messages)."""
        try:
            with open(os.path.join(self._profile, "stderr.txt"), encoding="utf-8", errors="replace") as f:
                return f.read()
        except (OSError, TypeError):
            return ""

    # Messages ----------------------------------------------------------------------------------

    def send(self, method: str, params: dict | None = None, *, browser_level: bool | None = None,
             timeout: float | None = None) -> dict:
        """Sends one command and returns its result; raises CDPError on an error or no reply.

        Commands of the Browser and Target domains go to the browser, the others to the page.
        """
        if browser_level is None:
            browser_level = method.split(".")[0] in ("Browser", "Target")
        self._next_id += 1
        message = {"id": self._next_id, "method": method, "params": params or {}}
        if not browser_level and self._session is not None:
            message["sessionId"] = self._session
        deadline = time.monotonic() + (timeout or self.timeout)
        self._write(json.dumps(message).encode() + b"\0", deadline)
        while True:
            reply = self._read(deadline, f"the reply to {method}")
            if reply.get("id") == message["id"]:
                if "error" in reply:
                    raise CDPError(f"{method}: {reply['error'].get('message')} ({reply['error'].get('code')})")
                return reply.get("result", {})
            self._record(reply)

    def wait_for(self, method: str, predicate=lambda params: True, timeout: float | None = None) -> dict:
        """Waits for an event of the page (`Page.loadEventFired`, ...) and returns its params.

        Events already received are searched first, then new ones, until `timeout`.
        """
        for event in self.events:
            if event["method"] == method and predicate(event.get("params", {})):
                self.events.remove(event)
                return event.get("params", {})
        deadline = time.monotonic() + (timeout or self.timeout)
        while True:
            message = self._read(deadline, f"the event {method}")
            if "id" in message:
                continue
            if message.get("method") == method and predicate(message.get("params", {})):
                self._record(message, keep=False)
                return message.get("params", {})
            self._record(message)

    def drain(self, seconds: float = 0.2) -> None:
        """Reads the events that arrive within `seconds` (so late console errors are seen)."""
        deadline = time.monotonic() + seconds
        try:
            while True:
                self._record(self._read(deadline, "events"))
        except TimeoutError:
            pass

    def _write(self, data: bytes, deadline: float) -> None:
        view = memoryview(data)
        while view:
            remaining = deadline - time.monotonic()
            if remaining <= 0 or not select.select([], [self._command_write], [], remaining)[1]:
                raise CDPError(f"the browser did not read a command in time{self._exit_note()}")
            view = view[os.write(self._command_write, view[: 1 << 16]):]

    def _read(self, deadline: float, what: str) -> dict:
        """The next message, read until `deadline`; TimeoutError when none came."""
        while b"\0" not in self._buffer:
            remaining = deadline - time.monotonic()
            if remaining <= 0 or not select.select([self._reply_read], [], [], remaining)[0]:
                raise TimeoutError(f"no {what} within the time allowed{self._exit_note()}")
            chunk = os.read(self._reply_read, 1 << 20)
            if not chunk:
                raise CDPError(f"the browser closed the pipe while waiting for {what}{self._exit_note()}")
            self._buffer += chunk
        message, self._buffer = self._buffer.split(b"\0", 1)
        return json.loads(message)

    def _exit_note(self) -> str:
        process = self._process
        if process is not None and process.poll() is not None:
            return f" (the browser exited with status {process.returncode}: {self.stderr()[-2000:]})"
        return ""

    def _record(self, message: dict, keep: bool = True) -> None:
        """Files an event: a Problem where it is one, and in `events` for wait_for."""
        method = message.get("method")
        if method is None:
            return
        params = message.get("params", {})
        if method == "Runtime.consoleAPICalled" and params.get("type") in ("error", "assert"):
            text = " ".join(str(a.get("value", a.get("description", ""))) for a in params.get("args", []))
            self.problems.append(Problem(f"console.{params['type']}", text))
        elif method == "Runtime.exceptionThrown":
            details = params.get("exceptionDetails", {})
            text = details.get("exception", {}).get("description") or details.get("text", "")
            where = f"{details.get('url', '')}:{details.get('lineNumber')}"
            self.problems.append(Problem("exception", f"{text} at {where}"))
        elif method == "Log.entryAdded" and params.get("entry", {}).get("level") == "error":
            entry = params["entry"]
            self.problems.append(Problem(f"log ({entry.get('source')})", f"{entry.get('text')} {entry.get('url', '')}"))
        elif method == "Network.requestWillBeSent":
            url = params.get("request", {}).get("url", "")
            if not url.startswith(LOCAL_SCHEMES):
                self.problems.append(Problem("network request", url))
        if keep:
            self.events.append(message)
            del self.events[:-500]

    # Page helpers ------------------------------------------------------------------------------

    def open(self, path: str, timeout: float | None = None) -> None:
        """Loads a file from disk (a path or a file:// URL) and waits for its load event."""
        url = path if path.startswith("file:") else "file://" + os.path.abspath(path)
        self.events.clear()
        result = self.send("Page.navigate", {"url": url})
        if result.get("errorText"):
            raise CDPError(f"could not open {url}: {result['errorText']}")
        self.wait_for("Page.loadEventFired", timeout=timeout)

    def evaluate(self, expression: str, await_promise: bool = False, timeout: float | None = None):
        """The value of a JavaScript expression in the page (JSON-serialisable values only)."""
        result = self.send(
            "Runtime.evaluate",
            {"expression": expression, "returnByValue": True, "awaitPromise": await_promise},
            timeout=timeout,
        )
        if "exceptionDetails" in result:
            details = result["exceptionDetails"]
            text = details.get("exception", {}).get("description") or details.get("text")
            raise CDPError(f"{expression!r} threw: {text}")
        return result.get("result", {}).get("value")

    def next_frames(self, count: int = 2) -> None:
        """Waits until the page has drawn `count` animation frames (rendering on demand done)."""
        self.evaluate(
            "new Promise(done => { let left = %d; const tick = () => --left > 0 ?"
            " requestAnimationFrame(tick) : done(true); requestAnimationFrame(tick); })" % count,
            await_promise=True,
        )

    def rect(self, selector: str) -> dict | None:
        """The element's bounding box in CSS pixels of the page ({x, y, width, height}), or None."""
        return self.evaluate(
            "(() => { const e = document.querySelector(%s); if (!e) return null;"
            " e.scrollIntoView({block: 'center'}); const r = e.getBoundingClientRect();"
            " return {x: r.left + scrollX, y: r.top + scrollY, width: r.width, height: r.height}; })()"
            % json.dumps(selector)
        )

    def screenshot(self, clip: dict | None = None) -> bytes:
        """A PNG of the page, or of the rectangle `clip` ({x, y, width, height}, CSS pixels)."""
        params: dict = {"format": "png", "captureBeyondViewport": False}
        if clip is not None:
            params["clip"] = {**{k: clip[k] for k in ("x", "y", "width", "height")}, "scale": 1}
        return base64.b64decode(self.send("Page.captureScreenshot", params)["data"])

    def _viewport_point(self, x: float, y: float) -> tuple[float, float]:
        scroll = self.evaluate("[scrollX, scrollY]")
        return x - scroll[0], y - scroll[1]

    def drag(self, start: tuple[float, float], end: tuple[float, float], steps: int = 10) -> None:
        """Presses the left button at `start`, moves to `end` in `steps` steps and lets go.

        Points are page coordinates in CSS pixels (as `rect` gives them).
        """
        x0, y0 = self._viewport_point(*start)
        x1, y1 = x0 + end[0] - start[0], y0 + end[1] - start[1]
        mouse = "Input.dispatchMouseEvent"
        self.send(mouse, {"type": "mouseMoved", "x": x0, "y": y0})
        self.send(mouse, {"type": "mousePressed", "x": x0, "y": y0, "button": "left", "buttons": 1, "clickCount": 1})
        for step in range(1, steps + 1):
            t = step / steps
            self.send(mouse, {"type": "mouseMoved", "x": x0 + (x1 - x0) * t, "y": y0 + (y1 - y0) * t,
                              "button": "left", "buttons": 1})
        self.send(mouse, {"type": "mouseReleased", "x": x1, "y": y1, "button": "left", "buttons": 0, "clickCount": 1})

    def wheel(self, at: tuple[float, float], delta_y: float) -> None:
        """Turns the mouse wheel by `delta_y` pixels at a page point (positive: towards the user)."""
        x, y = self._viewport_point(*at)
        self.send("Input.dispatchMouseEvent", {"type": "mouseWheel", "x": x, "y": y, "deltaX": 0, "deltaY": delta_y})

    def print_pdf(self, timeout: float | None = None) -> bytes:
        """The page printed to PDF with its own CSS page size and backgrounds, as bytes."""
        result = self.send(
            "Page.printToPDF",
            {"printBackground": True, "preferCSSPageSize": True},
            timeout=timeout or max(self.timeout, 120),
        )
        return base64.b64decode(result["data"])


# PNG -------------------------------------------------------------------------------------------


@dataclass
class Image:
    """Decoded pixels: `rows[y]` holds width * channels bytes (RGB or RGBA, 8 bits each)."""

    width: int
    height: int
    channels: int
    rows: list[bytes]

    def pixel(self, x: int, y: int) -> tuple[int, ...]:
        start = x * self.channels
        return tuple(self.rows[y][start : start + 3])

    def rgb(self) -> bytes:
        """All pixels as R, G, B bytes, row after row (alpha dropped)."""
        data = b"".join(self.rows)
        if self.channels == 3:
            return data
        out = bytearray(len(data) // 4 * 3)
        out[0::3], out[1::3], out[2::3] = data[0::4], data[1::4], data[2::4]
        return bytes(out)


def decode_png(data: bytes) -> Image:
    """Decodes an 8-bit RGB or RGBA, non-interlaced PNG (PNG spec, ISO/IEC 15948, section 9)."""
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError("not a PNG file")
    position, idat, header = 8, [], None
    while position < len(data):
        (length,) = struct.unpack(">I", data[position : position + 4])
        kind = data[position + 4 : position + 8]
        body = data[position + 8 : position + 8 + length]
        position += 12 + length
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat.append(body)
        elif kind == b"IEND":
            break
    if header is None:
        raise ValueError("PNG without IHDR")
    width, height, depth, colour_type, _compression, _filter, interlace = header
    channels = {2: 3, 6: 4}.get(colour_type)
    if depth != 8 or channels is None or interlace != 0:
        raise ValueError(f"PNG depth {depth}, colour type {colour_type}, interlace {interlace} not supported")
    raw = zlib.decompress(b"".join(idat))
    stride = width * channels
    rows: list[bytes] = []
    previous = bytearray(stride)
    for y in range(height):
        start = y * (stride + 1)
        kind, line = raw[start], bytearray(raw[start + 1 : start + 1 + stride])
        if kind == 1:  # Sub: add the byte one pixel to the left
            for i in range(channels, stride):
                line[i] = (line[i] + line[i - channels]) & 0xFF
        elif kind == 2:  # Up: add the byte above
            line = bytearray((a + b) & 0xFF for a, b in zip(line, previous))
        elif kind == 3:  # Average of left and above
            for i in range(stride):
                left = line[i - channels] if i >= channels else 0
                line[i] = (line[i] + ((left + previous[i]) >> 1)) & 0xFF
        elif kind == 4:  # Paeth predictor of left, above and upper left
            for i in range(stride):
                a = line[i - channels] if i >= channels else 0
                b = previous[i]
                c = previous[i - channels] if i >= channels else 0
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 0xFF
        elif kind != 0:
            raise ValueError(f"PNG row {y} has filter type {kind}")
        rows.append(bytes(line))
        previous = line
    return Image(width, height, channels, rows)


def pixel_variance(image: Image) -> float:
    """Variance of all R, G and B values of the image, in (8-bit level)²; 0 for one colour."""
    values = image.rgb()
    histogram = [values.count(bytes([level])) for level in range(256)]
    mean = sum(level * count for level, count in enumerate(histogram)) / len(values)
    return sum(count * (level - mean) ** 2 for level, count in enumerate(histogram)) / len(values)


def distinct_colours(image: Image, min_fraction: float = 0.01, quantum: int = 8) -> int:
    """How many colours (each channel binned by `quantum` levels) cover at least `min_fraction`
    of the image's pixels."""
    values = image.rgb()
    counts: dict[tuple[int, int, int], int] = {}
    for i in range(0, len(values), 3):
        key = (values[i] // quantum, values[i + 1] // quantum, values[i + 2] // quantum)
        counts[key] = counts.get(key, 0) + 1
    pixels = len(values) // 3
    return sum(1 for c in counts.values() if c >= min_fraction * pixels)


def mean_absolute_difference(first: Image, second: Image) -> float:
    """Mean over all R, G, B values of |first - second|, in 8-bit levels; the sizes must agree."""
    if (first.width, first.height) != (second.width, second.height):
        raise ValueError(f"images of {first.width}x{first.height} and {second.width}x{second.height}")
    a, b = first.rgb(), second.rgb()
    return sum(abs(x - y) for x, y in zip(a, b)) / len(a)
