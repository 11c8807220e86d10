"""Independent reference implementations for the SkyShade tests.

Nothing here imports ``skyshade.core``: the point is to check the core against
code written separately from the same specification (help/method.html).  The
plugin has its own exact march too (core/horizon/exact_horizons.py, the settings
report's truth); this one stays separate so that no test takes the core's code
as its truth, and tests/test_exact_horizons.py checks that the two agree.

* :func:`horn_gradient` -- Horn's 3x3 p = dz/deast, q = dz/dnorth, unknown
  neighbours (NaN or beyond the raster) take the centre height (method.html §1).
* :func:`radiance_from_horizons` / :func:`svf_from_horizons` -- method.html
  §2 (horizon technique) from per-azimuth horizon tangents.
* :func:`dense_horizons` -- the accuracy reference: for chosen cells and
  many azimuths (default 720 sector centres), the horizon of the *bilinear*
  surface through the cell centres along a straight ray out to the raster
  edge (the hull of the cell centres: beyond it there is "no terrain").  By
  default the maximum is exact: along a ray the bilinear surface is a
  quadratic in each grid square, so the largest slope in each square is found
  analytically (end points and stationary points) -- the limit of a march
  with steps -> 0.  ``grid_lines_only=True``: the exact maximum over the
  points where the ray crosses grid lines, straight between them (the
  surface method.html §3 adopts; what test_reference_accuracy asserts
  against).  ``step_cells=0.25`` gives a plain fine-step march instead (it
  misses vertical-wall corners by up to a quarter cell, 5e-3 in V on a
  canyon).  Exact pruning: a ray stops once even the raster's highest
  cell could not raise its horizon any more.  On geographic rasters the ray
  is straight in index space with the direction of the start cell's metric
  spacing, and distances use the metric spacing of the rows crossed.
* :func:`saga_horizons` -- a "SAGA-style" march for comparison: one whole
  cell along the major axis per step, nearest-cell heights, to the raster
  edge or a finite radius (SAGA's ``CView_Shed::Get_Angle_Sectoral``).

Horizon tangents are ``-inf`` where nothing is ahead, NaN at nodata cells.
The kernels are cached by Numba (``cache=True``) under the module name
``reference``: import this file with tests/ on sys.path, as the tests do.
"""
import math

import numpy as np
from numba import njit, prange

EARTH_RADIUS = 6371008.8  # metres, IUGG mean (same constant as method.html §1)
HALF_PI = 0.5 * math.pi


# ---------------------------------------------------------------------------
# helpers
# ---------------------------------------------------------------------------
def sector_centres(n):
    """phi_i = (i + 1/2) 2 pi / n, radians clockwise from north."""
    return (np.arange(n) + 0.5) * (2.0 * math.pi / n)


def as_dx_rows(geometry_or_dx, nrows):
    """East-west spacing per row from a GridGeometry-like object or a number."""
    dx = getattr(geometry_or_dx, "dx_rows", geometry_or_dx)
    dx = np.asarray(dx, dtype=np.float64)
    if dx.ndim == 0:
        dx = np.full(nrows, float(dx))
    if dx.shape != (nrows,):
        raise ValueError("dx_rows must have one entry per row")
    return np.ascontiguousarray(dx)


def horn_gradient(z, dx_rows, dy):
    """Horn's 3x3 gradient; p = dz/deast, q = dz/dnorth (row 0 north).

    Unknown neighbours (NaN or outside the array) take the centre height;
    NaN cells give NaN.
    """
    z = np.asarray(z, dtype=np.float64)
    n, m = z.shape
    dx_rows = as_dx_rows(dx_rows, n)
    zp = np.full((n + 2, m + 2), np.nan)
    zp[1:-1, 1:-1] = z

    def nb(dr, dc):
        a = zp[1 + dr:1 + dr + n, 1 + dc:1 + dc + m]
        return np.where(np.isnan(a), z, a)

    z1, z2, z3 = nb(-1, -1), nb(-1, 0), nb(-1, 1)
    z4, z6 = nb(0, -1), nb(0, 1)
    z7, z8, z9 = nb(1, -1), nb(1, 0), nb(1, 1)
    p = ((z3 + 2 * z6 + z9) - (z1 + 2 * z4 + z7)) / (8.0 * dx_rows[:, None])
    q = ((z1 + 2 * z2 + z3) - (z7 + 2 * z8 + z9)) / (8.0 * float(dy))
    return p, q


def radiance_from_horizons(tan_h, p, q, phis):
    """V per method.html §2 from horizon tangents ``tan_h[..., n_az]``.

    ``p``, ``q`` broadcast against ``tan_h[..., 0]``; the azimuths ``phis``
    are taken as equal-weight quadrature nodes (mean over the last axis).
    T = max(Theta, 0, atan(p sin phi + q cos phi)); NaN/-inf horizons count as
    "nothing above the horizontal".
    """
    tan_h = np.asarray(tan_h, dtype=np.float64)
    p = np.asarray(p, dtype=np.float64)[..., None]
    q = np.asarray(q, dtype=np.float64)[..., None]
    phis = np.asarray(phis, dtype=np.float64)
    g = p * np.sin(phis) + q * np.cos(phis)
    theta = np.arctan(np.where(np.isfinite(tan_h), tan_h, -np.inf))
    T = np.maximum(np.maximum(theta, 0.0), np.arctan(g))
    root = np.sqrt(1.0 + p * p + q * q)
    cosd = 1.0 / root
    sind_coseps = -g / root
    term = cosd * np.cos(T) ** 2 + sind_coseps * (HALF_PI - T - np.sin(T) * np.cos(T))
    return term.mean(axis=-1)


def svf_from_horizons(tan_h):
    """Sky-view factor 1 - mean sin(max(Theta, 0)) over the last axis."""
    tan_h = np.asarray(tan_h, dtype=np.float64)
    t = np.where(np.isfinite(tan_h) & (tan_h > 0), tan_h, 0.0)
    return 1.0 - (t / np.sqrt(1.0 + t * t)).mean(axis=-1)


# ---------------------------------------------------------------------------
# dense bilinear ray march (the accuracy reference)
# ---------------------------------------------------------------------------
@njit(cache=True, nogil=True)
def _bilinear(z, fr, fc):
    """Bilinear height at fractional (row, col); NaN corners are dropped and
    the remaining weights renormalised; NaN if no corner is known."""
    n, m = z.shape
    r0 = int(math.floor(fr))
    c0 = int(math.floor(fc))
    if r0 > n - 2:
        r0 = n - 2
    if c0 > m - 2:
        c0 = m - 2
    if r0 < 0:
        r0 = 0
    if c0 < 0:
        c0 = 0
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
    n = dx_rows.shape[0]
    if n == 1:
        return dx_rows[0]
    r0 = int(math.floor(fr))
    if r0 < 0:
        r0 = 0
    if r0 > n - 2:
        r0 = n - 2
    w = fr - r0
    return dx_rows[r0] + w * (dx_rows[r0 + 1] - dx_rows[r0])


@njit(cache=True, parallel=True)
def _dense_kernel(z, dx_rows, dy, rows, cols, phis, step, zmax, inv_2re, max_dist, out):
    n, m = z.shape
    ncell = rows.shape[0]
    naz = phis.shape[0]
    for i in prange(ncell * naz):
        ci = i // naz
        ai = i - ci * naz
        r = rows[ci]
        c = cols[ci]
        z0 = z[r, c]
        if math.isnan(z0):
            out[ci, ai] = np.nan
            continue
        sp = math.sin(phis[ai])
        cp = math.cos(phis[ai])
        fr = float(r)
        fc = float(c)
        t = 0.0
        best = -np.inf
        while True:
            dxl = _dx_at(dx_rows, fr)
            fc += sp * step / dxl
            fr -= cp * step / dy
            t += step
            if fr < -1e-12 or fr > n - 1 + 1e-12 or fc < -1e-12 or fc > m - 1 + 1e-12:
                break
            if max_dist > 0.0 and t > max_dist * (1.0 + 1e-12):
                break
            # exact pruning: nothing farther can beat the best slope
            if (zmax - z0) / t <= best:
                break
            zs = _bilinear(z, fr, fc)
            if math.isnan(zs):
                continue
            g = (zs - z0) / t - t * inv_2re
            if g > best:
                best = g
        out[ci, ai] = best


@njit(cache=True, nogil=True)
def _slope_max_on_segment(alpha, beta, gamma, t_in, kappa, mu_out, best, grid_only):
    """max over mu in [0, mu_out] of (alpha mu^2 + beta mu + gamma) / (t_in + kappa mu)
    (gamma already relative to the viewer's height), folded into ``best``.  With
    ``grid_only`` only the end points (the grid-line crossings) count."""
    t_out = t_in + kappa * mu_out
    g = ((alpha * mu_out + beta) * mu_out + gamma) / t_out
    if g > best:
        best = g
    if grid_only:
        return best
    # the start (at the ray's start, t_in = 0, the limit: the directional derivative)
    if t_in > 0.0:
        g = gamma / t_in
    else:
        g = beta / kappa
    if g > best:
        best = g
    # interior stationary points: alpha kappa mu^2 + 2 alpha t_in mu + (beta t_in - kappa gamma) = 0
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
def _exact_kernel(z, dx_rows, dy, rows, cols, phis, zmax, inv_2re, max_dist, grid_only, out):
    """Exact horizon of the bilinear surface along straight rays (in index space),
    square by square: along a ray the bilinear surface is a quadratic in the ray
    parameter, so the maximum slope on each square is analytic."""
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
            # parameter to the next grid line in each axis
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
            # square containing the segment (its midpoint)
            mr = fr + 0.5 * dl * vr
            mc = fc + 0.5 * dl * vc
            if mr < 0.0 or mr > n - 1 or mc < 0.0 or mc > m - 1:
                break
            i0 = min(int(math.floor(mr)), n - 2)
            j0 = min(int(math.floor(mc)), m - 2)
            if n == 1:
                i0 = 0
            if m == 1:
                j0 = 0
            # metric length per unit parameter on this segment
            kappa = math.hypot(vc * _dx_at(dx_rows, mr), vr * dy)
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
                # nodata corner: sample with renormalised weights instead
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
                # with a = a0 + vr mu, b = b0 + vc mu
                e = z00 - z01 - z10 + z11
                ga = (z10 - z00) + e * b0
                gb = (z01 - z00) + e * a0
                gamma = z00 + (z10 - z00) * a0 + (z01 - z00) * b0 + e * a0 * b0 - z0
                beta = ga * vr + gb * vc
                alpha = e * vr * vc
                if inv_2re > 0.0:
                    # curvature drop (t + kappa mu)^2 / 2R
                    alpha -= inv_2re * kappa * kappa
                    beta -= 2.0 * inv_2re * t * kappa
                    gamma -= inv_2re * t * t
                best = _slope_max_on_segment(alpha, beta, gamma, t, kappa, mu_out, best,
                                             grid_only)
            t += kappa * mu_out
            lam += mu_out
            if last:
                break
        out[ci, ai] = best


def dense_horizons(z, geometry, rows, cols, n_az=720, step_cells=None, radius=0.0,
                   curvature=False, phis=None, grid_lines_only=False):
    """Horizon tangents at cells (rows[i], cols[i]) for ``n_az`` sector-centre
    azimuths (or the given ``phis``): shape (len(rows), n_az).

    ``step_cells=None`` (default): the exact maximum over the bilinear surface
    along each ray (analytic per grid square).  A number: a plain march at that
    step (in cells of the smaller side), bilinear heights at the samples.
    ``grid_lines_only``: the exact maximum over the points where the ray crosses
    grid lines (where the bilinear surface is linear), straight between them --
    the surface model of method.html §3, along the true ray from the cell.
    """
    z = np.ascontiguousarray(z, dtype=np.float64)
    dx_rows = as_dx_rows(geometry, z.shape[0])
    dy = float(geometry.dy)
    rows = np.ascontiguousarray(rows, dtype=np.int64)
    cols = np.ascontiguousarray(cols, dtype=np.int64)
    if phis is None:
        phis = sector_centres(n_az)
    phis = np.ascontiguousarray(phis, dtype=np.float64)
    zmax = float(np.nanmax(z))
    inv_2re = 0.5 / EARTH_RADIUS if curvature else 0.0
    out = np.empty((rows.shape[0], phis.shape[0]))
    if step_cells is None:
        _exact_kernel(z, dx_rows, dy, rows, cols, phis, zmax, inv_2re, float(radius or 0.0),
                      bool(grid_lines_only), out)
    else:
        step = float(step_cells) * min(float(dx_rows.min()), dy)
        _dense_kernel(z, dx_rows, dy, rows, cols, phis, step, zmax, inv_2re,
                      float(radius or 0.0), out)
    return out


# ---------------------------------------------------------------------------
# SAGA-style nearest-cell march
# ---------------------------------------------------------------------------
@njit(cache=True, parallel=True)
def _saga_kernel(z, dx_rows, dy, rows, cols, phis, max_dist, out):
    n, m = z.shape
    ncell = rows.shape[0]
    naz = phis.shape[0]
    for i in prange(ncell * naz):
        ci = i // naz
        ai = i - ci * naz
        r = rows[ci]
        c = cols[ci]
        z0 = z[r, c]
        if math.isnan(z0):
            out[ci, ai] = np.nan
            continue
        # direction in index space at the start cell; the major axis steps one cell
        dxl = dx_rows[r]
        dcol = math.sin(phis[ai]) / dxl
        drow = -math.cos(phis[ai]) / dy
        big = max(abs(dcol), abs(drow))
        dcol /= big
        drow /= big
        fr = float(r)
        fc = float(c)
        t = 0.0
        best = -np.inf
        while True:
            ri_prev = int(math.floor(fr + 0.5))
            if ri_prev < 0:
                ri_prev = 0
            if ri_prev > n - 1:
                ri_prev = n - 1
            fc += dcol
            fr += drow
            a = dcol * dx_rows[ri_prev]
            b = drow * dy
            t += math.sqrt(a * a + b * b)
            ri = int(math.floor(fr + 0.5))
            cj = int(math.floor(fc + 0.5))
            if ri < 0 or ri > n - 1 or cj < 0 or cj > m - 1:
                break
            if max_dist > 0.0 and t > max_dist * (1.0 + 1e-12):
                break
            zs = z[ri, cj]
            if math.isnan(zs):
                continue
            g = (zs - z0) / t
            if g > best:
                best = g
        out[ci, ai] = best


def saga_horizons(z, geometry, rows, cols, n_az=32, radius=0.0, phis=None):
    """SAGA-style horizon tangents (nearest cell, one-cell steps): (len(rows), n_az)."""
    z = np.ascontiguousarray(z, dtype=np.float64)
    dx_rows = as_dx_rows(geometry, z.shape[0])
    rows = np.ascontiguousarray(rows, dtype=np.int64)
    cols = np.ascontiguousarray(cols, dtype=np.int64)
    if phis is None:
        phis = sector_centres(n_az)
    phis = np.ascontiguousarray(phis, dtype=np.float64)
    out = np.empty((rows.shape[0], phis.shape[0]))
    _saga_kernel(z, dx_rows, float(geometry.dy), rows, cols, phis, float(radius or 0.0), out)
    return out


def reference_radiance(z, geometry, rows, cols, horizons, phis):
    """V and SVF at the chosen cells from given horizons (method.html §2, Horn normals)."""
    p, q = horn_gradient(z, as_dx_rows(geometry, np.shape(z)[0]), geometry.dy)
    rows = np.asarray(rows)
    cols = np.asarray(cols)
    V = radiance_from_horizons(horizons, p[rows, cols], q[rows, cols], phis)
    return V, svf_from_horizons(horizons)


def dense_radiance(z, geometry, rows, cols, n_az=720, step_cells=None, radius=0.0,
                   curvature=False, grid_lines_only=False):
    """Reference V and SVF at chosen cells (dense bilinear march, ``n_az`` azimuths)."""
    phis = sector_centres(n_az)
    H = dense_horizons(z, geometry, rows, cols, phis=phis, step_cells=step_cells,
                       radius=radius, curvature=curvature, grid_lines_only=grid_lines_only)
    return reference_radiance(z, geometry, rows, cols, H, phis)


def saga_radiance(z, geometry, rows, cols, n_az=32, radius=0.0):
    """SAGA-style V and SVF at chosen cells (same formula and normals as the reference)."""
    phis = sector_centres(n_az)
    H = saga_horizons(z, geometry, rows, cols, phis=phis, radius=radius)
    return reference_radiance(z, geometry, rows, cols, H, phis)
