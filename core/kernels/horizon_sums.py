"""Sums over the sectors of a cell's horizons other than the radiance (method.html section 2):
the sky-view factor alone, for a run that asks for no V, and openness (method §2.1).

Each adds one sector's horizon tangents to tile-sized accumulators, so no sectors x
cells cube is held.
"""
import math

from numba import njit, prange

from .radiance import atan_pos


@njit(cache=True, nogil=True, parallel=True, error_model="numpy")
def sine_from_tan(H, weight, sine, box):
    """``sine += weight sin(max(Theta, 0))``: the sky-view factor's sum of
    ``radiance_from_tan`` (the same expression, so the same bits) without the
    radiance terms, which a run that writes no V does not need (method §2); over the
    cells of box = (r0, r1, c0, c1)."""
    r0, r1, c0, c1 = box
    for r in prange(r0, r1):
        h_row = H[r, c0:c1]   # indexed from 0: a loop LLVM vectorises
        s_row = sine[r, c0:c1]
        for c in range(c1 - c0):
            h = h_row[c]
            h = h if h > 0.0 else 0.0  # also NaN / -inf: nothing above the horizontal
            s_row[c] += weight * (h / math.sqrt(1.0 + h * h))


@njit(cache=True, nogil=True, parallel=True, error_model="numpy")
def openness_from_tan(H, weight, sums, box):
    """Add one sector, of relative width ``weight``, to the openness sums (method §2.1):
    ``sums.angle += weight Theta`` (radians, signed: below the horizontal is negative) where
    the sector's horizon is known, else ``sums.unknown += weight``: ``-inf`` (nothing ahead: the raster's edge) and NaN (nodata) are
    left out of the mean; over the cells of box = (r0, r1, c0, c1).  Counting the unknown
    rather than the known directions writes the second array only at the edges and at nodata
    (a third less memory traffic)."""
    r0, r1, c0, c1 = box
    angle, unknown = sums
    for r in prange(r0, r1):
        h_row = H[r, c0:c1]   # indexed from 0, as in sine_from_tan
        a_row = angle[r, c0:c1]
        u_row = unknown[r, c0:c1]
        for c in range(c1 - c0):
            h = h_row[c]
            if h > -math.inf:  # False for -inf and NaN
                a_row[c] += weight * (atan_pos(h) if h >= 0.0 else -atan_pos(-h))
            else:
                u_row[c] += weight


@njit(cache=True, nogil=True, parallel=True, error_model="numpy")
def cosine_from_tan(H, weight, cos2, box):
    """``cos2 += weight cos^2(max(Theta, 0))`` = ``weight / (1 + max(tan Theta, 0)^2)``: the
    cosine-weighted sky-view factor's sum (method §2.2), over the cells of box = (r0, r1, c0,
    c1).  ``-inf`` (nothing ahead) counts as a level horizon (1), ``+inf`` (a vertical wall)
    as 0, NaN (nodata) makes the cell NaN."""
    r0, r1, c0, c1 = box
    for r in prange(r0, r1):
        h_row = H[r, c0:c1]   # indexed from 0, as in sine_from_tan
        s_row = cos2[r, c0:c1]
        for c in range(c1 - c0):
            h = h_row[c]
            if h != h:
                s_row[c] = math.nan
                continue
            h = h if h > 0.0 else 0.0
            s_row[c] += weight / (1.0 + h * h)
