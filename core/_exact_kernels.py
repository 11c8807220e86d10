"""Numba kernel of the exact per-cell ray march (method.html section 3).
Imported lazily through core._numba; the wrapper is core/exact_horizons.py.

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


@njit(cache=True, parallel=True)
def exact_horizon_tan(z, dx_rows, dy, rows, cols, phis, zmax, inv_2re, max_dist, grid_only, out):
    """out[i, a] = horizon tangent of cell (rows[i], cols[i]) at azimuth phis[a].

    The ray is straight in index space, in the direction of the start cell's
    metric spacing; distances use the spacing of the rows crossed (geographic
    rasters).  It runs square by square to the raster's edge or ``max_dist``
    metres, and stops once even the highest cell ``zmax`` could no longer raise
    the horizon (exact pruning).  Earth curvature drops terrain by t^2 / 2R
    (method §5; inv_2re = 1 / 2R, or 0).  -inf where nothing lies ahead, NaN
    at nodata cells (method §6).
    """
    n, m = z.shape
    ncell = rows.shape[0]
    naz = phis.shape[0]
    eps = 1e-9
    for i in prange(ncell * naz):
        ci = i // naz
        ai = i - ci * naz
        r = rows[ci]
        c = cols[ci]
        z0 = z[r, c]
        if math.isnan(z0):
            out[ci, ai] = np.nan
            continue
        vr = -math.cos(phis[ai]) / dy
        vc = math.sin(phis[ai]) / dx_rows[r]
        if abs(vr) < 1e-15:
            vr = 0.0
        if abs(vc) < 1e-15:
            vc = 0.0
        lam = 0.0
        t = 0.0
        best = -np.inf
        while True:
            fr = r + lam * vr
            fc = c + lam * vc
            # parameter to the next grid line of each axis
            if vr > 0.0:
                lr = (math.floor(fr + eps) + 1.0 - fr) / vr
            elif vr < 0.0:
                lr = (math.ceil(fr - eps) - 1.0 - fr) / vr
            else:
                lr = np.inf
            if vc > 0.0:
                lc = (math.floor(fc + eps) + 1.0 - fc) / vc
            elif vc < 0.0:
                lc = (math.ceil(fc - eps) - 1.0 - fc) / vc
            else:
                lc = np.inf
            dl = min(lr, lc)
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
            z00 = z[i0, j0]
            z01 = z[i0, min(j0 + 1, m - 1)]
            z10 = z[min(i0 + 1, n - 1), j0]
            z11 = z[min(i0 + 1, n - 1), min(j0 + 1, m - 1)]
            a0 = fr - i0
            b0 = fc - j0
            if math.isnan(z00) or math.isnan(z01) or math.isnan(z10) or math.isnan(z11):
                # a nodata corner: the crossing (and, off grid lines, 7 points
                # inside the square) with renormalised weights
                for k in range(8 if grid_only else 1, 9):
                    mu = mu_out * k / 8.0
                    zs = _bilinear(z, fr + mu * vr, fc + mu * vc)
                    if not math.isnan(zs):
                        tt = t + kappa * mu
                        g = (zs - z0) / tt - tt * inv_2re
                        if g > best:
                            best = g
            else:
                # z(a, b) = z00 + (z10 - z00) a + (z01 - z00) b + e a b,
                # a = a0 + vr mu, b = b0 + vc mu: a quadratic in mu
                e = z00 - z01 - z10 + z11
                ga = (z10 - z00) + e * b0
                gb = (z01 - z00) + e * a0
                gamma = z00 + (z10 - z00) * a0 + (z01 - z00) * b0 + e * a0 * b0 - z0
                beta = ga * vr + gb * vc
                alpha = e * vr * vc
                if inv_2re > 0.0:
                    # the curvature drop (t + kappa mu)^2 / 2R is quadratic too
                    alpha -= inv_2re * kappa * kappa
                    beta -= 2.0 * inv_2re * t * kappa
                    gamma -= inv_2re * t * t
                best = _segment_max(alpha, beta, gamma, t, kappa, mu_out, best, grid_only)
            t += kappa * mu_out
            lam += mu_out
            if last:
                break
        out[ci, ai] = best
