"""Topographic openness from sector horizons (Yokoyama, Shirasawa and Pike 2002).

Openness is the angle from the zenith down to the horizon, averaged over the
directions: in degrees, for horizon elevation angles ``beta_i`` (each the
largest elevation angle of the terrain within the search radius along
direction i, negative where the terrain only falls away)::

    positive openness  = (1/Ns) sum_i (90 - beta_i)
    negative openness  = (1/Ns) sum_i (90 - beta'_i),   beta' of the inverted surface -z

``beta'_i = -delta_i`` with ``delta_i`` the lowest elevation angle of the real
surface within the radius (negative below the horizontal), so negative
openness is Yokoyama's ``mean(90 + delta_i)``: the same function of the
horizons of ``-z``, which the caller sweeps (the same
HorizonSweep on ``-z``, same radius and sectors).  Unlike the sky-view factor
(method.html section 2), nothing is clamped at 0: a ridge crest, whose
horizons lie below the horizontal, is more than 90 degrees open; an open plane
of any slope is exactly 90 (its horizons ``atan(G cos(phi - a))`` average to
0); a pit's floor on its axis ``90 - atan(D/R)``.

Horizons come as the sweep gives them (method section 1): tangents
``H (Ns, rows, cols)``, ``-inf`` where nothing is known ahead, NaN at nodata.
``-inf`` means that no terrain lies ahead within the radius, which on the
sweep's grid happens only where the raster (or the tile's halo) ends: the
first sample along every direction is at most one cell away.  Such a
direction has no horizon, so by default (``unknown="exclude"``) it is left out
of the mean and the cell's openness is the mean over its known directions;
``unknown="horizontal"`` counts it as a flat continuation (beta = 0, 90
degrees), as the radiance does (``max(H, 0)``).  A cell that knows no
direction at all -- every cell of a raster one row or one column wide (no
sector runs exactly along it, and the sweep samples between rows), or one
walled in by nodata -- is 90 in both modes: the open plane the radiance sees
there (V finite), not nodata.
RVT (rvt-py 2.2.3's ``sky_view_factor(compute_opns=True)``) starts each
direction's maximum at a tangent of -1000 (beta = -89.94 degrees), so a
direction with no sample would count as nearly 90 + 90 degrees open; it never
happens there because the raster is first padded by its mirror image
(``np.pad(mode="reflect")``, one radius wide), which cells near the edge see as
terrain.  Neither convention is copied: near the raster edge the result here
is the mean of what is known, so it differs from RVT's in a band one radius
wide (compare away from the edges).

A run does not hold the ``(Ns, rows, cols)`` cube: :class:`OpennessSums` adds
each sector as the sweep produces it (a Numba kernel, loaded lazily as the
sweep's are), and :func:`negative_openness_tile` sweeps ``-z``.  Both give
what :func:`openness` gives from the stacked horizons (``unknown="exclude"``,
equal sectors).  :func:`openness` itself is pure NumPy.
"""
import numpy as np

from ..numba_runtime import KERNEL_LOCK, kernels
from ..geometry import EARTH_RADIUS
from ..horizon.horizons import HorizonSweep, sky_radiance
from .radiance import summed_box
from .sky_view import sector_weights

UNKNOWN_MODES = ("exclude", "horizontal")


def openness(H, unknown="exclude", weights=None):
    """Openness in degrees, ``(rows, cols)``, from horizon tangents ``H (Ns, rows, cols)``.

    ``mean_i (90 - degrees(atan H_i))`` over the sectors; NaN where any sector is
    NaN (nodata).  ``unknown``: what a ``-inf`` direction (nothing ahead) counts
    as, see the module docstring (a cell with no known direction is 90).
    ``weights``: per-sector weights for unequal
    sectors (``SectorTables.weights``; None: equal).
    """
    if unknown not in UNKNOWN_MODES:
        raise ValueError(f"unknown must be one of {UNKNOWN_MODES}, not {unknown!r}")
    H = np.asarray(H, dtype=np.float64)
    if H.ndim < 1 or H.shape[0] < 1:
        raise ValueError("H needs at least one sector along its first axis")
    w = sector_weights(H, weights)
    nodata = np.isnan(H).any(axis=0)
    known = np.isfinite(H) | (H == np.inf)        # +inf: a vertical wall, beta = 90
    with np.errstate(invalid="ignore"):
        beta = np.degrees(np.arctan(np.where(known, H, 0.0)))
    if unknown == "horizontal":
        out = 90.0 - (w * beta).sum(axis=0) / w.sum()
    else:
        n = (w * known).sum(axis=0)
        with np.errstate(invalid="ignore", divide="ignore"):
            out = 90.0 - (w * np.where(known, beta, 0.0)).sum(axis=0) / n
        out = np.where(n > 0, out, 90.0)
    return np.where(nodata, np.nan, out)


class OpennessSums:
    """Openness of one tile summed sector by sector (method §2.1).

    ``add(H, weight)`` for each sector's horizon tangents (the sweep's, ``(rows, cols)``)
    and its width (any unit; 1 for equal sectors, the widths of a sky's refined sectors
    otherwise); :meth:`degrees` is then :func:`openness` of the stacked sectors with
    ``unknown="exclude"`` and those widths as weights: the mean of ``90 - beta`` over each
    cell's known directions, NaN at nodata; where no direction is known, 90 at the cells
    of ``valid`` (the tile's finite heights; None: NaN there too, as nodata).
    Two tile-sized arrays, whatever the number of sectors; only the cells of ``box``
    (r0, r1, c0, c1: a tile's core; None: all) are summed, the others mean nothing.
    """

    def __init__(self, shape, valid=None, box=None):
        self.K = kernels("kernels.horizon_entry")
        self.angle = np.zeros(shape)     # sum of the known horizon angles, radians
        self.unknown = np.zeros(shape)   # directions with nothing known (edge, nodata)
        self.sectors = 0
        self.valid = None if valid is None else np.asarray(valid, dtype=bool)
        self.box = summed_box(shape, box)

    def add(self, H, weight=1.0):
        with KERNEL_LOCK:
            self.K.openness_from_tan(np.ascontiguousarray(H, dtype=np.float64), float(weight),
                                     (self.angle, self.unknown), self.box)
        self.sectors += weight

    def degrees(self):
        count = self.sectors - self.unknown
        known = count > 0
        mean = np.divide(self.angle, count, out=np.zeros_like(self.angle), where=known)
        none = np.nan if self.valid is None else np.where(self.valid, 90.0, np.nan)
        return np.where(known, 90.0 - np.degrees(mean), none)


def inverted_sweep(z, geometry, origin=(0, 0), shape=None, radius=0.0, curvature=False,
                   core=None):
    """The HorizonSweep of ``-z`` (method §2.1): its horizons are minus the lowest
    elevation angles of z.  The earth's curvature lowers far terrain of z, so it
    raises far terrain of ``-z``: the curvature term changes sign (method §5).  ``core``:
    the tile's core, as HorizonSweep's."""
    sweep = HorizonSweep(-np.asarray(z, dtype=np.float64), geometry, origin, shape, radius,
                         curvature=False, core=core)
    if curvature:
        sweep.inv_re = -1.0 / EARTH_RADIUS
    return sweep


def negative_openness_tile(z, geometry, n_sectors, sector_value=0, radius=0.0, curvature=False,
                           *, origin=(0, 0), shape=None, progress=None, core=None):
    """Negative openness (degrees) of one tile: the sectors of the sweep of ``-z``
    (:func:`inverted_sweep`), the same sectors, sector value and radius as the
    sweep of z, summed by :class:`OpennessSums`.  ``progress`` as in
    ``core.horizon.horizons.sky_radiance`` (called once per sector); ``core``: the tile's
    core (r0, r1, c0, c1), the only cells swept and summed (None: all)."""
    sweep = inverted_sweep(z, geometry, origin, shape, radius, curvature, core)
    sums = OpennessSums(sweep.z.shape, valid=sweep.valid, box=core)
    sky_radiance(sweep.z, geometry, n_sectors, sector_value, horizon_sink=lambda i, H: sums.add(H),
                 progress=progress, sweep=sweep, radiance=False, sky_view=False)
    return sums.degrees()
