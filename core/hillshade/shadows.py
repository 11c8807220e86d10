"""Cast shadows from horizons (method.html section 8), and the paper's point-shadow combination.

A point source at azimuth phi and inclination theta lights a cell when it
stands above the cell's horizon along phi: ``vis = tan(theta) > tan(Theta(phi))``.
One horizon sweep (:meth:`core.horizon.horizons.HorizonSweep.horizon_tan`) therefore
gives the shadow masks of every source at that azimuth: all rings of the
multi-hillshade sky share the same ``2m`` azimuths, so ``2m`` sweeps give all
``(m - 1)^2 - 1`` masks.

A ring above the highest horizon of its azimuth can shadow nothing, so its
mask is skipped (:func:`ring_lit_masks`).  The steepest facet of the DEM is
no such bound: the sweeps bridge nodata gaps (a cliff behind a one-cell gap
has flat facets and a horizon of 50), and each cell looks along lines beside
it from its own height, which can see over a facet.

Pure NumPy; the sweeps themselves run in the core's Numba kernels.
"""
import math

import numpy as np

from ..horizon.horizons import HorizonSweep


def shadow_radius(relief, inclination):
    """Distance (m) beyond which no terrain can shadow a source at ``inclination``.

    Terrain rising at most ``relief`` metres above a cell subtends less than
    ``inclination`` beyond ``relief / tan(inclination)``; earth curvature only
    lowers it further.  Exact, unlike the tolerance radius of method §5.
    0 when nothing rises (flat raster).
    """
    if not relief > 0:
        return 0.0
    if inclination <= 0:
        return math.inf
    return relief / math.tan(inclination)


def lit_mask(horizon_tan, inclination):
    """Where a source at ``inclination`` (radians) stands above the horizon: True = lit.

    ``horizon_tan`` is a horizon-tangent raster for the source's azimuth
    (-inf where nothing is ahead: lit; NaN at nodata: False).
    """
    return np.tan(inclination) > horizon_tan


def ring_lit_masks(horizon_tan, inclinations):
    """Lit masks of every ring at one azimuth from one horizon raster.

    Returns a list with, per inclination, a bool array (True = lit), or None
    where the ring stands above every horizon of the raster (nothing to mask).
    """
    finite = horizon_tan[np.isfinite(horizon_tan)]
    top = float(finite.max()) if finite.size else -math.inf
    return [lit_mask(horizon_tan, th) if math.tan(th) <= top else None for th in inclinations]


def point_lit_mask(z, geometry, azimuth, altitude, origin=(0, 0), shape=None, radius=0.0,
                   curvature=False, *, sweep=None, far_field=None):
    """Cast-shadow mask of one point source over one tile: True = lit, False = in shadow.

    ``azimuth`` and ``altitude`` in radians (clockwise from north, up from the
    horizontal).  ``z``, ``geometry``, ``origin``, ``shape``, ``radius`` and
    ``curvature`` (and ``far_field``) as for :class:`core.horizon.horizons.HorizonSweep`;
    pass ``sweep`` to reuse one already built for the tile.  The radius must reach
    :func:`shadow_radius` (or be 0 = unlimited) for the mask to be exact.
    Nodata cells come out False (use the tile's own nodata for the output).
    """
    if sweep is None:
        sweep = HorizonSweep(z, geometry, origin, shape, radius, curvature, far_field=far_field)
    return lit_mask(sweep.horizon_tan(azimuth), altitude)


#: The paper's weights for Figures 7(b,d) and 8(b,d): four (rendering) to one (shadowed).
PAPER_SHADOW_WEIGHT = 0.2


def apply_point_shadow(base, lit, weight=PAPER_SHADOW_WEIGHT):
    """Combine a rendering with a point source's cast shadows, as the paper's Figures 7 and 8.

    ``out = ((1 - weight) * base + weight * base * lit) = base * (1 - weight * (1 - lit))``

    Kennelly & Stewart combine "renderings from diffuse illumination and point
    shadowing using weights of four and one respectively" (Figure 7(b)), and
    the point hillshade "and point shadowing in the same ratio" (Figure 7(d)),
    of which they say: "In those areas [the shadows], the values are reduced by
    20%. ... Areas outside of the shadows are unaffected".  The shadowed
    rendering is therefore the base rendering with its cast shadows set to 0
    (``base * lit``, as a GIS hillshade with shadows modelled gives): weights
    4 : 1 (``weight = 1/5``) leave lit cells unchanged and darken shadowed
    cells by 20 %, both as quoted.  ``weight = 0`` is the base itself,
    ``weight = 1`` shadows black.

    ``base``: float array (V or a hillshade, NaN = nodata); ``lit``: bool
    array of the same shape (True = lit); ``weight`` in [0, 1].  NaN stays NaN.
    """
    if not 0.0 <= weight <= 1.0:
        raise ValueError(f"shadow weight must be within 0..1, not {weight}")
    base = np.asarray(base, dtype=np.float64)
    if weight == 0.0:
        return base.copy()
    factor = np.where(np.asarray(lit, dtype=bool), 1.0, 1.0 - weight)
    return base * factor
