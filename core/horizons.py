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


def sector_azimuths(n_sectors):
    """Sector centres phi_i = (i + 1/2) 2 pi / Ns (radians, clockwise from north)."""
    return (np.arange(n_sectors) + 0.5) * (2.0 * math.pi / n_sectors)


def sub_ray_azimuths(phi, n_sectors, n_rays=SUB_RAYS):
    width = 2.0 * math.pi / n_sectors
    return phi + ((np.arange(n_rays) + 0.5) / n_rays - 0.5) * width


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
        N, M = self.z.shape
        self.P = np.empty((N, M))
        self.Q = np.empty((N, M))
        with KERNEL_LOCK:
            self.K.horn_gradient(self.z, np.ascontiguousarray(geometry.dx_rows, dtype=np.float64),
                                 float(geometry.dy), self.P, self.Q)
        # cos(delta) of the Horn normal, once per tile rather than per direction
        self.C = 1.0 / np.sqrt(1.0 + self.P * self.P + self.Q * self.Q)
        self._oriented = {}
        self._acc = {}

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

    def _sweep(self, phi, mode, weight=0.0):
        """Run the fused sweep kernel for azimuth phi.

        mode 0 adds ``weight`` x the sector radiance to the accumulators;
        mode 1 returns the horizon tangent raster (original orientation).
        """
        g = self.geometry
        o = _Orientation(phi, g.dx_ref, g.dy)
        A = np.ascontiguousarray(self._oriented_copy("z", o))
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
        if o.transpose:
            dx = dx_rows[::-1] if o.flip_c else dx_rows
            mj_row, mj_col = ones_r, np.full(M, g.dy)
            mn_row, mn_col = ones_r, np.ascontiguousarray(dx)
            h_ref = math.hypot(g.dy, o.s * g.dx_ref)
        else:
            dx = dx_rows[::-1] if o.flip_r else dx_rows
            mj_row, mj_col = np.ascontiguousarray(dx), ones_c
            mn_row, mn_col = ones_r, np.full(M, g.dy)
            h_ref = math.hypot(g.dx_ref, o.s * g.dy)
        W = 0
        if self.radius > 0:
            W = max(1, int(math.floor(self.radius / h_ref + 1e-9)))
        P = self._oriented_copy("P", o)
        Q = self._oriented_copy("Q", o)
        C = self._oriented_copy("C", o)
        if mode == 0:
            V = self._accumulator("V", o)
            SV = self._accumulator("SV", o)
        else:
            V = SV = np.full((N, M), np.nan)
        # the physical gradient along the oriented rows: south (-q) or east (+p), flipped
        sign = -1.0 if o.flip_r else 1.0
        lat_p, lat_q = (sign, 0.0) if o.transpose else (0.0, -sign)
        with KERNEL_LOCK:
            self.K.sweep(A, phase, o.s, mj_row, mj_col, mn_row, mn_col, W, c0o, self.inv_re,
                         kmin, nlines, P, Q, C, lat_p, lat_q, math.sin(phi), math.cos(phi),
                         weight, V, SV, mode, max(1, min(nlines - 1, _chunks())))
        return None if mode == 0 else self._unorient(V, o)

    def _accumulator(self, name, o):
        """Oriented, writable view of a float64 accumulator (zeros at first use)."""
        key = (name, o.transpose)
        a = self._acc.get(key)
        if a is None:
            n, m = self.z.shape
            a = np.zeros((m, n) if o.transpose else (n, m))
            self._acc[key] = a
        view = a
        if o.flip_c:
            view = view[:, ::-1]
        if o.flip_r:
            view = view[::-1, :]
        return view

    def _total(self, name):
        out = np.zeros(self.z.shape)
        for (nm, transposed), a in self._acc.items():
            if nm == name:
                out += a.T if transposed else a
        return out

    # -- public -------------------------------------------------------------
    def horizon_tan(self, phi):
        """Horizon tangent tan(Theta) at every cell for azimuth phi (radians).

        -inf where no terrain is known ahead (raster edge), NaN at nodata cells.
        """
        return self._sweep(phi, 1)

    @staticmethod
    def _unorient(a, o):
        if o.flip_r:
            a = a[::-1, :]
        if o.flip_c:
            a = a[:, ::-1]
        if o.transpose:
            a = a.T
        return np.ascontiguousarray(a)

    def add_sector(self, phi, weight, sector_value=SECTOR_CENTRE, n_sectors=None):
        """Add ``weight`` x the sector radiance of azimuth phi to V (and SV).

        SECTOR_CENTRE: one ray at the sector centre (unbiased, the default);
        SECTOR_MEAN / SECTOR_MAX: the mean or maximum horizon angle of
        SUB_RAYS rays spread across the sector (the paper's two options).
        Returns the sector's horizon tangent raster only when it was formed
        anyway (sub-ray modes), else None.
        """
        if sector_value == SECTOR_CENTRE:
            self._sweep(phi, 0, weight)
            return None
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
        V = self._acc.setdefault(("V", False), np.zeros(self.z.shape))
        SV = self._acc.setdefault(("SV", False), np.zeros(self.z.shape))
        with KERNEL_LOCK:
            self.K.radiance_from_tan(np.ascontiguousarray(H), self.P, self.Q, self.C,
                                     math.sin(phi), math.cos(phi), weight, V, SV)

    def radiance(self):
        """Sum of the weighted sector terms (V) and of the weighted sin(horizon) (for SVF)."""
        V = self._total("V")
        SV = self._total("SV")
        V[~self.valid] = np.nan
        SV[~self.valid] = np.nan
        return V, SV


def sky_radiance(z, geometry, n_sectors=32, sector_value=SECTOR_CENTRE, radius=0.0,
                 curvature=False, origin=(0, 0), shape=None, horizon_sink=None,
                 progress=None):
    """Horizon-technique radiance V and sky-view factor of one tile (model.md 2).

    Returns ``(V, SVF)``: V = 1 on an open plain; SVF = 1 - mean sin(max(Theta, 0)),
    the plain visible-sky fraction.  ``horizon_sink(i, H)`` (optional) receives
    each sector's horizon tangent raster (-inf where nothing is known ahead).
    ``progress(i, n)`` is called after each sector; if it returns True the
    computation stops with :class:`InterruptedError`.
    """
    sweep = HorizonSweep(z, geometry, origin, shape, radius, curvature)
    w = 1.0 / n_sectors
    for i, phi in enumerate(sector_azimuths(n_sectors)):
        if horizon_sink is not None:
            if sector_value == SECTOR_CENTRE:
                H = sweep.horizon_tan(phi)
                sweep.add_radiance_from_tan(H, phi, w)
            else:
                H = sweep.add_sector(phi, w, sector_value, n_sectors)
            horizon_sink(i, H)
        else:
            sweep.add_sector(phi, w, sector_value, n_sectors)
        if progress is not None and progress(i + 1, n_sectors):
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
