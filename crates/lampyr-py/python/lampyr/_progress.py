"""Progress displays of long calls (``progress=True``): tqdm when it is installed, else a
one-line bar on stderr; or a callable ``progress(stage, done, total)``. By default
(``progress=None``) the display of ``progress=True`` is shown when stderr is a terminal, and none
otherwise; ``progress=False`` shows none.

The native layer calls ``update(stage, done, total)`` from the calling thread about every
50 ms while the engine works (``total`` is 0 when unknown), and ``close()`` at the end.
"""

from __future__ import annotations

import sys
import time


class _StderrBar:
    """``stage [=====>     ] done/total  elapsed (about N s left)`` on one line of stderr, redrawn
    in place."""

    width = 30

    def __init__(self, stream=None):
        self.stream = stream if stream is not None else sys.stderr
        self.stage = None
        self.started = time.monotonic()
        self.drawn = False
        self.length = 0

    def update(self, stage, done, total):
        if stage != self.stage:
            if self.drawn:
                self.stream.write("\n")
            self.stage = stage
            self.started = time.monotonic()
            self.length = 0
        elapsed = time.monotonic() - self.started
        if total > 0:
            filled = min(self.width, int(self.width * done / total))
            bar = "=" * filled + (">" if filled < self.width else "") + " " * (self.width - filled - 1)
            text = f"\r{stage:<28} [{bar[: self.width]}] {done}/{total} {elapsed:6.1f} s"
            if 0 < done < total:
                text += f" (about {elapsed * (total - done) / done:.0f} s left)"
        else:
            text = f"\r{stage:<28} {done} {elapsed:6.1f} s"
        # Spaces over what a longer line before it left.
        padded = text.ljust(self.length)
        self.length = len(text)
        self.stream.write(padded)
        self.stream.flush()
        self.drawn = True

    def close(self):
        if self.drawn:
            self.stream.write("\n")
            self.stream.flush()


class _Tqdm:
    """One tqdm bar a stage."""

    def __init__(self, tqdm):
        self.tqdm = tqdm
        self.bar = None
        self.stage = None

    def update(self, stage, done, total):
        if stage != self.stage:
            if self.bar is not None:
                self.bar.close()
            self.stage = stage
            self.bar = self.tqdm(total=total or None, desc=stage, leave=False)
        self.bar.update(done - self.bar.n)

    def close(self):
        if self.bar is not None:
            self.bar.close()


class _Callback:
    def __init__(self, function):
        self.function = function

    def update(self, stage, done, total):
        self.function(stage, done, total)

    def close(self):
        pass


def _stderr_is_a_terminal():
    stream = sys.stderr
    try:
        return stream is not None and stream.isatty()
    except (AttributeError, ValueError):
        return False


def display(progress):
    """The display ``progress`` asks for: None for False, a callable's wrapper, tqdm or the stderr
    bar for True, and for None (the default) what True gives when stderr is a terminal, else None."""
    if progress is None:
        progress = _stderr_is_a_terminal()
    if progress is False:
        return None
    if callable(progress):
        return _Callback(progress)
    if progress is True:
        try:
            from tqdm.auto import tqdm
        except ImportError:
            return _StderrBar()
        return _Tqdm(tqdm)
    raise TypeError(f"progress must be True, False or a callable(stage, done, total), got {progress!r}")
