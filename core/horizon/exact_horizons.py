"""Exact horizons of chosen cells, and their V: the truth the settings report scores against.

The horizon sweep (method.html section 4) finds every cell's horizon at a few
dozen azimuths with approximations of its own: sweep lines a cell apart,
blended (method §4.5), and a near field only NEAR_COLUMNS long (§4.4).  Its
own limit at many sectors cannot show that bias.  Here, for a few hundred
cells, each ray is marched on its own, exactly, over the surface the sweep
models: the grid-line surface of method §3 (or, with ``grid_lines_only=False``,
the whole bilinear surface), at EXACT_AZIMUTHS azimuths, with the same Horn
normals (method §1) and the same sector term (method §2) as the sweep.  So
|V - exact| of a setting is that setting's whole error on the scored cells:
the sweep's horizons and its azimuth quadrature together.

tests/reference.py has the same ray march, written separately from the same
method page, for the accuracy tests; it stays separate on purpose (a test of
the core must not run the core's code as its truth), and it checks this one.
"""
import math
from collections import namedtuple

import numpy as np

from ..numba_runtime import KERNEL_LOCK, kernels
from ..geometry import EARTH_RADIUS
from ..sky.radiance import Normals, SkySums, summed_box

# Azimuths of the exact V (sector centres).  The quadrature error of an
# equal-weight rule over azimuths falls about as 1/N on terrain with walls
# (measured on the shipped Delft lidar: 0.0021 mean at 32); at 720 it is
# below 1e-4 there, a twentieth of the report's default target.
EXACT_AZIMUTHS = 720

# The records of the exact march (core/kernels/exact_march.py): the surface the rays
# cross (heights, east-west spacing per row, north-south spacing, the highest
# height, for pruning), the rays (start cells and azimuths), and how they run
# (1 / 2R or 0 for no curvature, method §5; the radius in metres or 0 for
# none; ``grid_only``: over the grid-line surface of method §3 alone).
Surface = namedtuple("Surface", ["z", "dx_rows", "dy", "zmax"])
Rays = namedtuple("Rays", ["rows", "cols", "phis"])
March = namedtuple("March", ["inv_2re", "max_dist", "grid_only"])


def azimuths(n):
    """Sector centres (i + 1/2) 2 pi / n, radians clockwise from north (method §1)."""
    return (np.arange(n) + 0.5) * (2.0 * math.pi / n)


def exact_horizons(z, geometry, rows, cols, phis, radius=0.0, curvature=False,
                   grid_lines_only=True):
    """Horizon tangents tan(Theta) of cells (rows[i], cols[i]) at azimuths ``phis``.

    Returns shape (len(rows), len(phis)): -inf where no terrain lies ahead
    (the raster's edge is open sky, method §6), NaN at nodata cells.
    ``radius`` in metres (0 = unlimited), ``curvature``: the drop d^2 / 2R of
    method §5.
    """
    K = kernels("kernels.exact_march")
    z, dx_rows, rows, cols = march_arguments(z, geometry, rows, cols)
    phis = np.ascontiguousarray(phis, dtype=np.float64)
    out = np.empty((rows.shape[0], phis.shape[0]))
    if rows.size == 0 or not np.isfinite(z).any():
        out[:] = np.nan
        return out
    inv_2re = 0.5 / EARTH_RADIUS if curvature else 0.0
    with KERNEL_LOCK:
        K.exact_horizon_tan(Surface(z, dx_rows, float(geometry.dy), float(np.nanmax(z))),
                            Rays(rows, cols, phis),
                            March(inv_2re, float(radius or 0.0), bool(grid_lines_only)), out)
    return out


def exact_radiance(z, geometry, rows, cols, n_azimuths=EXACT_AZIMUTHS, radius=0.0,
                   curvature=False, grid_lines_only=True):
    """V and sky-view factor of cells (rows[i], cols[i]) from exact horizons (method §2).

    The sector sum of method §2 over ``n_azimuths`` equal sectors, each at its
    centre ray's exact horizon, with the sweep's own Horn normals and sector
    term (core/kernels/radiance.py), so only the horizons and the number of
    azimuths differ from a sweep.  NaN at nodata cells.
    """
    HK = kernels("kernels.horizon_entry")
    rows = np.asarray(rows, dtype=np.int64)
    cols = np.asarray(cols, dtype=np.int64)
    phis = azimuths(n_azimuths)
    H = exact_horizons(z, geometry, rows, cols, phis, radius, curvature, grid_lines_only)
    z = np.ascontiguousarray(z, dtype=np.float64)
    P = np.empty(z.shape)
    Q = np.empty(z.shape)
    with KERNEL_LOCK:
        HK.horn_gradient(z, np.ascontiguousarray(geometry.dx_rows, dtype=np.float64),
                         float(geometry.dy), P, Q)
    # the chosen cells as one row, so the sweep's per-sector kernel serves them
    p = np.ascontiguousarray(P[rows, cols][None, :])
    q = np.ascontiguousarray(Q[rows, cols][None, :])
    V = np.zeros_like(p)
    SV = np.zeros_like(p)
    Ht = np.ascontiguousarray(H.T)
    w = 1.0 / n_azimuths
    with KERNEL_LOCK:
        for a, phi in enumerate(phis):
            HK.radiance_from_tan(Ht[a:a + 1], Normals(p, q), math.sin(phi), math.cos(phi),
                                 w, SkySums(V, SV), summed_box(p.shape))
    V, SV = V[0], SV[0]
    bad = np.isnan(z[rows, cols])
    V[bad] = np.nan
    SV[bad] = np.nan
    return V, 1.0 - SV


def march_arguments(z, geometry, rows, cols):
    """``(z, dx_rows, rows, cols)`` as the exact march's kernels take them: contiguous
    float64 heights and spacings (one east-west spacing per row of z), int64 cells."""
    z = np.ascontiguousarray(z, dtype=np.float64)
    dx_rows = np.ascontiguousarray(geometry.dx_rows, dtype=np.float64)
    if dx_rows.shape != (z.shape[0],):
        raise ValueError("geometry must have one east-west spacing per row of z")
    return (z, dx_rows, np.ascontiguousarray(rows, dtype=np.int64),
            np.ascontiguousarray(cols, dtype=np.int64))
