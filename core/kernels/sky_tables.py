"""The radiance of a non-uniform sky from its sector tables, one sector at a time (method.html §2).

The uniform sky keeps its closed form (``radiance.radiance_from_tan``); any other sky (CIE
overcast, cos^n spots, several at once, red-green-blue) reads its sector's tables
``(A, Bs, Bc)`` at the clamped horizon, on the grid uniform in ``u = t / (1 + t)`` of
``core.sky.sky_tables`` (so no arctangent is needed), and adds ``weight cos d (A - p Bs - q Bc)``
to every band's V.  ``sector_term`` of tests/sky_reference.py is the NumPy reference of this
arithmetic.
"""
import math

from numba import njit, prange

from .radiance import cos_slope, sums_sine


@njit(cache=True, nogil=True, parallel=True, error_model="numpy")
def radiance_from_tables(H, normals, sin_phi, cos_phi, weight, table, sky, box):
    """Add one sector of the tabulated sector sum (method §2) from its horizon tangents H.

    ``table``: the sector's ``(bands, n + 1, 3)`` tables (A, Bs, Bc) at ``u_k = k / n``;
    ``sky``: SkySums whose ``radiance`` is ``(bands, rows, cols)`` and ``sine`` gets
    sin(max(Theta, 0)) for the sky-view factor (unless it has no columns, as in
    ``radiance_from_tan``).  T = max(Theta, 0, tangent plane) as for the
    uniform sky; NaN cells (nodata) give NaN, which the caller masks.  Only the cells of
    box = (r0, r1, c0, c1) are summed (a tile's core).
    """
    n_bands = table.shape[0]
    n = table.shape[1] - 1
    p, q = normals
    radiance, sine = sky
    with_sine = sums_sine(sine)
    r0, r1, c0, c1 = box
    for r in prange(r0, r1):
        for c in range(c0, c1):
            h = H[r, c]
            h = h if h > 0.0 else 0.0  # also NaN / -inf: nothing above the horizontal
            pc = p[r, c]
            qc = q[r, c]
            g = pc * sin_phi + qc * cos_phi
            t = g if g > h else h
            # 1 - 1/(1 + t) rather than t/(1 + t): t = +inf gives the last node
            x = (1.0 - 1.0 / (1.0 + t)) * n
            k = min(int(x), n - 1)
            f = x - k
            cosd = cos_slope(pc, qc)
            for b in range(n_bands):
                a = table[b, k, 0] * (1.0 - f) + table[b, k + 1, 0] * f
                bs = table[b, k, 1] * (1.0 - f) + table[b, k + 1, 1] * f
                bc = table[b, k, 2] * (1.0 - f) + table[b, k + 1, 2] * f
                radiance[b, r, c] += weight * (cosd * (a - pc * bs - qc * bc))
            if with_sine:
                sine[r, c] += weight * (h / math.sqrt(1.0 + h * h))
