"""Horizons by the convex-hull line sweep (method.html section 4), per tile.

A :class:`HorizonSweep` holds one tile (with its halo) and answers, for any
azimuth, the horizon tangent at every cell, or adds that direction's sector
radiance to accumulators.  Lines are placed in *global* raster coordinates so
that a tile with a halo of at least the search radius reproduces the untiled
result cell for cell.  Memory is a few tile-sized arrays; no sectors x cells
cube is ever held.
"""
import math
from collections import namedtuple

import numpy as np

from .direction import (NEAR_COLUMNS, SUB_RAYS, Direction, Orientation, Surface, crop_to_core,
                        near_pattern, plan_direction, sector_azimuths,
                        sub_ray_azimuths)  # noqa: F401  (NEAR_COLUMNS, SUB_RAYS, near_pattern: the public API)
from ..geometry import EARTH_RADIUS
from ..numba_runtime import KERNEL_LOCK, chunk_count, kernels
from ..sky.radiance import Normals, SkySums, summed_box
from .refine import sweep_needs

SECTOR_CENTRE, SECTOR_MEAN, SECTOR_MAX = 0, 1, 2
# Sectors by default: the fewest (multiple of 8) that meet mean |dV| <= 0.002
# and p99 <= 0.01 on all the shipped DEMs; at 32 the azimuth quadrature alone
# misses the mean on the Delft lidar (0.0021), at 48 ours gave 0.0014/0.0077 and, with
# a wall tile's longer near field and 3 rays a sector (method §4.8), 0.00032/0.0011.
DEFAULT_SECTORS = 48


class HorizonSweep:
    """Horizon sweeps over one tile.

    z        : 2-D float array of heights in metres (Z_FACTOR applied), NaN = nodata
    geometry : the tile's GridGeometry (its dx_rows are the tile's rows)
    origin   : (row, col) of z[0, 0] in the whole raster
    shape    : (rows, cols) of the whole raster
    radius   : search radius in metres, 0 or None = unlimited
    curvature: model earth curvature (method §5)
    sky      : keyword-only, None (the uniform sky's closed form) or the
               :class:`~.sky_tables.SectorTables` of another sky (method §2): V then has
               one plane per band of the sky
    far_field: the raster's :class:`core.horizon.pyramid.Pyramid` (keyword) or None (the
               plain sweep).  With a pyramid the full-resolution sweep reaches
               ``far_field.plan.near_radius`` (``radius`` is not used) and the
               pyramid's levels the rest (method §5.1); the tile's halo must be
               at least near_radius for tiles to equal the untiled result
    core     : (r0, r1, c0, c1), the cells of the tile whose horizons count (keyword;
               None: all).  With a finite radius each direction then sweeps only
               them and the terrain ahead of them (``direction.crop_to_core``);
               other cells' horizons are -inf or approximate, and V and the
               sky-view sum are added up over the core's cells only
    """

    def __init__(self, z, geometry, origin=(0, 0), shape=None, radius=0.0, curvature=False, *,
                 sky=None, far_field=None, core=None):
        self.K = kernels("kernels.horizon_entry")
        self.z = np.ascontiguousarray(z, dtype=np.float64)
        self.geometry = geometry
        self.origin = origin
        self.shape = tuple(shape) if shape is not None else self.z.shape
        self.radius = float(radius or 0.0)
        if self.radius >= raster_diagonal(self.shape, geometry):
            self.radius = 0.0   # a radius past every cell of the raster cuts nothing
        if far_field is not None:
            self.radius = float(far_field.plan.near_radius)
        self.inv_re = 1.0 / EARTH_RADIUS if curvature else 0.0
        self.valid = ~np.isnan(self.z)
        # the near field's columns and the rays a sector a tile with walls needs (method §4.8)
        self.near_columns, self.sub_rays = sweep_needs(self.z, geometry, core)
        self.has_nan = not bool(self.valid.all())
        N, M = self.z.shape
        self.P = np.empty((N, M))
        self.Q = np.empty((N, M))
        with KERNEL_LOCK:
            self.K.horn_gradient(self.z, np.ascontiguousarray(geometry.dx_rows, dtype=np.float64),
                                 float(geometry.dy), self.P, self.Q)
        # accumulators of the weighted sector terms and sin(horizon) (method §2), made when
        # a sum starts (``_sums``): none is held while a sum's result is handed over
        self.V = self.SV = None
        self._summed = (True, True)   # which of V and SV the sum in progress adds to
        self.core = None if core is None else tuple(int(x) for x in core)
        # the cells whose near field and sector terms are summed: the core's (the others
        # are not written)
        self._box = summed_box((N, M), self.core)
        self.sky = None
        if sky is not None:
            self.use_sky(sky)
        self.far = None
        if far_field is not None:
            from .far_field import TileFarField
            self.far = TileFarField(far_field, self.z, geometry, self.origin, self.core)

    def use_sky(self, tables):
        """Accumulate V under the sky of ``tables`` (SectorTables; None: the uniform sky).

        The accumulators start again from 0: V becomes ``(bands, rows, cols)``.
        """
        self.sky = tables
        self.V = self.SV = None

    def start_sums(self, radiance=True, sky_view=True):
        """Start a sum: the accumulators of V (``radiance``) and of the sky-view factor's
        sine (``sky_view``), zeros; one not asked for has no columns, so it holds no memory
        and the kernels leave it (method §2: a run that writes no sky-view factor)."""
        rows, cols = self.z.shape
        bands = () if self.sky is None else (self.sky.bands,)
        self.V = np.zeros(bands + (rows, cols if radiance else 0))
        self.SV = np.zeros((rows, cols if sky_view else 0))
        self._summed = (radiance, sky_view)

    def _sums(self):
        """The accumulators as SkySums, made (both, zeros) where no sum has started."""
        if self.SV is None:
            self.start_sums()
        return SkySums(self.V, self.SV)

    def _sweep(self, phi, out=None):
        """Horizon tangents of azimuth phi at every cell (original orientation).

        The line sweep runs in the oriented frame (method §4.1), reads the heights and
        the gradient through their oriented views and writes the
        far field through an oriented view of H, an array in the tile's own
        orientation (``out``, whose every cell is written, or a new one); the near
        field (each cell's own ray over its first NEAR_COLUMNS columns, method §4.4)
        then raises H in place, in that orientation.
        """
        H = np.empty(self.z.shape) if out is None else out
        plan = plan_direction(phi, self.geometry, self.z.shape, self.origin, self.shape,
                              self.radius, self.near_columns)
        o = plan.orientation
        direct = 0 < plan.lines.window <= plan.lines.near
        crop = None if direct or self.core is None else crop_to_core(plan, self.z.shape,
                                                                      self.core)
        if direct:
            # the radius within the near field: each cell's own ray is the whole search,
            # no line is swept (the direct march, method §4.9)
            direction = None
            H.fill(-np.inf)
            H[~self.valid] = np.nan
        else:
            # the sweep reads the heights and the gradient through their oriented views, as
            # it writes H: no copy a direction or orientation (method §4.1)
            heights, view = o.view(self.z), o.view(H)
            gradient = o.view(getattr(self, plan.gradient))
            lines, columns, steps = plan.lines, plan.columns, plan.steps
            if crop is not None:
                # only the core's cells and the terrain ahead of them (method §4.6)
                rows, cols, lines, columns, steps = crop
                heights, gradient = heights[rows, cols], gradient[rows, cols]
                view = _outside_filled(view, rows, cols, -np.inf)
            direction = Direction(Surface(heights, gradient, self.inv_re), lines, columns, steps)
        with KERNEL_LOCK:
            if direction is not None:
                self.K.sweep(direction, view,
                             max(1, min(direction.lines.count - 1, chunk_count())),
                             self.K.sweep_strategy(direction.lines,
                                                   direction.surface.heights.shape[0]))
            self.K.near_field(self.z, plan.near, plan.ray_step, self.inv_re, self.has_nan, H,
                              self._box)
        if self.far is not None:
            self.far.raise_horizons(phi, H, self.z, self.inv_re)
        return H

    # -- public -------------------------------------------------------------
    def horizon_tan(self, phi, out=None):
        """Horizon tangent tan(Theta) at every cell for azimuth phi (radians).

        -inf where no terrain is known ahead (raster edge), NaN at nodata cells.
        ``out``: a C-contiguous float64 array of the tile's shape to write them into
        (all of it is overwritten; a sum over directions passes the same one each time,
        so that no tile-sized raster is allocated, and its pages faulted, per direction).
        """
        return self._sweep(phi, out)

    def sector_tan(self, phi, sector_value=SECTOR_CENTRE, n_sectors=None, out=None):
        """The horizon tangent raster of the sector at azimuth phi.

        SECTOR_CENTRE: one ray at the sector centre (unbiased, the default);
        SECTOR_MEAN / SECTOR_MAX: the mean or maximum horizon angle of
        SUB_RAYS rays spread across the sector (the paper's two options;
        ``n_sectors`` may be fractional: 2 pi / the sector's width).
        ``out`` as in :meth:`horizon_tan`.
        """
        if sector_value == SECTOR_CENTRE:
            return self.horizon_tan(phi, out)
        acc = self.sector_horizon_tan(phi, n_sectors, sector_value)
        if out is None:
            return acc
        out[...] = acc
        return out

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

    def add_radiance_from_tan(self, H, phi, weight, *, sector=None):
        """Add one sector's term from its tangents H: the closed form, or the sky's tables
        of sector ``sector`` (method §2)."""
        normals = Normals(self.P, self.Q)
        sums = self._summing(0, "V")
        with KERNEL_LOCK:
            if self.sky is None:
                self.K.radiance_from_tan(np.ascontiguousarray(H), normals, math.sin(phi),
                                         math.cos(phi), weight, sums, self._box)
            else:
                self.K.radiance_from_tables(np.ascontiguousarray(H), normals, math.sin(phi),
                                            math.cos(phi), float(weight),
                                            self.sky.sector(sector), sums, self._box)

    def add_sky_view_from_tan(self, H, weight):
        """Add ``weight`` sin(max(Theta, 0)) to SV only: the sky-view factor without V."""
        sums = self._summing(1, "the sky-view factor")
        with KERNEL_LOCK:
            self.K.sine_from_tan(np.ascontiguousarray(H), weight, sums.sine, self._box)

    def _summing(self, which, name):
        """The accumulators (:meth:`_sums`), refusing a sum that :meth:`start_sums` left
        without its array (``which``: 0 V, 1 the sky-view factor's): the kernels do not test
        bounds."""
        sums = self._sums()
        if not self._summed[which]:
            raise ValueError(f"this sum was started without {name} (start_sums)")
        return sums

    def radiance(self):
        """Sum of the weighted sector terms (V) and of the weighted sin(horizon) (for SVF),
        each None where :meth:`start_sums` did not ask for it.

        Under a sky of one band V is ``(rows, cols)``; of three, ``(3, rows, cols)``.
        The accumulators themselves are handed over (no copy of two tile-sized arrays at
        a tile's peak); the sweep's sums start again from 0.
        """
        V, SV = self._sums()
        self.V = self.SV = None  # the next sum makes its own
        if V.ndim == 3 and V.shape[0] == 1:
            V = V[0]
        V, SV = [a if summed else None for a, summed in zip((V, SV), self._summed)]
        for a in (V, SV):
            if a is not None:
                a[..., ~self.valid] = np.nan
        return V, SV


def raster_diagonal(shape, geometry):
    """The longest distance between two cells of a raster of ``shape`` (metres)."""
    return math.hypot((shape[0] - 1) * float(geometry.dy),
                      (shape[1] - 1) * float(np.max(geometry.dx_rows)))


def sky_radiance(z, geometry, n_sectors=DEFAULT_SECTORS, sector_value=SECTOR_CENTRE, radius=0.0,
                 curvature=False, *, origin=(0, 0), shape=None, horizon_sink=None,
                 progress=None, sweep=None, sky=None, radiance=True, sky_view=True):
    """Horizon-technique radiance V and sky-view factor of one tile (method §2).

    Returns ``(V, SVF)``: V = 1 on an open plain; SVF = 1 - mean sin(max(Theta, 0)),
    the plain visible-sky fraction.  ``radiance=False``: V is not summed (None is
    returned for it; the sky-view factor then costs one cheap sum per sector);
    ``sky_view=False``: nor is SVF (None; no accumulator held, no sine summed), and with
    both False only the horizons are made (``horizon_sink``).  ``horizon_sink(i, H)`` (optional) receives
    each sector's horizon tangent raster (-inf where nothing is known ahead): one array,
    written again for the next sector, so a sink copies what it keeps.
    ``progress(k, n)`` is called after each sector (k done); if it returns True the
    computation stops with :class:`InterruptedError`.  ``sweep``: a fresh
    :class:`HorizonSweep` of this tile to use (and keep, e.g. for its point
    shadows) instead of building one from the arguments before it.

    ``sky``: None (the uniform sky, closed form) or a :class:`~.sky_tables.SectorTables`
    (from :func:`~.sky_tables.sweep_tables`, or a Sky or spec, tabulated here): its
    sectors (``azimuths``, ``weights``, possibly unequal, then replace the
    ``n_sectors`` equal ones, and ``horizon_sink`` gets their indices) and V per
    band of the sky (``(3, rows, cols)`` for a coloured one).
    """
    if sweep is None:
        sweep = HorizonSweep(z, geometry, origin, shape, radius, curvature)
    if sky is not None and not hasattr(sky, "values"):
        from ..sky.sky_tables import sweep_tables
        sky = sweep_tables(sky, n_sectors)
    if sky is not None:
        sweep.use_sky(sky)
    sectors = _sectors(sweep, n_sectors, sky)
    # a tile with walls: more rays a sector for V and SVF (method §4.8), under the uniform
    # sky only (a sky's sector tables integrate its radiance over the sector's one horizon)
    sub = (sweep.sub_rays if sector_value == SECTOR_CENTRE and (radiance or sky_view)
           and sky is None else 1)
    # every ray's tangents, the sector's centre ray's and then a wall tile's sub-rays', are
    # written into one raster, made once: no tile-sized raster allocated (and its pages
    # faulted) per direction or ray
    how = SectorSum(sub, sector_value, radiance, sky_view, np.empty(sweep.z.shape))
    if radiance or sky_view:
        sweep.start_sums(radiance, sky_view)
    for done, (i, phi, w, width) in enumerate(sectors):
        sector = None if sky is None else i
        _add_centre_ray(sweep, how, phi, w, width, sector)
        if horizon_sink is not None:
            horizon_sink(i, how.H)   # before the sub-rays write over the centre ray's
        _add_sub_rays(sweep, how, phi, w, width, sector)
        if progress is not None and progress(done + 1, len(sectors)):
            raise InterruptedError("cancelled")
    del how
    if not (radiance or sky_view):
        return None, None
    V, SV = sweep.radiance()
    if radiance and sub > 1:
        np.minimum(V, 1.0, out=V)  # a wall tile's sub-ray weights sum to 1 within rounding
    return V, (None if SV is None else np.subtract(1.0, SV, out=SV))


def _sectors(sweep, n_sectors, sky):
    """The sectors of a sum, in the order they are swept: (index, azimuth, weight, width as
    sectors a turn), the n_sectors equal ones or a sky's tables' own, in orientation order
    (the order of the sums since the sweep copied each orientation's heights once, kept so
    that the sums stay the same bit for bit)."""
    if sky is None:
        phis = sector_azimuths(n_sectors)
        weights, widths = [1.0 / n_sectors] * len(phis), [n_sectors] * len(phis)
    else:
        # sub-rays spread across each sector's own width
        phis, weights, widths = sky.azimuths, sky.weights, 2.0 * math.pi / np.diff(sky.bounds)
    g = sweep.geometry
    order = sorted(range(len(phis)), key=lambda i: Orientation(phis[i], g.dx_ref, g.dy).key)
    return [(i, phis[i], weights[i], widths[i]) for i in order]


# What every sector of one sum (sky_radiance) does alike: ``sub`` rays a sector (1: the
# centre ray only), the sector value, whether V and SVF are summed, and the raster every
# ray's tangents are written into, made once per tile (``H``).
SectorSum = namedtuple("SectorSum", ["sub", "sector_value", "radiance", "sky_view", "H"])


def _add_ray(sweep, how, H, phi, w_ray, sector):
    """One ray's tangents ``H`` of weight ``w_ray`` into the sums ``how`` (a SectorSum)
    asks for."""
    if how.radiance:
        sweep.add_radiance_from_tan(H, phi, w_ray, sector=sector)
    elif how.sky_view:
        sweep.add_sky_view_from_tan(H, w_ray)


def _add_centre_ray(sweep, how, phi, w, width, sector):
    """The sector's centre ray (or its sector value's sub-rays, SECTOR_MEAN / SECTOR_MAX),
    its tangents into ``how.H``, of weight ``w / how.sub`` into the sums."""
    _add_ray(sweep, how, sweep.sector_tan(phi, how.sector_value, width, out=how.H), phi,
             w / how.sub, sector)


def _add_sub_rays(sweep, how, phi, w, width, sector):
    """With ``how.sub`` > 1 (a wall tile, method §4.8), the sub-rays beside the centre ray,
    each of weight ``w / how.sub``, their tangents written over ``how.H`` one after
    another."""
    for j, phi_j in enumerate(sub_ray_azimuths(phi, width, how.sub) if how.sub > 1 else ()):
        if j == how.sub // 2:
            continue  # the centre ray, counted by _add_centre_ray
        _add_ray(sweep, how, sweep.horizon_tan(phi_j, how.H), phi_j, w / how.sub, sector)


def horizon_degrees(H):
    """Horizon angles in degrees from tangents; NaN where unknown."""
    with np.errstate(invalid="ignore"):
        return np.where(np.isfinite(H), np.degrees(np.arctan(H)), np.nan)


def scene_statistics(z, geometry):
    """(lowest, highest, steepest facet in radians) of a height tile, NaN ignored."""
    K = kernels("kernels.horizon_entry")
    z = np.ascontiguousarray(z, dtype=np.float64)
    if not np.isfinite(z).any():
        return math.nan, math.nan, 0.0
    with KERNEL_LOCK:
        steep = K.steepest_facet(z, np.ascontiguousarray(geometry.dx_rows, dtype=np.float64),
                                 float(geometry.dy))
    return float(np.nanmin(z)), float(np.nanmax(z)), math.atan(steep)


def _outside_filled(a, rows, cols, value):
    """``a[rows, cols]`` (slices with bounds), every cell of ``a`` outside it set to
    ``value``: the crop's cells are all written by the sweep, so only the rest is filled."""
    a[:rows.start] = value
    a[rows.stop:] = value
    a[rows, :cols.start] = value
    a[rows, cols.stop:] = value
    return a[rows, cols]
