"""Numba kernel of the exact per-cell ray march (method.html section 3).
Imported lazily through core.numba_runtime; the wrapper is core/horizon/exact_horizons.py.

Along a straight ray from a cell centre the bilinear surface through the cell
centres is, inside each grid square, a quadratic in the ray parameter, so the
steepest line of sight to each square is found analytically (end points and
stationary points): the limit of a march whose step goes to 0.  With
``grid_only`` only the end points count: the points where the ray crosses a
grid line, joined by straight segments, which is the grid-line surface that
the sweep models (method §3); a linear-fractional slope is monotone between
two crossings, so the maximum over the crossings is exact for that surface.
"""
import math

import numpy as np
from numba import njit, prange


@njit(cache=True, nogil=True)
def _bilinear(z, fr, fc):
    """Bilinear height at fractional (row, col), unknown (NaN) corners dropped and
    the weights renormalised: on a grid line this is method §3's rule (an unknown
    end takes the other's height); NaN when no corner with weight is known."""
    n, m = z.shape
    r0 = min(max(int(math.floor(fr)), 0), max(n - 2, 0))
    c0 = min(max(int(math.floor(fc)), 0), max(m - 2, 0))
    a = fr - r0
    b = fc - c0
    acc = 0.0
    wsum = 0.0
    for dr in range(2):
        wr = a if dr == 1 else 1.0 - a
        if wr == 0.0:
            continue
        for dc in range(2):
            wc = b if dc == 1 else 1.0 - b
            w = wr * wc
            if w == 0.0:
                continue
            v = z[min(r0 + dr, n - 1), min(c0 + dc, m - 1)]
            if not math.isnan(v):
                acc += w * v
                wsum += w
    if wsum <= 0.0:
        return np.nan
    return acc / wsum


@njit(cache=True, nogil=True)
def _dx_at(dx_rows, fr):
    """East-west spacing at a fractional row (linear between row centres)."""
    n = dx_rows.shape[0]
    if n == 1:
        return dx_rows[0]
    r0 = min(max(int(math.floor(fr)), 0), n - 2)
    return dx_rows[r0] + (fr - r0) * (dx_rows[r0 + 1] - dx_rows[r0])


@njit(cache=True, nogil=True)
def _segment_max(alpha, beta, gamma, t_in, kappa, mu_out, best, grid_only):
    """max(best, max over mu in [0, mu_out] of (alpha mu^2 + beta mu + gamma) / (t_in + kappa mu)),
    gamma relative to the viewer's height; with ``grid_only`` the far end alone
    (the start is the previous segment's end, already counted)."""
    g = ((alpha * mu_out + beta) * mu_out + gamma) / (t_in + kappa * mu_out)
    if g > best:
        best = g
    if grid_only:
        return best
    # at the ray's own start (t_in = 0) the limit is the directional derivative
    g = gamma / t_in if t_in > 0.0 else beta / kappa
    if g > best:
        best = g
    # stationary points: alpha kappa mu^2 + 2 alpha t_in mu + (beta t_in - kappa gamma) = 0
    qa = alpha * kappa
    qb = 2.0 * alpha * t_in
    qc = beta * t_in - kappa * gamma
    if qa != 0.0:
        disc = qb * qb - 4.0 * qa * qc
        if disc >= 0.0:
            sq = math.sqrt(disc)
            for mu in ((-qb + sq) / (2.0 * qa), (-qb - sq) / (2.0 * qa)):
                if mu > 0.0 and mu < mu_out:
                    g = ((alpha * mu + beta) * mu + gamma) / (t_in + kappa * mu)
                    if g > best:
                        best = g
    return best


@njit(cache=True, nogil=True, inline="always")
def _direction(phi, dy, dx):
    """Index steps per unit ray parameter at azimuth ``phi`` (method §1: clockwise
    from north, rows down), from the start cell's spacing; a near-zero step is 0
    so that an axis-parallel ray never crosses that axis's grid lines."""
    vr = -math.cos(phi) / dy
    vc = math.sin(phi) / dx
    if abs(vr) < 1e-15:
        vr = 0.0
    if abs(vc) < 1e-15:
        vc = 0.0
    return vr, vc


@njit(cache=True, nogil=True, inline="always")
def _to_next_line(f, v):
    """Ray parameter from index position ``f`` to the next grid line ahead on
    that axis at step ``v`` per unit parameter (inf when ``v`` is 0)."""
    eps = 1e-9
    if v > 0.0:
        return (math.floor(f + eps) + 1.0 - f) / v
    if v < 0.0:
        return (math.ceil(f - eps) - 1.0 - f) / v
    return np.inf


@njit(cache=True, nogil=True, inline="always")
def _sampled_max(z, ray, seg, z0, march, best):
    """max(best, tangents to the segment's points) in a square with a nodata
    corner: the crossing (and, off grid lines, 7 points inside the square) with
    renormalised weights (method §3, §6).  ``ray`` = (fr, fc, vr, vc): the
    segment's start and steps; ``seg`` = (t, kappa, mu_out): its start distance,
    metres per unit parameter and length in parameter."""
    fr, fc, vr, vc = ray
    t, kappa, mu_out = seg
    for k in range(8 if march.grid_only else 1, 9):
        mu = mu_out * k / 8.0
        zs = _bilinear(z, fr + mu * vr, fc + mu * vc)
        if not math.isnan(zs):
            tt = t + kappa * mu
            g = (zs - z0) / tt - tt * march.inv_2re
            if g > best:
                best = g
    return best


@njit(cache=True, nogil=True, inline="always")
def _square_max(z, i0, j0, ray, seg, z0, march, best):
    """max(best, the highest tangent to the segment in square (i0, j0)); ``ray``
    and ``seg`` as in :func:`_sampled_max`.  With four known corners the bilinear
    surface along the segment, less the curvature drop (method §5), is a
    quadratic in the parameter, maximised by :func:`_segment_max`."""
    n, m = z.shape
    z00 = z[i0, j0]
    z01 = z[i0, min(j0 + 1, m - 1)]
    z10 = z[min(i0 + 1, n - 1), j0]
    z11 = z[min(i0 + 1, n - 1), min(j0 + 1, m - 1)]
    if math.isnan(z00) or math.isnan(z01) or math.isnan(z10) or math.isnan(z11):
        return _sampled_max(z, ray, seg, z0, march, best)
    fr, fc, vr, vc = ray
    t, kappa, mu_out = seg
    a0 = fr - i0
    b0 = fc - j0
    # z(a, b) = z00 + (z10 - z00) a + (z01 - z00) b + e a b,
    # a = a0 + vr mu, b = b0 + vc mu: a quadratic in mu
    e = z00 - z01 - z10 + z11
    ga = (z10 - z00) + e * b0
    gb = (z01 - z00) + e * a0
    gamma = z00 + (z10 - z00) * a0 + (z01 - z00) * b0 + e * a0 * b0 - z0
    beta = ga * vr + gb * vc
    alpha = e * vr * vc
    inv_2re = march.inv_2re
    if inv_2re > 0.0:
        # the curvature drop (t + kappa mu)^2 / 2R is quadratic too
        alpha -= inv_2re * kappa * kappa
        beta -= 2.0 * inv_2re * t * kappa
        gamma -= inv_2re * t * t
    return _segment_max(alpha, beta, gamma, t, kappa, mu_out, best, march.grid_only)


@njit(cache=True, nogil=True, inline="always")
def _march(z, dx_rows, dy, zmax, r, c, phi, march):
    """Horizon tangent of cell (r, c) at azimuth ``phi``: the ray run square by
    square (method §3) to the raster's edge or ``march.max_dist`` metres, stopped
    once even the highest height ``zmax`` could no longer raise the horizon."""
    return _march_far(z, dx_rows, dy, zmax, r, c, phi, march)[0]


@njit(cache=True, nogil=True, inline="always")
def _march_far(z, dx_rows, dy, zmax, r, c, phi, march):
    """(horizon tangent, distance in metres to the point that sets it) of :func:`_march`.
    With ``grid_only`` every raise of the horizon is at a segment's far end (a grid-line
    crossing), so the distance is exact there; over the whole bilinear surface it is that
    of the far end of the grid square holding the maximum.  NaN distance where the tangent
    is -inf (nothing ahead) or NaN (nodata)."""
    n, m = z.shape
    z0 = z[r, c]
    if math.isnan(z0):
        return np.nan, np.nan
    vr, vc = _direction(phi, dy, dx_rows[r])
    max_dist = march.max_dist
    lam = 0.0
    t = 0.0
    best = -np.inf
    where = np.nan
    while True:
        fr = r + lam * vr
        fc = c + lam * vc
        dl = min(_to_next_line(fr, vr), _to_next_line(fc, vc))
        # the square holding the segment is the one holding its midpoint
        mr = fr + 0.5 * dl * vr
        mc = fc + 0.5 * dl * vc
        if mr < 0.0 or mr > n - 1 or mc < 0.0 or mc > m - 1:
            break
        i0 = 0 if n == 1 else min(int(math.floor(mr)), n - 2)
        j0 = 0 if m == 1 else min(int(math.floor(mc)), m - 2)
        kappa = math.hypot(vc * _dx_at(dx_rows, mr), vr * dy)  # metres per unit parameter
        if t > 0.0 and (zmax - z0) / t <= best:
            break
        mu_out = dl
        last = False
        if max_dist > 0.0 and t + kappa * mu_out >= max_dist:
            mu_out = (max_dist - t) / kappa
            last = True
        raised = _square_max(z, i0, j0, (fr, fc, vr, vc), (t, kappa, mu_out), z0, march, best)
        if raised > best:
            best = raised
            where = t + kappa * mu_out
        t += kappa * mu_out
        lam += mu_out
        if last:
            break
    return best, where


@njit(cache=True, nogil=True, parallel=True)
def exact_horizon_tan(surface, rays, march, out):
    """out[i, a] = horizon tangent of cell (rays.rows[i], rays.cols[i]) at azimuth rays.phis[a].

    ``surface``, ``rays`` and ``march`` are the records of core/horizon/exact_horizons.py.
    The ray is straight in index space, in the direction of the start cell's
    metric spacing; distances use the spacing of the rows crossed (geographic
    rasters).  It runs square by square to the raster's edge or ``max_dist``
    metres, and stops once even the highest cell ``zmax`` could no longer raise
    the horizon (exact pruning).  Earth curvature drops terrain by t^2 / 2R
    (method §5; inv_2re = 1 / 2R, or 0).  -inf where nothing lies ahead, NaN
    at nodata cells (method §6).
    """
    # the records taken apart once: a member read inside the loop costs a reference count
    z, dx_rows, dy, zmax = surface
    rows, cols, phis = rays
    naz = phis.shape[0]
    for i in prange(rows.shape[0] * naz):
        ci = i // naz
        ai = i - ci * naz
        out[ci, ai] = _march(z, dx_rows, dy, zmax, rows[ci], cols[ci], phis[ai], march)


@njit(cache=True, nogil=True, parallel=True)
def exact_horizon_tan_distance(surface, rays, march, out, distance):
    """:func:`exact_horizon_tan` and, in ``distance[i, a]``, the metres along the ray to the
    point that sets each horizon (:func:`_march_far`)."""
    z, dx_rows, dy, zmax = surface
    rows, cols, phis = rays
    naz = phis.shape[0]
    for i in prange(rows.shape[0] * naz):
        ci = i // naz
        ai = i - ci * naz
        tan, where = _march_far(z, dx_rows, dy, zmax, rows[ci], cols[ci], phis[ai], march)
        out[ci, ai] = tan
        distance[ci, ai] = where
