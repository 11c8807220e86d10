"""The sky-view factors of a cell from its sector horizons (method.html section 2.2).

Three quantities go by the name "sky-view factor"; all come from the same horizons
Theta(phi) (elevation angles, radians, clockwise azimuth phi from north):

* the visible-sky fraction, the share of the hemisphere's solid angle above the horizon
  (RVT's and GRASS's SVF, SkyShade's ``SKY_VIEW``)::

      F = 1 - (1/2pi) int sin(max(Theta, 0)) dphi

* the cosine-weighted sky-view factor of a *horizontal* surface, the share of the diffuse
  light of a uniform sky that a level receiver gets (the radiative view factor of urban
  climatology: UMEP, SOLWEIG, Oke's canyon formula), ``SKY_VIEW_COSINE``::

      Psi = (1/pi) int int_visible cos(zenith) dOmega = (1/2pi) int cos^2(max(Theta, 0)) dphi

  (the inner integral over the zenith angle, from 0 to pi/2 - Theta, of cos z sin z dz is
  cos^2(Theta) / 2);

* V, the same integral over the cell's *tilted* surface (its Horn normal): the horizon
  technique's output (method §2).  Where the surface is level V equals Psi.

Quadrature.  The sweep gives one horizon per sector (its centre ray, or the mean or maximum
of 4 sub-rays, method §2); taking it as the horizon over the whole sector, the integral over
sector i of width w_i is exact: ``(w_i / 2pi) cos^2(max(Theta_i, 0))``.  So::

    Psi = sum_i (w_i / 2pi) / (1 + max(H_i, 0)^2),    H_i = tan(Theta_i)

with ``w_i / 2pi = 1/Ns`` for equal sectors; -inf (nothing ahead, the raster's edge) is a
level horizon, +inf (a vertical wall) gives 0, NaN (nodata) gives NaN.

:class:`CosineSkyViewSums` adds each sector as the sweep produces it (two tile-sized arrays
whatever the number of sectors; a Numba kernel, loaded lazily); :func:`cosine_sky_view` and
:func:`visible_sky_fraction` are the same formulas in NumPy on stacked horizons.
"""
import numpy as np

from ..numba_runtime import KERNEL_LOCK, kernels
from .radiance import summed_box


def sector_weights(H, weights):
    """The sectors' weights (None: equal), checked (one positive number per sector of the
    stacked horizons H), shaped to broadcast over H's cells; not normalised."""
    if weights is None:
        w = np.ones(H.shape[0])
    else:
        w = np.asarray(weights, dtype=np.float64)
        if w.shape != (H.shape[0],) or not np.all(w > 0):
            raise ValueError(f"weights must be {H.shape[0]} positive numbers, one per sector")
    return w.reshape((-1,) + (1,) * (H.ndim - 1))


def _weights(H, weights):
    w = sector_weights(H, weights)
    return w / w.sum()


def _positive(H):
    H = np.asarray(H, dtype=np.float64)
    if H.ndim < 1 or H.shape[0] < 1:
        raise ValueError("H needs at least one sector along its first axis")
    with np.errstate(invalid="ignore"):
        return H, np.where(H > 0, H, 0.0)   # -inf and NaN: 0 here, NaN restored by the caller


def cosine_sky_view(H, weights=None):
    """Psi = sum_i w_i cos^2(max(Theta_i, 0)) from tangents ``H (Ns, ...)``; ``weights``: the
    sectors' widths (any unit; None: equal).  NaN where any sector is NaN."""
    H, t = _positive(H)
    w = _weights(H, weights)
    with np.errstate(invalid="ignore", over="ignore"):
        out = (w / (1.0 + t * t)).sum(axis=0)
    return np.where(np.isnan(H).any(axis=0), np.nan, out)


def visible_sky_fraction(H, weights=None):
    """F = 1 - sum_i w_i sin(max(Theta_i, 0)) from tangents ``H (Ns, ...)`` (SKY_VIEW's
    quantity; +inf gives sin = 1)."""
    H, t = _positive(H)
    w = _weights(H, weights)
    with np.errstate(invalid="ignore", over="ignore"):
        s = np.where(np.isinf(t), 1.0, t / np.sqrt(1.0 + t * t))
    out = 1.0 - (w * s).sum(axis=0)
    return np.where(np.isnan(H).any(axis=0), np.nan, out)


class CosineSkyViewSums:
    """The cosine-weighted sky-view factor of one tile, summed sector by sector.

    ``add(H, weight)`` for each sector's horizon tangents ``(rows, cols)`` (the sweep's) and
    its width (any unit: 1 for equal sectors, a sky's refined sector widths otherwise);
    :meth:`value` is then :func:`cosine_sky_view` of the stacked sectors with those widths.
    Only the cells of ``box`` (r0, r1, c0, c1: a tile's core; None: all) are summed, the
    others mean nothing.
    """

    def __init__(self, shape, box=None):
        self.K = kernels("kernels.horizon_entry")
        self.cos2 = np.zeros(shape)
        self.total = 0.0
        self.box = summed_box(shape, box)

    def add(self, H, weight=1.0):
        with KERNEL_LOCK:
            self.K.cosine_from_tan(np.ascontiguousarray(H, dtype=np.float64), float(weight),
                                   self.cos2, self.box)
        self.total += float(weight)

    def value(self):
        """Psi per cell (NaN at nodata); the sums are handed over."""
        if self.total <= 0:
            raise ValueError("no sector was added")
        out, self.cos2 = self.cos2, np.zeros(self.cos2.shape)
        out /= self.total
        return out
