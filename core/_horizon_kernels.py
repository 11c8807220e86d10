"""Numba kernels of the horizon line sweep (model.md section 4) and the
sector radiance (model.md section 2).  Imported lazily through core._numba.

Every kernel works in an *oriented* frame: the array has been transposed and
flipped so that the viewing direction steps +1 column per sample and
+s rows (0 <= s <= 1).  Sweep line k passes row position ``k + phase + s*c``
at column c; heights are sampled where the line crosses the column's grid
line, i.e. linearly between two cell centres, where the bilinear surface is
exactly linear, so an open plane gives exact horizons.  Horizons are carried
as tangents (slopes): ``-inf`` means nothing is known ahead (raster edge),
NaN means the sample itself is unknown (nodata or outside the grid).
"""
import math

import numpy as np
from numba import njit, prange

HALF_PI = 0.5 * math.pi


@njit(cache=True, nogil=True)
def _line_samples(A, k, phase, s, mj_row, mj_col, mn_row, mn_col, zs, ts, inv_re):
    """Fill heights (curvature-reduced, model.md 5) and along-line distances of one line."""
    N, M = A.shape
    t = 0.0
    for c in range(M):
        r = k + phase + s * c
        ri = int(math.floor(r + 0.5))
        if ri < 0:
            ri = 0
        elif ri > N - 1:
            ri = N - 1
        z = np.nan
        if r >= -1e-9 and r <= N - 1 + 1e-9:
            r0 = int(math.floor(r + 1e-9))
            w = r - r0
            if r0 >= N - 1 or w < 1e-9:
                r0 = min(max(r0, 0), N - 1)
                z = A[r0, c]
            else:
                if r0 < 0:
                    r0 = 0
                za = A[r0, c]
                zb = A[r0 + 1, c]
                if math.isnan(za):
                    z = zb
                elif math.isnan(zb):
                    z = za
                else:
                    z = za + w * (zb - za)
        ts[c] = t
        zs[c] = z - 0.5 * t * t * inv_re
        a = mj_row[ri] * mj_col[c]
        b = s * mn_row[ri] * mn_col[c]
        t += math.sqrt(a * a + b * b)


@njit(cache=True, nogil=True)
def _sweep_one_line(zs, ts, M, W, c0, inv_re, out, hull_t, hull_u):
    """Horizon tangent at every sample of one line, looking towards +c.

    Backward pass: upper convex hull of the samples ahead (Dozier et al. 1981);
    the top of the hull after popping is the tangent point.  With a window of
    W samples the hull is restarted at block boundaries (blocks of W samples,
    aligned on global columns so that tiles agree) and the remaining part of
    the window, a prefix of the next block, is answered by a forward hull and
    a binary-searched tangent.  Earth curvature enters as the constant t_x/R.
    """
    top = 0
    for c in range(M - 1, -1, -1):
        if W > 0 and c < M - 1 and (c + 1 + c0) // W != (c + c0) // W:
            top = 0
        ux = zs[c]
        if math.isnan(ux):
            out[c] = np.nan
            continue
        tx = ts[c]
        while top >= 2:
            t1 = hull_t[top - 1]
            u1 = hull_u[top - 1]
            t2 = hull_t[top - 2]
            u2 = hull_u[top - 2]
            if (u1 - ux) * (t2 - tx) <= (u2 - ux) * (t1 - tx):
                top -= 1
            else:
                break
        if top >= 1:
            out[c] = (hull_u[top - 1] - ux) / (hull_t[top - 1] - tx) + tx * inv_re
        else:
            out[c] = -np.inf
        hull_t[top] = tx
        hull_u[top] = ux
        top += 1
    if W <= 0:
        return
    # forward hull over the prefix of the next block, [next_start, c + W]
    n = 0
    block = -1
    j = 0
    for c in range(M):
        b = (c + c0) // W
        if b != block:
            block = b
            n = 0
            j = (b + 1) * W - c0
        jend = min(c + W, M - 1)
        while j <= jend:
            uj = zs[j]
            if not math.isnan(uj):
                tj = ts[j]
                while n >= 2:
                    ta = hull_t[n - 2]
                    ua = hull_u[n - 2]
                    tb = hull_t[n - 1]
                    ub = hull_u[n - 1]
                    if (ub - ua) * (tj - ta) <= (uj - ua) * (tb - ta):
                        n -= 1
                    else:
                        break
                hull_t[n] = tj
                hull_u[n] = uj
                n += 1
            j += 1
        ux = zs[c]
        if n == 0 or math.isnan(ux):
            continue
        tx = ts[c]
        lo = 0
        hi = n - 1
        while lo < hi:
            mid = (lo + hi) // 2
            if (hull_u[mid + 1] - ux) * (hull_t[mid] - tx) > (hull_u[mid] - ux) * (hull_t[mid + 1] - tx):
                lo = mid + 1
            else:
                hi = mid
        g = (hull_u[lo] - ux) / (hull_t[lo] - tx) + tx * inv_re
        if g > out[c]:
            out[c] = g


@njit(cache=True, parallel=True)
def sweep_lines(A, phase, s, mj_row, mj_col, mn_row, mn_col, W, c0, inv_re, kmin, Hl, nchunk):
    """Horizon tangents of every sweep line: Hl[k - kmin, c]."""
    N, M = A.shape
    nlines = Hl.shape[0]
    for ch in prange(nchunk):
        zs = np.empty(M)
        ts = np.empty(M)
        hull_t = np.empty(M)
        hull_u = np.empty(M)
        for li in range(ch, nlines, nchunk):
            k = kmin + li
            # columns where line k is inside the grid; elsewhere NaN
            _line_samples(A, k, phase, s, mj_row, mj_col, mn_row, mn_col, zs, ts, inv_re)
            _sweep_one_line(zs, ts, M, W, c0, inv_re, Hl[li], hull_t, hull_u)


@njit(cache=True, nogil=True, inline="always")
def _cell_tan(Hl, r, c, phase, s, kmin):
    """Horizon tangent at cell (r, c): linear between the two bracketing lines."""
    u = r - phase - s * c
    k = int(math.floor(u + 1e-9))
    w = u - k
    h0 = Hl[k - kmin, c]
    if w < 1e-9:
        return h0
    h1 = Hl[k + 1 - kmin, c]
    # a line that sees no terrain ahead (-inf) or has no sample (NaN) defers to the other
    if math.isnan(h0) or (h0 == -np.inf and not math.isnan(h1)):
        return h1
    if math.isnan(h1) or h1 == -np.inf:
        return h0
    return h0 + w * (h1 - h0)


@njit(cache=True, nogil=True, inline="always")
def _sector_term(h, p, q, sin_phi, cos_phi):
    """One sector of model.md eq. (section 2) from the horizon tangent h.

    cos(d) cos^2 T + sin(d)cos(eps) (pi/2 - T - sin T cos T), with
    T = max(Theta, 0, tangent plane), written with tan T only (one atan).
    """
    g = p * sin_phi + q * cos_phi
    t = h
    if not (t > 0.0):  # also catches NaN / -inf: nothing above the horizontal
        t = 0.0
    if g > t:
        t = g
    cosd = 1.0 / math.sqrt(1.0 + p * p + q * q)
    c2 = 1.0 / (1.0 + t * t)
    return cosd * c2 - g * cosd * (HALF_PI - math.atan(t) - t * c2)


@njit(cache=True, nogil=True, inline="always")
def _sin_horizon(h):
    if not (h > 0.0):
        return 0.0
    return h / math.sqrt(1.0 + h * h)


@njit(cache=True, parallel=True)
def accumulate_radiance(Hl, phase, s, kmin, P, Q, sin_phi, cos_phi, weight, V, SV):
    """V += weight * sector term; SV += weight * sin(max(Theta, 0)) at valid cells."""
    N, M = P.shape
    for r in prange(N):
        for c in range(M):
            p = P[r, c]
            if math.isnan(p):
                continue
            h = _cell_tan(Hl, r, c, phase, s, kmin)
            V[r, c] += weight * _sector_term(h, P[r, c], Q[r, c], sin_phi, cos_phi)
            SV[r, c] += weight * _sin_horizon(h)


@njit(cache=True, parallel=True)
def cell_horizons(Hl, phase, s, kmin, valid, mode, out):
    """Write cell horizons: mode 0 tangent, 1 add angle (radians), 2 max tangent."""
    N, M = valid.shape
    for r in prange(N):
        for c in range(M):
            if not valid[r, c]:
                continue
            h = _cell_tan(Hl, r, c, phase, s, kmin)
            if mode == 0:
                out[r, c] = h
            elif mode == 1:
                if math.isnan(h) or h == -np.inf:
                    out[r, c] += -HALF_PI
                else:
                    out[r, c] += math.atan(h)
            else:
                if h > out[r, c] or math.isnan(out[r, c]):
                    out[r, c] = h


@njit(cache=True, parallel=True)
def radiance_from_tan(H, P, Q, sin_phi, cos_phi, weight, V, SV):
    """Sector radiance from a given horizon-tangent raster (sub-ray modes)."""
    N, M = P.shape
    for r in prange(N):
        for c in range(M):
            p = P[r, c]
            if math.isnan(p):
                continue
            h = H[r, c]
            V[r, c] += weight * _sector_term(h, p, Q[r, c], sin_phi, cos_phi)
            SV[r, c] += weight * _sin_horizon(h)


@njit(cache=True, nogil=True, inline="always")
def _neighbour(Z, r, c, z0):
    N, M = Z.shape
    if r < 0 or r >= N or c < 0 or c >= M:
        return z0
    v = Z[r, c]
    if math.isnan(v):
        return z0
    return v


@njit(cache=True, parallel=True)
def horn_gradient(Z, dx_rows, dy, P, Q):
    """Horn's 3x3 gradient (GDAL hillshade's default): p = dz/deast, q = dz/dnorth.

    Unknown neighbours (NaN, or beyond the array) take the centre height, so
    edges and nodata borders get one-sided slopes instead of NaN spreading.
    Cells that are themselves NaN get NaN.
    """
    N, M = Z.shape
    for r in prange(N):
        for c in range(M):
            z0 = Z[r, c]
            if math.isnan(z0):
                P[r, c] = np.nan
                Q[r, c] = np.nan
                continue
            z1 = _neighbour(Z, r - 1, c - 1, z0)
            z2 = _neighbour(Z, r - 1, c, z0)
            z3 = _neighbour(Z, r - 1, c + 1, z0)
            z4 = _neighbour(Z, r, c - 1, z0)
            z6 = _neighbour(Z, r, c + 1, z0)
            z7 = _neighbour(Z, r + 1, c - 1, z0)
            z8 = _neighbour(Z, r + 1, c, z0)
            z9 = _neighbour(Z, r + 1, c + 1, z0)
            P[r, c] = ((z3 + 2.0 * z6 + z9) - (z1 + 2.0 * z4 + z7)) / (8.0 * dx_rows[r])
            Q[r, c] = ((z1 + 2.0 * z2 + z3) - (z7 + 2.0 * z8 + z9)) / (8.0 * dy)


@njit(cache=True, parallel=True)
def tan_to_degrees(H, valid, nodata, out):
    N, M = H.shape
    for r in prange(N):
        for c in range(M):
            h = H[r, c]
            if not valid[r, c] or math.isnan(h) or h == -np.inf:
                out[r, c] = nodata
            else:
                out[r, c] = math.degrees(math.atan(h))


@njit(cache=True, parallel=True)
def steepest_facet(Z, dx_rows, dy):
    """Largest slope (tan) between 8-neighbour cells: no line of sight can rise faster."""
    N, M = Z.shape
    best = np.zeros(N)
    for r in prange(N):
        m = 0.0
        for c in range(M):
            z0 = Z[r, c]
            if math.isnan(z0):
                continue
            for dr, dc in ((0, 1), (1, -1), (1, 0), (1, 1)):
                rr = r + dr
                cc = c + dc
                if rr >= N or cc < 0 or cc >= M:
                    continue
                v = Z[rr, cc]
                if math.isnan(v):
                    continue
                ddx = dc * dx_rows[r]
                ddy = dr * dy
                g = abs(v - z0) / math.sqrt(ddx * ddx + ddy * ddy)
                if g > m:
                    m = g
        best[r] = m
    return best.max()
