"""Horizons by the convex-hull line sweep (model.md section 4), per tile.

A :class:`HorizonSweep` holds one tile (with its halo) and answers, for any
azimuth, the horizon tangent at every cell, or adds that direction's sector
radiance to accumulators.  Lines are placed in *global* raster coordinates so
that a tile with a halo of at least the search radius reproduces the untiled
result cell for cell.  Memory is a few tile-sized arrays; no sectors x cells
cube is ever held.
"""
import math

import numpy as np

from ._numba import KERNEL_LOCK, kernels
from .geometry import EARTH_RADIUS

SECTOR_CENTRE, SECTOR_MEAN, SECTOR_MAX = 0, 1, 2
SUB_RAYS = 4
# Columns of each cell's own ray marched before the sweep lines take over.
# Measured against the dense reference at 32 sectors (mean / p99 |dV|), Delft
# lidar 0, 4, 8, 16: 0.0108/0.096, 0.0026/0.013, 0.0025/0.0095, 0.0023/0.0090
# (the 32-azimuth quadrature alone: 0.0021/0.0090); each column costs about
# 0.4 ns per cell and direction (vectorised), and the far field starts there.
NEAR_COLUMNS = 8
# Sectors by default: the fewest (multiple of 8) that meet mean |dV| <= 0.002
# and p99 <= 0.01 on all the shipped DEMs; at 32 the azimuth quadrature alone
# misses the mean on the Delft lidar (0.0021), at 48 ours gives 0.0014/0.0077.
DEFAULT_SECTORS = 48


def sector_azimuths(n_sectors):
    """Sector centres phi_i = (i + 1/2) 2 pi / Ns (radians, clockwise from north)."""
    return (np.arange(n_sectors) + 0.5) * (2.0 * math.pi / n_sectors)


def sub_ray_azimuths(phi, n_sectors, n_rays=SUB_RAYS):
    width = 2.0 * math.pi / n_sectors
    return phi + ((np.arange(n_rays) + 0.5) / n_rays - 0.5) * width


def near_pattern(s, near):
    """Samples of a cell's own ray over its first ``near`` columns (oriented frame).

    For the ray row = r + s * i (0 <= s <= 1) at column c + i: where it crosses
    each column (between rows r + floor(s i) and the next) and, in between,
    each row grid line (between columns c + i - 1 and c + i), in order of
    distance.  Returns (nr0, nc0, nr1, nc1, weight, length^2, 1/length) with
    the length in column steps; see _horizon_kernels.near_field, which takes
    the offsets in the tile's own frame (``_Orientation.offsets``).
    """
    rows = []
    for i in range(1, near + 1):
        y0, y1 = s * (i - 1), s * i
        m = math.floor(y1 - 1e-9)
        if s > 0 and m > math.floor(y0 + 1e-9):
            f = (m - y0) / s
            if 1e-9 < f < 1.0 - 1e-9:
                rows.append((m, i - 1, m, i, f, i - 1 + f))
        fl = math.floor(y1 + 1e-9)
        w = y1 - fl
        if w < 1e-9:
            rows.append((fl, i, fl, i, 0.0, float(i)))
        else:
            rows.append((fl, i, fl + 1, i, w, float(i)))
    a = np.array(rows, dtype=np.float64).reshape(-1, 6)
    ints = [np.ascontiguousarray(a[:, k], dtype=np.int64) for k in range(4)]
    f = a[:, 5]
    return (*ints, np.ascontiguousarray(a[:, 4]), f * f, 1.0 / f)


def _chunks():
    import numba
    return 8 * numba.get_num_threads()


class _Orientation:
    """Transpose/flip that turns azimuth phi into +1 column, +s rows per sample."""

    __slots__ = ("transpose", "flip_c", "flip_r", "s", "key")

    def __init__(self, phi, dx_ref, dy):
        dc = math.sin(phi) / dx_ref
        dr = -math.cos(phi) / dy
        # snap round-off so axis and diagonal directions give exact lines
        if abs(dc) < 1e-12:
            dc = 0.0
        if abs(dr) < 1e-12:
            dr = 0.0
        self.transpose = abs(dc) < abs(dr)
        if self.transpose:
            major, minor = dr, dc
        else:
            major, minor = dc, dr
        self.flip_c = major < 0
        self.flip_r = minor < 0
        s = abs(minor) / abs(major)
        self.s = 1.0 if abs(s - 1.0) < 1e-12 else s
        self.key = (self.transpose, self.flip_c, self.flip_r)

    def offsets(self, dr, dc):
        """Oriented (row, column) offsets seen in the tile's own frame."""
        if self.flip_r:
            dr = -dr
        if self.flip_c:
            dc = -dc
        return (dc, dr) if self.transpose else (dr, dc)

    def view(self, a):
        """The array seen in this orientation (a view, no copy)."""
        if self.transpose:
            a = a.T
        if self.flip_c:
            a = a[:, ::-1]
        if self.flip_r:
            a = a[::-1, :]
        return a


class HorizonSweep:
    """Horizon sweeps over one tile.

    z        : 2-D float array of heights in metres (Z_FACTOR applied), NaN = nodata
    geometry : the tile's GridGeometry (its dx_rows are the tile's rows)
    origin   : (row, col) of z[0, 0] in the whole raster
    shape    : (rows, cols) of the whole raster
    radius   : search radius in metres, 0 or None = unlimited
    curvature: model earth curvature (model.md 5)
    """

    def __init__(self, z, geometry, origin=(0, 0), shape=None, radius=0.0, curvature=False):
        self.K = kernels("_horizon_kernels")
        self.z = np.ascontiguousarray(z, dtype=np.float64)
        self.geometry = geometry
        self.origin = origin
        self.shape = tuple(shape) if shape is not None else self.z.shape
        self.radius = float(radius or 0.0)
        self.inv_re = 1.0 / EARTH_RADIUS if curvature else 0.0
        self.valid = ~np.isnan(self.z)
        self.has_nan = not bool(self.valid.all())
        N, M = self.z.shape
        self.P = np.empty((N, M))
        self.Q = np.empty((N, M))
        with KERNEL_LOCK:
            self.K.horn_gradient(self.z, np.ascontiguousarray(geometry.dx_rows, dtype=np.float64),
                                 float(geometry.dy), self.P, self.Q)
        # cos(delta) of the Horn normal, once per tile rather than per direction
        self.C = 1.0 / np.sqrt(1.0 + self.P * self.P + self.Q * self.Q)
        self._oriented = {}
        self._heights = (None, None)  # the last orientation's contiguous heights
        # accumulators of the weighted sector terms and sin(horizon), model.md 2
        self.V = np.zeros((N, M))
        self.SV = np.zeros((N, M))

    # -- orientation bookkeeping --------------------------------------------
    def _oriented_copy(self, name, o):
        """Contiguous oriented copy of z, P or Q (cached per transpose)."""
        key = (name, o.transpose)
        a = self._oriented.get(key)
        if a is None:
            src = getattr(self, name)
            a = np.ascontiguousarray(src.T) if o.transpose else src
            self._oriented[key] = a
        view = a
        if o.flip_c:
            view = view[:, ::-1]
        if o.flip_r:
            view = view[::-1, :]
        return view

    def _sweep(self, phi):
        """Horizon tangents of azimuth phi at every cell (original orientation).

        The line sweep runs in the oriented frame and writes the far field
        through an oriented view of H, an array in the tile's own orientation;
        the near field (each cell's own ray over its first NEAR_COLUMNS
        columns) then raises H in place, in that orientation.
        """
        g = self.geometry
        o = _Orientation(phi, g.dx_ref, g.dy)
        if self._heights[0] != o.key:
            self._heights = (o.key, np.ascontiguousarray(self._oriented_copy("z", o)))
        A = self._heights[1]
        N, M = A.shape
        GN, GM = self.shape
        r0, c0 = self.origin
        if o.transpose:
            GN, GM, r0, c0 = GM, GN, c0, r0
        c0o = GM - (c0 + M) if o.flip_c else c0
        # global lines row = k + s*col  ->  local row = k' + phase + s*col; the
        # integer part of the offset only renumbers lines
        sc = o.s * c0o
        phase = sc - math.floor(sc)
        kmin = int(math.floor(-phase - o.s * (M - 1))) - 1
        nlines = N + 1 - kmin
        dx_rows = np.ascontiguousarray(g.dx_rows, dtype=np.float64)
        ones_r = np.ones(N)
        ones_c = np.ones(M)
        # metres of one column step of the sweep, per row of the tile (the
        # near field's frame), then along the ray in the oriented frame
        # (h_r[row] * h_c[col]), and of one oriented row across it
        # (mn_row[row] * mn_col[col])
        if o.transpose:
            step = np.hypot(g.dy, o.s * dx_rows)
            mn_row, mn_col = ones_r, np.ascontiguousarray(dx_rows[::-1] if o.flip_c else dx_rows)
            h_ref = math.hypot(g.dy, o.s * g.dx_ref)
            h_r, h_c = ones_r, np.ascontiguousarray(step[::-1] if o.flip_c else step)
        else:
            step = np.hypot(dx_rows, o.s * g.dy)
            mn_row, mn_col = ones_r, np.full(M, g.dy)
            h_ref = math.hypot(g.dx_ref, o.s * g.dy)
            h_r, h_c = np.ascontiguousarray(step[::-1] if o.flip_r else step), ones_c
        W = 0
        if self.radius > 0:
            W = max(1, int(math.floor(self.radius / h_ref + 1e-9)))
        near = min(NEAR_COLUMNS, W) if W > 0 else NEAR_COLUMNS
        # the physical gradient along the oriented rows: east (+p) or south (-q), flipped
        sign = -1.0 if o.flip_r else 1.0
        if o.transpose:
            G, lat = self._oriented_copy("P", o), sign
        else:
            G, lat = self._oriented_copy("Q", o), -sign
        nr0, nc0, nr1, nc1, nw, nf2, nif = near_pattern(o.s, near)
        nr0, nc0 = o.offsets(nr0, nc0)
        nr1, nc1 = o.offsets(nr1, nc1)
        H = np.empty(self.z.shape)
        with KERNEL_LOCK:
            self.K.sweep(A, phase, o.s, h_r, h_c, mn_row, mn_col, W, c0o, self.inv_re,
                         kmin, nlines, G, lat, near, o.view(H),
                         max(1, min(nlines - 1, _chunks())))
            self.K.near_field(self.z, nr0, nc0, nr1, nc1, nw, nf2, nif, step, self.inv_re,
                              self.has_nan, H)
        return H

    # -- public -------------------------------------------------------------
    def horizon_tan(self, phi):
        """Horizon tangent tan(Theta) at every cell for azimuth phi (radians).

        -inf where no terrain is known ahead (raster edge), NaN at nodata cells.
        """
        return self._sweep(phi)

    def add_sector(self, phi, weight, sector_value=SECTOR_CENTRE, n_sectors=None):
        """Add ``weight`` x the sector radiance of azimuth phi to V (and SV).

        SECTOR_CENTRE: one ray at the sector centre (unbiased, the default);
        SECTOR_MEAN / SECTOR_MAX: the mean or maximum horizon angle of
        SUB_RAYS rays spread across the sector (the paper's two options).
        Returns the sector's horizon tangent raster.
        """
        if sector_value == SECTOR_CENTRE:
            H = self.horizon_tan(phi)
        else:
            H = self.sector_horizon_tan(phi, n_sectors, sector_value)
        self.add_radiance_from_tan(H, phi, weight)
        return H

    def sector_horizon_tan(self, phi, n_sectors, sector_value):
        """Sector horizon tangent from SUB_RAYS sub-rays (mean angle or maximum)."""
        rays = sub_ray_azimuths(phi, n_sectors)
        acc = np.zeros(self.z.shape) if sector_value == SECTOR_MEAN else None
        for ray in rays:
            h = self.horizon_tan(ray)
            if sector_value == SECTOR_MEAN:
                acc += np.arctan(np.where(np.isfinite(h), h, -np.inf))
            else:
                acc = h if acc is None else np.fmax(acc, h)
        if sector_value == SECTOR_MEAN:
            with np.errstate(invalid="ignore"):
                acc = np.tan(acc / len(rays))
            # the mean of a ray with nothing ahead (-pi/2) gives a finite angle;
            # -inf everywhere means unknown, kept as such
            acc[~self.valid] = np.nan
        return acc

    def add_radiance_from_tan(self, H, phi, weight):
        with KERNEL_LOCK:
            self.K.radiance_from_tan(np.ascontiguousarray(H), self.P, self.Q, self.C,
                                     math.sin(phi), math.cos(phi), weight, self.V, self.SV)

    def radiance(self):
        """Sum of the weighted sector terms (V) and of the weighted sin(horizon) (for SVF)."""
        V = self.V.copy()
        SV = self.SV.copy()
        V[~self.valid] = np.nan
        SV[~self.valid] = np.nan
        return V, SV


def sky_radiance(z, geometry, n_sectors=DEFAULT_SECTORS, sector_value=SECTOR_CENTRE, radius=0.0,
                 curvature=False, origin=(0, 0), shape=None, horizon_sink=None,
                 progress=None, sweep=None):
    """Horizon-technique radiance V and sky-view factor of one tile (model.md 2).

    Returns ``(V, SVF)``: V = 1 on an open plain; SVF = 1 - mean sin(max(Theta, 0)),
    the plain visible-sky fraction.  ``horizon_sink(i, H)`` (optional) receives
    each sector's horizon tangent raster (-inf where nothing is known ahead).
    ``progress(k, n)`` is called after each sector (k done); if it returns True the
    computation stops with :class:`InterruptedError`.  ``sweep``: a fresh
    :class:`HorizonSweep` of this tile to use (and keep, e.g. for its point
    shadows) instead of building one from the arguments before it.
    """
    if sweep is None:
        sweep = HorizonSweep(z, geometry, origin, shape, radius, curvature)
    w = 1.0 / n_sectors
    phis = sector_azimuths(n_sectors)
    # sectors of one octant share an orientation, so the oriented heights are made once
    g = sweep.geometry
    order = sorted(range(n_sectors), key=lambda i: _Orientation(phis[i], g.dx_ref, g.dy).key)
    for done, i in enumerate(order):
        H = sweep.add_sector(phis[i], w, sector_value, n_sectors)
        if horizon_sink is not None:
            horizon_sink(i, H)
        if progress is not None and progress(done + 1, n_sectors):
            raise InterruptedError("cancelled")
    V, SV = sweep.radiance()
    return V, 1.0 - SV


def horizon_degrees(H):
    """Horizon angles in degrees from tangents; NaN where unknown."""
    with np.errstate(invalid="ignore"):
        return np.where(np.isfinite(H), np.degrees(np.arctan(H)), np.nan)


def scene_statistics(z, geometry):
    """(lowest, highest, steepest facet in radians) of a height tile, NaN ignored."""
    K = kernels("_horizon_kernels")
    z = np.ascontiguousarray(z, dtype=np.float64)
    if not np.isfinite(z).any():
        return math.nan, math.nan, 0.0
    with KERNEL_LOCK:
        steep = K.steepest_facet(z, np.ascontiguousarray(geometry.dx_rows, dtype=np.float64),
                                 float(geometry.dy))
    return float(np.nanmin(z)), float(np.nanmax(z)), math.atan(steep)
