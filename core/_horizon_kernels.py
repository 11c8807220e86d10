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


@njit(cache=True, nogil=True, inline="always")
def _column_height(A, r, c):
    """Height where a line crosses column c at fractional row r (NaN outside)."""
    N = A.shape[0]
    if r < -1e-9 or r > N - 1 + 1e-9:
        return np.nan
    r0 = int(math.floor(r + 1e-9))
    w = r - r0
    if r0 >= N - 1 or w < 1e-9:
        return A[min(max(r0, 0), N - 1), c]
    if r0 < 0:
        r0 = 0
    za = A[r0, c]
    zb = A[r0 + 1, c]
    if math.isnan(za):
        return zb
    if math.isnan(zb):
        return za
    return za + w * (zb - za)


@njit(cache=True, nogil=True)
def _line_samples(A, k, phase, s, mj_row, mj_col, mn_row, mn_col, inv_re, pos, ts, zs, col,
                  qu, qd, P, Q, lat_p, lat_q):
    """Samples of line k: where it crosses every column and every row grid line.

    On grid lines the bilinear surface is linear, so these samples and the
    straight segments between them carry every corner of the surface the line
    passes (a wall top between two column crossings is not missed).  At each
    column the line passes between two cell centres, the cells at ceil(row)
    and one row below; their query heights ``qu`` and ``qd`` are their own
    heights carried along their own (Horn) tangent plane to the line.  On a
    plane that is the line's height, so planes stay exact; at a one-cell pit
    or mast it stays the cell's height, where the line's interpolated height
    would stand on the pit's wall.  ``lat_p`` / ``lat_q`` give the gradient
    along the oriented rows: lat_p * p + lat_q * q (p, q in the array's P, Q).
    Heights are reduced by the earth-curvature drop t^2 / 2R (model.md 5,
    exact with the constant t_x / R added at query time).  Returns the count.
    """
    N, M = A.shape
    t = 0.0
    n = 0
    # only the columns where the line is inside the grid: 0 <= k + phase + s c <= N - 1
    c_lo = 0
    c_hi = M - 1
    if s > 0.0:
        c_lo = max(0, int(math.ceil((-k - phase - 1e-9) / s)))
        c_hi = min(M - 1, int(math.floor((N - 1 - k - phase + 1e-9) / s)))
    elif k + phase < -1e-9 or k + phase > N - 1 + 1e-9:
        return 0
    for c in range(c_lo, c_hi + 1):
        r = k + phase + s * c
        ri = int(math.floor(r + 0.5))
        if ri < 0:
            ri = 0
        elif ri > N - 1:
            ri = N - 1
        drop = 0.5 * t * t * inv_re
        z = _column_height(A, r, c)
        pos[n] = c
        ts[n] = t
        zs[n] = z - drop
        col[n] = c
        r_up = int(math.ceil(r - 1e-9))
        lat = mn_row[ri] * mn_col[c]  # metres per oriented row here
        if r_up >= 0 and r_up < N:
            g = lat_p * P[r_up, c] + lat_q * Q[r_up, c]
            qu[n] = A[r_up, c] + g * lat * (r - r_up) - drop
        else:
            qu[n] = np.nan
        if r_up >= 1 and r_up <= N:
            g = lat_p * P[r_up - 1, c] + lat_q * Q[r_up - 1, c]
            qd[n] = A[r_up - 1, c] + g * lat * (r - r_up + 1) - drop
        else:
            qd[n] = np.nan
        n += 1
        a = mj_row[ri] * mj_col[c]
        b = s * mn_row[ri] * mn_col[c]
        h = math.sqrt(a * a + b * b)
        if c + 1 <= M - 1 and s > 0.0:
            # the row grid line crossed between columns c and c + 1, if any (also
            # the last row, where the line leaves the grid)
            rn = r + s
            ri1 = int(math.floor(rn - 1e-9))
            if ri1 > int(math.floor(r + 1e-9)) and ri1 >= 0 and ri1 <= N - 1:
                f = (ri1 - r) / s
                if f > 1e-9 and f < 1.0 - 1e-9:
                    za = A[ri1, c]
                    zb = A[ri1, c + 1]
                    if math.isnan(za):
                        ze = zb
                    elif math.isnan(zb):
                        ze = za
                    else:
                        ze = za + f * (zb - za)
                    te = t + f * h
                    pos[n] = c + f
                    ts[n] = te
                    zs[n] = ze - 0.5 * te * te * inv_re
                    col[n] = -1
                    n += 1
        t += h
    return n


@njit(cache=True, nogil=True, inline="always")
def _walk_tangent(hull_t, hull_u, top, j, tq, uq):
    """Index of the hull vertex of steepest slope from (tq, uq), walking from j.

    Seen from a point behind it, slopes to the vertices of an upper convex
    chain rise and then fall, so a walk uphill from any start ends at the
    tangent; started at the tangent of a nearby height it takes a step or two.
    """
    while j >= 1 and (hull_u[j - 1] - uq) * (hull_t[j] - tq) > (hull_u[j] - uq) * (hull_t[j - 1] - tq):
        j -= 1
    while j + 1 < top and (hull_u[j + 1] - uq) * (hull_t[j] - tq) > (hull_u[j] - uq) * (hull_t[j + 1] - tq):
        j += 1
    return j


@njit(cache=True, nogil=True, inline="always")
def _bisect_tangent(hull_t, hull_u, m, tq, uq):
    """Steepest vertex from (tq, uq) of a forward hull 0..m-1 (t increasing): bisection."""
    lo = 0
    hi = m - 1
    while lo < hi:
        mid = (lo + hi) // 2
        if (hull_u[mid + 1] - uq) * (hull_t[mid] - tq) > (hull_u[mid] - uq) * (hull_t[mid + 1] - tq):
            lo = mid + 1
        else:
            hi = mid
    return lo


@njit(cache=True, nogil=True)
def _sweep_one_line(n, pos, zs, ts, col, qu, qd, W, c0, inv_re, up, dn, hull_t, hull_u):
    """Horizon tangents of the two cells beside every column sample, looking towards +c.

    Backward pass: upper convex hull of the samples ahead (Dozier et al. 1981);
    before the sample joins it, the tangents from the two cells' heights are
    found by a short walk from the sample's own tangent point (where popping
    stops).  With a window of W columns the hull is restarted at block
    boundaries (blocks of W columns, aligned on global columns so that tiles
    agree) and the rest of the window, a prefix of the next block, is answered
    by a forward hull and bisection.  Earth curvature enters as t_x / R.
    ``up[c]`` / ``dn[c]``: the cells at ceil(row) and ceil(row) - 1 (NaN: no cell,
    -inf: nothing ahead).
    """
    # columns the line does not reach carry no horizon
    first = col[0] if n > 0 else up.shape[0]
    last = col[n - 1] if n > 0 else -1
    up[:first] = np.nan
    dn[:first] = np.nan
    up[last + 1:] = np.nan
    dn[last + 1:] = np.nan
    top = 0
    for j in range(n - 1, -1, -1):
        if W > 0 and j < n - 1 and int(math.floor(pos[j + 1] + c0)) // W != int(math.floor(pos[j] + c0)) // W:
            top = 0
        ux = zs[j]
        cj = col[j]
        tx = ts[j]
        # where popping for this sample would stop: its own tangent
        jj = top - 1
        if not math.isnan(ux):
            while jj >= 1 and (hull_u[jj] - ux) * (hull_t[jj - 1] - tx) <= (hull_u[jj - 1] - ux) * (hull_t[jj] - tx):
                jj -= 1
        if cj >= 0:
            for side in range(2):
                uq = qu[j] if side == 0 else qd[j]
                if math.isnan(uq):
                    g = np.nan
                elif top == 0:
                    g = -np.inf
                else:
                    i = _walk_tangent(hull_t, hull_u, top, max(jj, 0), tx, uq)
                    g = (hull_u[i] - uq) / (hull_t[i] - tx) + tx * inv_re
                if side == 0:
                    up[cj] = g
                else:
                    dn[cj] = g
        if math.isnan(ux):
            continue
        top = jj + 1 if top > 0 else 0
        hull_t[top] = tx
        hull_u[top] = ux
        top += 1
    if W <= 0:
        return
    # forward hull over the prefix of the next block: pos in [next_start, c + W]
    m = 0
    block = -1
    j = 0
    for i in range(n):
        cj = col[i]
        if cj < 0:
            continue
        b = (cj + c0) // W
        if b != block:
            block = b
            m = 0
            start = (b + 1) * W - c0
            while j < n and pos[j] < start:
                j += 1
        while j < n and pos[j] <= cj + W + 1e-9:
            uj = zs[j]
            if not math.isnan(uj):
                tj = ts[j]
                while m >= 2:
                    ta = hull_t[m - 2]
                    ua = hull_u[m - 2]
                    tb = hull_t[m - 1]
                    ub = hull_u[m - 1]
                    if (ub - ua) * (tj - ta) <= (uj - ua) * (tb - ta):
                        m -= 1
                    else:
                        break
                hull_t[m] = tj
                hull_u[m] = uj
                m += 1
            j += 1
        if m == 0:
            continue
        tx = ts[i]
        for side in range(2):
            uq = qu[i] if side == 0 else qd[i]
            if math.isnan(uq):
                continue
            lo = _bisect_tangent(hull_t, hull_u, m, tx, uq)
            g = (hull_u[lo] - uq) / (hull_t[lo] - tx) + tx * inv_re
            if side == 0:
                if g > up[cj]:
                    up[cj] = g
            elif g > dn[cj]:
                dn[cj] = g


@njit(cache=True, nogil=True, inline="always")
def _between_lines(h0, h1, w):
    """Horizon tangent of a cell a fraction w of the way from line k to line k+1.

    An edge parallel to the sweep at lateral distance L has tan = H sin(a) / L,
    linear in 1/tan: the harmonic mean is exact there (canyons, streets), the
    linear mean off by up to 2.4e-3 in V.  Where the lines see different
    things (one past the end of a wall) the harmonic mean collapses to the
    smaller value.  The half-and-half blend of the two, the harmonic mean taken
    over the positive parts only, is continuous and non-decreasing in both
    tangents (raising terrain never lowers a horizon).  A line that has no
    sample (NaN) or sees nothing ahead (-inf) defers to the other.
    """
    if w < 1e-9:
        return h0
    if math.isnan(h0) or (h0 == -np.inf and not math.isnan(h1)):
        return h1
    if math.isnan(h1) or h1 == -np.inf:
        return h0
    lin = h0 + w * (h1 - h0)
    harm = (1.0 - w) * min(h0, 0.0) + w * min(h1, 0.0)
    if h0 > 0.0 and h1 > 0.0:
        harm += 1.0 / ((1.0 - w) / h0 + w / h1)
    return 0.5 * (lin + harm)


# atan(y)/y as a polynomial in y^2 on |y| <= tan(pi/8): a Chebyshev fit of
# ours, max error 3.2e-13 after range reduction; libm's atan is a third of the
# per-cell cost of the sweep.
_A0 = 0.9999999999997082
_A1 = -0.33333333293032497
_A2 = 0.1999999429871496
_A3 = -0.14285425581104005
_A4 = 0.11104060478706608
_A5 = -0.08997441024614795
_A6 = 0.06994075356197298
_A7 = -0.0379753692697251
_TAN_PI_8 = 0.41421356237309503


@njit(cache=True, nogil=True, inline="always")
def _atan_pos(x):
    """atan(x) for x >= 0 to 3.2e-13."""
    base = 0.0
    if x > 1.0:
        x = 1.0 / x
        flip = True
    else:
        flip = False
    if x > _TAN_PI_8:
        x = (x - 1.0) / (x + 1.0)
        base = 0.25 * math.pi
    u = x * x
    a = x * (_A0 + u * (_A1 + u * (_A2 + u * (_A3 + u * (_A4 + u * (_A5 + u * (_A6 + u * _A7)))))))
    a += base
    return HALF_PI - a if flip else a


@njit(cache=True, nogil=True, inline="always")
def _sector_term(h, p, q, cosd, sin_phi, cos_phi):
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
    c2 = 1.0 / (1.0 + t * t)
    return cosd * c2 - g * cosd * (HALF_PI - _atan_pos(t) - t * c2)


@njit(cache=True, nogil=True, inline="always")
def _sin_horizon(h):
    if not (h > 0.0):
        return 0.0
    return h / math.sqrt(1.0 + h * h)


@njit(cache=True, parallel=True)
def sweep(A, phase, s, mj_row, mj_col, mn_row, mn_col, W, c0, inv_re, kmin, nlines,
          P, Q, C, lat_p, lat_q, sin_phi, cos_phi, weight, V, SV, mode, nchunk):
    """One azimuth over the whole (oriented) tile.

    Lines k = kmin .. kmin + nlines - 1 are swept in contiguous runs, one run
    per chunk; each pair of neighbouring lines then serves the cells between
    them (one per column), each cell seen from its own height along both
    lines, so no per-line buffer outlives two lines.
    mode 0: V += weight * sector term, SV += weight * sin(max(Theta, 0)).
    mode 1: V[r, c] = horizon tangent (SV unused).
    Cells with NaN in P are skipped (nodata).
    """
    N, M = A.shape
    per = (nlines - 1 + nchunk - 1) // nchunk
    for ch in prange(nchunk):
        lo = ch * per
        hi = min(lo + per, nlines - 1)
        if lo >= hi:
            continue
        pos = np.empty(2 * M)
        ts = np.empty(2 * M)
        zs = np.empty(2 * M)
        qu = np.empty(2 * M)
        qd = np.empty(2 * M)
        col = np.empty(2 * M, dtype=np.int64)
        hull_t = np.empty(2 * M)
        hull_u = np.empty(2 * M)
        prev_up = np.empty(M)
        prev_dn = np.empty(M)
        cur_up = np.empty(M)
        cur_dn = np.empty(M)
        n = _line_samples(A, kmin + lo, phase, s, mj_row, mj_col, mn_row, mn_col, inv_re,
                          pos, ts, zs, col, qu, qd, P, Q, lat_p, lat_q)
        _sweep_one_line(n, pos, zs, ts, col, qu, qd, W, c0, inv_re, cur_up, cur_dn,
                        hull_t, hull_u)
        for li in range(lo, hi):
            prev_up, cur_up = cur_up, prev_up
            prev_dn, cur_dn = cur_dn, prev_dn
            k = kmin + li
            n = _line_samples(A, k + 1, phase, s, mj_row, mj_col, mn_row, mn_col, inv_re,
                              pos, ts, zs, col, qu, qd, P, Q, lat_p, lat_q)
            _sweep_one_line(n, pos, zs, ts, col, qu, qd, W, c0, inv_re, cur_up, cur_dn,
                            hull_t, hull_u)
            c_lo = 0
            c_hi = M - 1
            if s > 0.0:
                # cells with 0 <= ceil(k + phase + s c) <= N - 1
                c_lo = max(0, int(math.floor((-1.0 - k - phase) / s)))
                c_hi = min(M - 1, int(math.ceil((N - 1 - k - phase) / s)))
            for c in range(c_lo, c_hi + 1):
                base = k + phase + s * c
                r = int(math.ceil(base - 1e-9))
                if r < 0 or r >= N:
                    continue
                p = P[r, c]
                if math.isnan(p):
                    continue
                w = r - base
                if w < 0.0:
                    w = 0.0
                h = _between_lines(prev_up[c], cur_dn[c], w)
                if mode == 0:
                    V[r, c] += weight * _sector_term(h, p, Q[r, c], C[r, c], sin_phi, cos_phi)
                    SV[r, c] += weight * _sin_horizon(h)
                else:
                    V[r, c] = h


@njit(cache=True, parallel=True)
def radiance_from_tan(H, P, Q, C, sin_phi, cos_phi, weight, V, SV):
    """Sector radiance from a given horizon-tangent raster (sub-ray modes)."""
    N, M = P.shape
    for r in prange(N):
        for c in range(M):
            p = P[r, c]
            if math.isnan(p):
                continue
            h = H[r, c]
            V[r, c] += weight * _sector_term(h, p, Q[r, c], C[r, c], sin_phi, cos_phi)
            SV[r, c] += weight * _sin_horizon(h)


@njit(cache=True, nogil=True, inline="always")
def _known(Z, r, c):
    N, M = Z.shape
    if r < 0 or r >= N or c < 0 or c >= M:
        return np.nan
    return Z[r, c]


@njit(cache=True, nogil=True, inline="always")
def _edge_neighbour(Z, r, c, dr, dc, z0):
    """N/S/E/W neighbour; if unknown, extrapolated through the cell from the
    opposite side (planes stay exact at edges), else the centre height."""
    v = _known(Z, r + dr, c + dc)
    if math.isnan(v):
        o = _known(Z, r - dr, c - dc)
        v = z0 if math.isnan(o) else 2.0 * z0 - o
    return v


@njit(cache=True, nogil=True, inline="always")
def _corner_neighbour(Z, r, c, dr, dc, z0, zr, zc):
    """Diagonal neighbour; if unknown, from the opposite corner, else the
    parallelogram of the two edge neighbours zr (dr, 0) and zc (0, dc)."""
    v = _known(Z, r + dr, c + dc)
    if math.isnan(v):
        o = _known(Z, r - dr, c - dc)
        v = zr + zc - z0 if math.isnan(o) else 2.0 * z0 - o
    return v


@njit(cache=True, parallel=True)
def horn_gradient(Z, dx_rows, dy, P, Q):
    """Horn's 3x3 gradient (GDAL hillshade's default): p = dz/deast, q = dz/dnorth.

    Unknown neighbours (nodata, or beyond the array) are extrapolated from the
    known ones, so a plane stays exact up to the edges and nodata borders,
    and NaN never spreads.  NaN cells get NaN.
    """
    N, M = Z.shape
    for r in prange(N):
        for c in range(M):
            z0 = Z[r, c]
            if math.isnan(z0):
                P[r, c] = np.nan
                Q[r, c] = np.nan
                continue
            z2 = _edge_neighbour(Z, r, c, -1, 0, z0)
            z8 = _edge_neighbour(Z, r, c, 1, 0, z0)
            z4 = _edge_neighbour(Z, r, c, 0, -1, z0)
            z6 = _edge_neighbour(Z, r, c, 0, 1, z0)
            z1 = _corner_neighbour(Z, r, c, -1, -1, z0, z2, z4)
            z3 = _corner_neighbour(Z, r, c, -1, 1, z0, z2, z6)
            z7 = _corner_neighbour(Z, r, c, 1, -1, z0, z8, z4)
            z9 = _corner_neighbour(Z, r, c, 1, 1, z0, z8, z6)
            P[r, c] = ((z3 + 2.0 * z6 + z9) - (z1 + 2.0 * z4 + z7)) / (8.0 * dx_rows[r])
            Q[r, c] = ((z1 + 2.0 * z2 + z3) - (z7 + 2.0 * z8 + z9)) / (8.0 * dy)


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
