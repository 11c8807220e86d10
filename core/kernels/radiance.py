"""The radiance of the visible sky, one sector at a time (method.html section 2)."""
import math

from numba import njit, prange

HALF_PI = 0.5 * math.pi

# atan(y)/y as a polynomial in y^2 on |y| <= tan(pi/8): a Chebyshev fit of
# ours, max error 3.21e-13 after range reduction; libm's atan is a third of the
# per-cell cost of the sweep.
ATAN_COEFFICIENTS = (0.9999999999997082, -0.33333333293032497, 0.1999999429871496,
                     -0.14285425581104005, 0.11104060478706608, -0.08997441024614795,
                     0.06994075356197298, -0.0379753692697251)
_A0, _A1, _A2, _A3, _A4, _A5, _A6, _A7 = ATAN_COEFFICIENTS
_TAN_PI_8 = 0.41421356237309503
# The fit's largest error over x >= 0 (radians), after range reduction.
ATAN_MAX_ERROR = 3.21e-13


@njit(cache=True, nogil=True, inline="always", error_model="numpy")
def atan_pos(x):
    """atan(x) for x >= 0 to ATAN_MAX_ERROR, branch-free (selects) so that loops vectorise."""
    big = x > 1.0
    y = min(x, 1.0 / x)
    red = y > _TAN_PI_8
    y = (y - 1.0) / (y + 1.0) if red else y
    u = y * y
    a = y * (_A0 + u * (_A1 + u * (_A2 + u * (_A3 + u * (_A4 + u * (_A5 + u * (_A6 + u * _A7)))))))
    a = a + 0.25 * math.pi if red else a
    return HALF_PI - a if big else a


@njit(cache=True, nogil=True, inline="always", error_model="numpy")
def cos_slope(p, q):
    """cos(delta) of the Horn normal (-p, -q, 1) (method §1), made where it is used: no
    tile-sized raster of it is held."""
    return 1.0 / math.sqrt(1.0 + p * p + q * q)


@njit(cache=True, nogil=True, inline="always")
def sums_sine(sine):
    """Whether a radiance kernel adds the sky-view factor's sine to ``sine``: an array of
    no columns asks for none (core.horizon.horizons.HorizonSweep.start_sums), which saves
    its 8 bytes a cell, and a square root a cell and direction, where no sky-view factor is
    written (method §2)."""
    return sine.shape[1] > 0


@njit(cache=True, nogil=True, parallel=True, error_model="numpy")
def radiance_from_tan(H, normals, sin_phi, cos_phi, weight, sky, box):
    """Add one sector of the sector sum (method §2) from its horizon tangents H.

    cos(d) cos^2 T + sin(d)cos(eps) (pi/2 - T - sin T cos T), with
    T = max(Theta, 0, tangent plane), written with tan T only (one atan);
    ``sky.sine`` gets sin(max(Theta, 0)) for the sky-view factor, unless it has no columns
    (:func:`sums_sine`: a run that writes no sky-view factor).
    ``normals``: (p, q) of the Horn normal (cos d from them, :func:`cos_slope`); NaN cells
    (nodata) give NaN, which the caller masks.  Only the cells of box = (r0, r1, c0, c1) are
    summed (a tile's core).
    """
    # a parallel loop's body takes arrays and scalars only
    p, q = normals
    radiance, sine = sky
    with_sine = sums_sine(sine)
    r0, r1, c0, c1 = box
    for r in prange(r0, r1):
        # the box's part of each row, indexed from 0: a loop LLVM vectorises
        h_row = H[r, c0:c1]
        p_row = p[r, c0:c1]
        q_row = q[r, c0:c1]
        v_row = radiance[r, c0:c1]
        s_row = sine[r, c0:c1]   # empty without the sine sum
        for c in range(c1 - c0):
            h = h_row[c]
            h = h if h > 0.0 else 0.0  # also NaN / -inf: nothing above the horizontal
            pc = p_row[c]
            qc = q_row[c]
            cosd = cos_slope(pc, qc)
            g = pc * sin_phi + qc * cos_phi
            t = g if g > h else h
            c2 = 1.0 / (1.0 + t * t)
            v_row[c] += weight * (cosd * c2 - g * cosd * (HALF_PI - atan_pos(t) - t * c2))
            if with_sine:
                s_row[c] += weight * (h / math.sqrt(1.0 + h * h))
