"""Horizon profiles at points: the horizon of one cell in many directions, with the distance
to the terrain that sets it (skyshade:horizonprofile; method.html section 3.1).

A point's profile is the exact horizon of the cell holding it, seen from that cell's centre
and height, over the grid-line surface of method §3 (the surface the sweep models): each ray
is marched on its own, square by square, by the exact march of core/horizon/exact_horizons.py
(core/kernels/exact_march.py), which also returns where along the ray the highest line of sight
touches the terrain.  On the grid-line surface the horizon is always set at a grid-line
crossing, so that distance is exact for the surface; it is the horizontal distance in metres
(the metric spacing of the rows crossed on a geographic raster).

Azimuths are ``k 360 / n`` degrees clockwise from north, k = 0 .. n - 1 (north first, as
pvlib and PVGIS list them; not the sector centres of the raster algorithm).  Elevations are
degrees above the horizontal, negative where the terrain only falls away (a summit); NaN
where nothing lies ahead within the reach (the raster's edge next to the point).

The reach is the raster algorithm's (method §5): RADIUS where given, else the automatic
radius of the scene's relief and steepest facet for the tolerance, the whole raster where
that spans it; the earth's curvature (d^2 / 2R) is modelled where it matters over that reach.
Each point's terrain is read as a window of the reach around it (:func:`window`).
"""
import math
from collections import namedtuple

import numpy as np

from .exact_horizons import March, Rays, Surface, march_arguments
from ..geometry import DEFAULT_TOLERANCE, EARTH_RADIUS, curvature_matters
from ..numba_runtime import KERNEL_LOCK, kernels
from ..run.planning import horizon_radius

DEFAULT_AZIMUTHS = 360
MAX_AZIMUTHS = 36000

#: a point's profile: azimuths (degrees, (n,)), elevations (degrees) and distances (metres)
Profile = namedtuple("Profile", ["azimuth", "elevation", "distance"])
#: how far the profiles look: ``radius`` in metres (0: the whole raster) and ``curvature``
Reach = namedtuple("Reach", ["radius", "curvature"])


def profile_azimuths(n=DEFAULT_AZIMUTHS):
    """k 360 / n degrees, k = 0 .. n - 1 (clockwise from north, north first)."""
    return np.arange(int(n)) * (360.0 / int(n))


def reach(shape, geometry, relief, steepest, radius=0.0, tolerance=DEFAULT_TOLERANCE):
    """The :class:`Reach` of the raster algorithm for a scene (core.run.planning.horizon_radius;
    the curvature rule of core.run.planning.plan_run): ``radius`` 0 = automatic."""
    rows, cols = shape
    extent = math.hypot(cols * float(np.max(geometry.dx_rows)), rows * float(geometry.dy))
    r = horizon_radius(relief, steepest, radius, tolerance) if relief > 0 or radius > 0 else 0.0
    if not r > 0 or r >= extent:
        return Reach(0.0, curvature_matters(extent))
    return Reach(float(r), curvature_matters(r))


def window(shape, geometry, row, col, radius):
    """(r0, r1, c0, c1): the cells within ``radius`` metres of cell (row, col) along rows and
    columns (the whole raster for radius 0), clipped to the raster."""
    rows, cols = shape
    if not radius > 0:
        return 0, rows, 0, cols
    dx = float(np.min(geometry.dx_rows))
    nr = int(math.ceil(radius / float(geometry.dy))) + 2
    nc = int(math.ceil(radius / dx)) + 2
    return max(0, row - nr), min(rows, row + nr + 1), max(0, col - nc), min(cols, col + nc + 1)


def horizon_profile(z, geometry, rows, cols, n_azimuths=DEFAULT_AZIMUTHS, radius=0.0,
                    curvature=False):
    """The :class:`Profile` of cells (rows[i], cols[i]) of ``z`` (heights, NaN = nodata;
    ``geometry`` its GridGeometry, one dx per row): elevation and distance ``(points, n)``.
    ``radius`` metres (0: to the raster's edge), ``curvature``: the drop d^2 / 2R
    (method §5).  NaN rows at nodata cells."""
    K = kernels("kernels.exact_march")
    z, dx_rows, rows, cols = march_arguments(z, geometry, rows, cols)
    az = profile_azimuths(n_azimuths)
    tan = np.full((rows.shape[0], az.shape[0]), np.nan)
    dist = np.full_like(tan, np.nan)
    if rows.size and np.isfinite(z).any():
        inv_2re = 0.5 / EARTH_RADIUS if curvature else 0.0
        with KERNEL_LOCK:
            K.exact_horizon_tan_distance(
                Surface(z, dx_rows, float(geometry.dy), float(np.nanmax(z))),
                Rays(rows, cols, np.radians(az)), March(inv_2re, float(radius or 0.0), True),
                tan, dist)
    with np.errstate(invalid="ignore"):
        elevation = np.where(np.isfinite(tan), np.degrees(np.arctan(tan)),
                             np.where(tan == np.inf, 90.0, np.nan))
    return Profile(az, elevation, np.where(np.isnan(elevation), np.nan, dist))


def point_cells(geotransform, shape, xs, ys):
    """(rows, cols, inside) of map points (the DEM's CRS) on a north-up grid: the cell holding
    each point; ``inside`` False for points off the raster (rows, cols then -1)."""
    x0, dx, _, y0, _, dy = geotransform
    xs = np.asarray(xs, dtype=np.float64)
    ys = np.asarray(ys, dtype=np.float64)
    with np.errstate(invalid="ignore"):
        c = np.floor((xs - x0) / dx)
        r = np.floor((ys - y0) / dy)
    inside = (np.isfinite(r) & np.isfinite(c) & (r >= 0) & (r < shape[0]) & (c >= 0)
              & (c < shape[1]))
    return (np.where(inside, r, -1).astype(np.int64), np.where(inside, c, -1).astype(np.int64),
            inside)
