"""Plots with matplotlib (install ``lampyr[plot]``): illuminance maps, polar intensity curves, meshes
coloured by a value, near against far field. Each function draws into ``ax`` (a new figure when
None) and returns the axes. False colours are lampyr's own map by default (``colormap()``), the one
of the command line's pictures and of ``report.html``, so a result looks the same in all of them;
any matplotlib colour map can be given as ``cmap``.
"""

from __future__ import annotations

import numpy as np


def _pyplot():
    try:
        import matplotlib.pyplot as plt
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError("lampyr.plot needs matplotlib: pip install 'lampyr[plot]'") from e
    return plt


_COLORMAP = None


def colormap():
    """lampyr's colour map as a matplotlib ``ListedColormap`` named "lampyr": the 256 colours of
    the pictures (lightness rising linearly from violet through teal to yellow; NaN grey)."""
    global _COLORMAP
    if _COLORMAP is None:
        _pyplot()
        from matplotlib.colors import ListedColormap

        from ._lampyr import colour_map_table

        _COLORMAP = ListedColormap(np.asarray(colour_map_table(), dtype=float) / 255.0, name="lampyr")
        _COLORMAP.set_bad((150 / 255.0,) * 3)
    return _COLORMAP


def _cmap(cmap):
    return colormap() if cmap is None else cmap


def mesh_values(mesh, values, ax=None, cmap=None, label=""):
    """Draws `mesh` in 3-D with one value per triangle (a colour bar labelled `label`), for
    example ``Interception.triangle_self_interception`` or a receiver mesh's illuminance."""
    plt = _pyplot()
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    values = np.asarray(values, dtype=float)
    tris = mesh.vertices[mesh.triangles]
    if values.shape != (len(tris),):
        raise ValueError(f"one value per triangle needed: {len(tris)}, got {values.shape}")
    if ax is None:
        ax = plt.figure().add_subplot(projection="3d")
    norm = plt.Normalize(values.min(), values.max())
    cmap = _cmap(cmap)
    colours = plt.get_cmap(cmap)(norm(values))
    ax.add_collection3d(Poly3DCollection(tris, facecolors=colours, edgecolor="none"))
    lo, hi = mesh.bounds
    centre = (np.asarray(lo) + np.asarray(hi)) / 2
    half = max(np.asarray(hi) - np.asarray(lo)) / 2 or 1.0
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)
    ax.set_xlabel("x, m")
    ax.set_ylabel("y, m")
    ax.set_zlabel("z, m")
    plt.colorbar(plt.cm.ScalarMappable(norm=norm, cmap=cmap), ax=ax, label=label)
    return ax


def illuminance_map(x, y=None, lux=None, ax=None, levels=8, cmap=None):
    """A false-colour map of illuminance on a grid with iso-lux lines and a colour bar in lx.

    Either ``illuminance_map(receiver)`` with a grid ``ReceiverReport`` of ``run()``, drawn as
    ``lampyr run``'s picture is: as a person facing the measured side sees it, up up, the axes in
    room coordinates (``receiver.grid_view``); or ``illuminance_map(x, y, lux)`` with x (nx,) and
    y (ny,) in m and lux of shape (ny, nx) (``Grid.reshape`` gives it).
    """
    plt = _pyplot()
    view = None
    if y is None and lux is None and hasattr(x, "grid_view"):
        receiver = x
        view = receiver.grid_view
        if view is None:
            raise ValueError(f"receiver {receiver.name!r} is not a grid")
        x, y, lux = view["x_m"], view["y_m"], view["lx"]
    x, y, lux = np.asarray(x, dtype=float), np.asarray(y, dtype=float), np.asarray(lux, dtype=float)
    if lux.shape != (len(y), len(x)):
        raise ValueError(f"lux must be (len(y), len(x)) = ({len(y)}, {len(x)}), got {lux.shape}")
    if ax is None:
        ax = plt.figure().add_subplot()
    mesh = ax.pcolormesh(x, y, lux, shading="auto", cmap=_cmap(cmap))
    if min(lux.shape) >= 2 and np.ptp(lux) > 0:
        lines = ax.contour(x, y, lux, levels=levels, colors="white", linewidths=0.6)
        ax.clabel(lines, fmt="%.0f")
    ax.set_aspect("equal")
    if view is None:
        ax.set_xlabel("x, m")
        ax.set_ylabel("y, m")
    else:
        ax.set_xlabel(view["x_label"])
        ax.set_ylabel(view["y_label"])
        # The picture's right and up, whichever way the named coordinates run.
        ax.set_xlim(*sorted(ax.get_xlim(), reverse=view["x_reversed"]))
        ax.set_ylim(*sorted(ax.get_ylim(), reverse=view["y_reversed"]))
        ax.set_title(f"{receiver.name}: {view['caption']}")
    plt.colorbar(mesh, ax=ax, label="illuminance, lx")
    return ax


def polar_curves(distribution, flux_lm=None, planes=((0.0, 180.0), (90.0, 270.0)), gamma_step=1.0):
    """The curves of a polar intensity diagram: for each pair (C, C + 180°) of `planes`, the
    angles θ (radians, −π to π: negative on the C + 180° side, 0 at nadir) and I in cd/klm of
    `flux_lm` (default: the distribution's own flux; give the lamp's flux for the usual LOR
    scaling). Returns a list of (label, theta, cd_per_klm)."""
    flux = distribution.total_flux_lm if flux_lm is None else float(flux_lm)
    if not flux > 0:
        raise ValueError(f"the flux must be positive to scale to cd/klm, got {flux}")
    gamma = np.arange(0.0, 180.0 + gamma_step / 2, gamma_step)
    curves = []
    for c, opposite in planes:
        near = distribution.intensity_at(np.full_like(gamma, c), gamma)
        far = distribution.intensity_at(np.full_like(gamma, opposite), gamma)
        theta = np.concatenate([-gamma[::-1], gamma[1:]]) * np.pi / 180.0
        values = np.concatenate([far[::-1], near[1:]]) * 1000.0 / flux
        curves.append((f"C{c:g}–C{opposite:g}", theta, values))
    return curves


def polar_intensity(distribution, ax=None, flux_lm=None, planes=((0.0, 180.0), (90.0, 270.0))):
    """The polar intensity diagram of an IntensityDistribution: the C0–C180 and C90–C270 curves
    (by default) in cd/klm, nadir at the bottom (see ``polar_curves``)."""
    plt = _pyplot()
    if ax is None:
        ax = plt.figure().add_subplot(projection="polar")
    ax.set_theta_zero_location("S")
    for (label, theta, values), style in zip(polar_curves(distribution, flux_lm, planes), ["-", "--", ":", "-."] * 4):
        ax.plot(theta, values, style, label=label)
    ax.set_thetagrids(range(0, 360, 30), labels=[f"{abs(a if a <= 180 else a - 360)}°" for a in range(0, 360, 30)])
    ax.set_title("luminous intensity, cd/klm")
    ax.legend(loc="upper right", bbox_to_anchor=(1.25, 1.1))
    return ax


def distance_curves(distance, ax=None):
    """Near field over far field, E_near / E_far, against distance (m) for each direction of a
    PhotometricDistance, with the tolerance band and the photometric distance."""
    plt = _pyplot()
    if ax is None:
        ax = plt.figure().add_subplot()
    for curve in distance.curves:
        ratio = np.divide(curve.near_field_lx, curve.far_field_lx, out=np.ones_like(curve.near_field_lx),
                          where=curve.far_field_lx > 0)
        ax.semilogx(curve.distance_m, ratio, label=f"C {curve.c_deg:g}°, γ {curve.gamma_deg:g}°")
    ax.axhspan(1 - distance.tolerance, 1 + distance.tolerance, color="0.9")
    if distance.distance_m is not None:
        ax.axvline(distance.distance_m, color="0.4", linestyle="--", label=f"{distance.distance_m:.3f} m")
    ax.set_xlabel("distance from the lamp, m")
    ax.set_ylabel("E_near / E_far")
    ax.legend()
    return ax


__all__ = ["distance_curves", "illuminance_map", "mesh_values", "polar_curves", "polar_intensity"]
