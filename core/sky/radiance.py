"""Albedo and interreflection, and the records of the sector sum and the cells it covers
(method.html section 2, paper section 2)."""
from collections import namedtuple

import numpy as np


def apply_albedo(V, albedo=1.0, interreflection=False):
    """L_out / L for sky radiance V.

    Direct primary illumination (paper eq. 1): ``rho V``.  With Stewart &
    Langer's (1997) interreflection, terrain seen from a cell is as bright as
    the cell itself, which closes to ``rho V / (1 - rho (1 - V))``.
    ``albedo`` is a constant or an array of V's shape, in [0, 1].
    """
    rho = np.asarray(albedo, dtype=np.float64)
    if not interreflection:
        return rho * V
    with np.errstate(divide="ignore", invalid="ignore"):
        denom = 1.0 - rho * (1.0 - V)
        out = np.where(denom > 0, rho * V / np.where(denom > 0, denom, 1.0), 1.0)
    # nodata stays nodata: NaN V (the DEM's) or NaN rho (ALBEDO_RASTER's) is not "denom <= 0"
    return np.where(np.isnan(denom), np.nan, out)


# The Horn normal of every cell as the radiance kernels take it (method §1): p = dz/deast,
# q = dz/dnorth; the kernels make cos(delta) = 1 / sqrt(1 + p^2 + q^2) from them (no raster).
Normals = namedtuple("Normals", ["p", "q"])

# The accumulators of the sector sum (method §2): the weighted sector terms
# (radiance V) and the weighted sin(max(horizon, 0)) (for the sky-view factor).
SkySums = namedtuple("SkySums", ["radiance", "sine"])


def summed_box(shape, core=None):
    """(r0, r1, c0, c1) of the cells that a tile's sector sums cover: its ``core``, or every
    cell of an array of ``shape`` (core None)."""
    return (0, shape[0], 0, shape[1]) if core is None else tuple(int(b) for b in core)
