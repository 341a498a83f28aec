"""The parametric lamps of ``lampyr lamp`` as meshes: one function a kind.

Each takes the options of :class:`lampyr.Lamp` (lengths in mm, as on the command line and in scene
files) and returns the lamp's closed, outward mesh in metres, standing on z = 0 with its axis
along +z (a straight tube lies along x, centred on the origin). Objects: ``"tube"`` (or
``"globe"``), the emitter; ``"tube-ends"``; ``"base"``, the housing and screw cap.
"""

from __future__ import annotations

from typing import Optional

from ._lampyr import Lamp, Mesh


def spiral_lamp(preset: Optional[str] = None, **options) -> Mesh:
    """A spiral CFL (presets 15W, 20W, 23W; default 23W: a double helix of a 10 mm tube,
    45 mm coil, 25 mm pitch, 3.5 turns, on an E27 base)."""
    return Lamp("spiral", preset, **options).mesh()


def u_tube_lamp(preset: Optional[str] = None, **options) -> Mesh:
    """A U-tube CFL, 1U to 4U (presets 1U-11W, 2U-11W, 3U-15W, 3U-20W; default 3U-15W)."""
    return Lamp("u-tube", preset, **options).mesh()


def straight_tube(preset: Optional[str] = None, **options) -> Mesh:
    """A straight tube (presets T5-14W, T5-28W, T8-18W, T8-36W, T8-58W; default T8-36W)."""
    return Lamp("straight", preset, **options).mesh()


def globe_lamp(**options) -> Mesh:
    """A globe: a geodesic sphere, the convex control case (default 60 mm on an E27 base)."""
    return Lamp("globe", **options).mesh()


__all__ = ["globe_lamp", "spiral_lamp", "straight_tube", "u_tube_lamp"]
