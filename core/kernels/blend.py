"""The blend between lines: a cell's far field from the two lines beside it
(method.html section 4.5)."""
import math

import numpy as np
from numba import njit

from ..tolerances import ON_GRID_LINE
from .indexing import at


@njit(cache=True, nogil=True, inline="always")
def between_lines(h0, h1, w):
    """Horizon tangent of a cell a fraction w of the way from line k to line k+1.

    An edge parallel to the sweep at lateral distance L has tan = H sin(a) / L,
    linear in 1/tan: the harmonic mean is exact there (canyons, streets), the
    linear mean off by up to 2.4e-3 in V.  Where the lines see different
    things (one past the end of a wall) the harmonic mean collapses to the
    smaller value.  The half-and-half blend of the two, the harmonic mean taken
    over the positive parts only, is continuous and non-decreasing in both
    tangents (raising terrain never lowers a horizon).  A line that is not
    there (NaN: outside the tile) defers to the other; one that sees nothing
    in the far field (-inf: it leaves the tile first) gives -inf, the limit
    of the blend, so that cutting terrain away never raises a horizon.
    """
    if math.isnan(h0):
        return h1
    if math.isnan(h1) or w < ON_GRID_LINE:
        return h0
    if h0 == -np.inf or h1 == -np.inf:
        return -np.inf
    lin = h0 + w * (h1 - h0)
    harm = (1.0 - w) * min(h0, 0.0) + w * min(h1, 0.0)
    if h0 > 0.0 and h1 > 0.0:
        harm += h0 * h1 / ((1.0 - w) * h1 + w * h0)
    return 0.5 * (lin + harm)


@njit(cache=True, nogil=True, inline="always")
def put_cell(H, r, c, h0, h1, z, w):
    """The far field of the cell (r, c) a fraction w of the way from the line
    with tangent h0 to the next one (h1): :func:`between_lines`, -inf where
    neither line knows anything, NaN at nodata (z NaN: the cell's height or
    its query height).  No cell where r < 0."""
    if r < 0:
        return
    if math.isnan(z):
        H[at(r), at(c)] = np.nan
        return
    h = between_lines(h0, h1, w)
    H[at(r), at(c)] = -np.inf if math.isnan(h) else h
