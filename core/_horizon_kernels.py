"""Numba kernels of the horizon line sweep (model.md section 4) and the
sector radiance (model.md section 2).  Imported lazily through core._numba.

Every kernel works in an *oriented* frame: the array has been transposed and
flipped so that the viewing direction steps +1 column per sample and
+s rows (0 <= s <= 1).  Sweep line k passes row position ``k + phase + s*c``
at column c; heights are sampled where the line crosses the column's grid
line, i.e. linearly between two cell centres, where the bilinear surface is
exactly linear, so an open plane gives exact horizons.  Lines are a cell
apart, so a cell's own ray runs up to a cell beside them: its near field
(the first NEAR_COLUMNS columns, where a one-cell mast or street would be
missed) is marched along the ray itself, from the same kind of samples
(``near_field``, in the tile's own frame), and the lines serve the far
field beyond.  Horizons are
carried as tangents (slopes): ``-inf`` means nothing is known ahead (raster
edge), NaN means the sample itself is unknown (nodata or outside the grid).
"""
import math

import numpy as np
from numba import njit, prange

HALF_PI = 0.5 * math.pi


@njit(cache=True, nogil=True)
def _column_table(phase, s, M, fl, wt, xf, xk, cr, cw):
    """Where every line crosses each column, relative to the line's own number.

    Line k passes row k + u at column c, u = phase + s c, so the integer row
    below (fl), the weight of the row above (wt, 0 on a cell centre) and the
    row grid line crossed before column c + 1 (at fraction xf, if xk) are the
    same for all lines: made once per direction.  So is the cell served by
    lines k and k + 1 at column c: row k + cr[c], a fraction cw[c] of the way
    from line k (the cell at ceil(k + u)).
    """
    for c in range(M):
        u = phase + s * c
        f0 = int(math.floor(u + 1e-9))
        w = u - f0
        if w < 1e-9:
            w = 0.0
        fl[c] = f0
        wt[c] = w
        cr[c] = f0 + 1 if w > 0.0 else f0
        cw[c] = 1.0 - w if w > 0.0 else 0.0
        xk[c] = False
        xf[c] = 0.0
        if s > 0.0 and c < M - 1 and int(math.floor(u + s - 1e-9)) > f0:
            f = (f0 + 1 - u) / s
            if f > 1e-9 and f < 1.0 - 1e-9:
                xk[c] = True
                xf[c] = f


@njit(cache=True, nogil=True, inline="always")
def _grid_line_height(za, zb, w):
    """Height a fraction w of the way from za to zb along a grid line, where the
    bilinear surface is linear; an unknown end (NaN) takes the other's height,
    so a line bridges a one-cell hole.  NaN only if both are unknown."""
    za1 = zb if math.isnan(za) else za
    zb1 = za if math.isnan(zb) else zb
    return za1 + w * (zb1 - za1)


@njit(cache=True, nogil=True)
def _line_samples(A, k, phase, s, fl, wt, xf, xk, h_r, h_c, mn_row, mn_col, inv_re, pos, ts,
                  zs, tc, qu, qd, G, lat):
    """Samples of line k: where it crosses every column and every row grid line.

    On grid lines the bilinear surface is linear, so these samples and the
    straight segments between them carry every corner of the surface the line
    passes (a wall top between two column crossings is not missed).  At each
    column c the line passes between two cell centres, the cells at ceil(row)
    and one row below; their query heights ``qu[c]`` and ``qd[c]`` are their
    own heights carried along their own (Horn) tangent plane to the line, at
    the line's distance ``tc[c]``.  On a plane that is the line's height, so
    planes stay exact; at a one-cell pit or mast it stays the cell's height.
    ``lat * G`` is the gradient along the oriented rows (G is P or Q seen in
    this orientation, lat = +-1).  Heights are reduced by
    the earth-curvature drop t^2 / 2R (model.md 5, exact with the constant
    t_x / R added at query time).  fl, wt, xf, xk: ``_column_table``.
    Returns (samples, first column, last column); no samples when first > last.
    """
    N, M = A.shape
    t = 0.0
    n = 0
    c_lo, c_hi = _line_columns(k, phase, s, N, M)
    for c in range(c_lo, c_hi + 1):
        r0 = k + fl[c]
        w = wt[c]
        ri = r0 + 1 if w >= 0.5 else r0
        drop = 0.5 * t * t * inv_re
        step = lat * mn_row[ri] * mn_col[c]  # metres per oriented row here, signed
        za = A[r0, c]
        if w == 0.0:
            z = za
        else:
            z = _grid_line_height(za, A[r0 + 1, c], w)
        qu[c], qd[c] = _query_heights(A, G, r0, w, c, step, drop)
        pos[n] = c
        ts[n] = t
        zs[n] = z - drop
        tc[c] = t
        n += 1
        h = h_r[ri] * h_c[c]
        if xk[c]:
            # the row grid line crossed between columns c and c + 1 (also the
            # last row, where the line leaves the grid)
            rr = r0 + 1
            if rr <= N - 1:
                f = xf[c]
                te = t + f * h
                pos[n] = c + f
                ts[n] = te
                zs[n] = _grid_line_height(A[rr, c], A[rr, c + 1], f) - 0.5 * te * te * inv_re
                n += 1
        t += h
    return n, c_lo, c_hi


@njit(cache=True, nogil=True, inline="always")
def _walk_tangent(hull_t, hull_u, top, j, tq, uq):
    """Index of the hull vertex of steepest slope from (tq, uq), walking from j.

    Seen from a point behind it, slopes to the vertices of an upper convex
    chain rise and then fall, so a walk uphill from any start ends at the
    tangent; started at the tangent of a nearby query it takes a step or two.
    """
    while j >= 1 and (hull_u[j - 1] - uq) * (hull_t[j] - tq) > (hull_u[j] - uq) * (hull_t[j - 1] - tq):
        j -= 1
    while j + 1 < top and (hull_u[j + 1] - uq) * (hull_t[j] - tq) > (hull_u[j] - uq) * (hull_t[j + 1] - tq):
        j += 1
    return j


@njit(cache=True, nogil=True, inline="always")
def _far_tangent(hull_t, hull_u, top, i0, tq, uq, inv_re):
    """Horizon tangent from (tq, uq) over the hull 0..top-1 and the vertex it
    touches, walking from i0: NaN when there is no query cell, -inf when the
    hull is empty (nothing in the far field).  Earth curvature enters as t_x / R."""
    if math.isnan(uq):
        return np.nan, i0
    if top == 0:
        return -np.inf, i0
    i = _walk_tangent(hull_t, hull_u, top, min(i0, top - 1), tq, uq)
    return (hull_u[i] - uq) / (hull_t[i] - tq) + tq * inv_re, i


@njit(cache=True, nogil=True, inline="always")
def _line_columns(k, phase, s, N, M):
    """First and last column where line k is inside the grid
    (0 <= k + phase + s c <= N - 1); first > last where it never is."""
    if s > 0.0:
        return (max(0, int(math.ceil((-k - phase - 1e-9) / s))),
                min(M - 1, int(math.floor((N - 1 - k - phase + 1e-9) / s))))
    if k + phase < -1e-9 or k + phase > N - 1 + 1e-9:
        return 1, 0
    return 0, M - 1


@njit(cache=True, nogil=True, inline="always")
def _push(hull_t, hull_u, top, tx, ux):
    """Add (tx, ux) at the near end of an upper convex chain; returns the new top."""
    while top >= 2 and (hull_u[top - 1] - ux) * (hull_t[top - 2] - tx) <= (hull_u[top - 2] - ux) * (hull_t[top - 1] - tx):
        top -= 1
    hull_t[top] = tx
    hull_u[top] = ux
    return top + 1


@njit(cache=True, nogil=True, inline="always")
def _query_heights(A, G, r0, w, c, step, drop):
    """Query heights of the cells above (qu) and below (qd) a line passing row
    r0 + w at column c (see ``_line_samples``); on a cell centre (w = 0) that
    cell is above the line and r0 - 1 below."""
    za = A[r0, c]
    if w == 0.0:
        qu = za - drop
        qd = A[r0 - 1, c] + G[r0 - 1, c] * step - drop if r0 >= 1 else np.nan
    else:
        qu = A[r0 + 1, c] + G[r0 + 1, c] * step * (w - 1.0) - drop
        qd = za + G[r0, c] * step * w - drop
    return qu, qd


@njit(cache=True, nogil=True, inline="always")
def _put_cell(H, r, c, h0, h1, zc, w):
    """The far field of the cell (r, c) a fraction w of the way from the line
    with tangent h0 to the next one (h1): ``_between_lines``, -inf where
    neither line knows anything, NaN at nodata (zc NaN: the cell's height or
    its query height).  No cell where r < 0."""
    if r < 0:
        return
    if math.isnan(zc):
        H[r, c] = np.nan
        return
    h = _between_lines(h0, h1, w)
    H[r, c] = -np.inf if math.isnan(h) else h


@njit(cache=True, nogil=True, inline="always")
def _column_step(k, c, fl, wt, h_r, h_c):
    """Metres along line k from column c to the next: the step of the row
    nearer the line there (h_r[row] * h_c[col], see ``sweep``)."""
    return h_r[k + fl[c] + (1 if wt[c] >= 0.5 else 0)] * h_c[c]


@njit(cache=True, nogil=True)
def _sweep_line_unlimited(A, k, phase, s, fl, wt, xf, xk, h_r, h_c, mn_row, mn_col, inv_re,
                          G, lat, near, up, prev_up, cr, cw, cells, H, hull_t, hull_u):
    """``_line_samples`` and ``_sweep_one_line`` in one backward pass, for an
    unlimited radius and near >= 1, and (if ``cells``) the cells between this
    line and the previous one (whose tangents are ``prev_up``).

    The line is generated from its far end, each sample joining the hull as
    it is made; distances run negative from there (only differences and the
    t_x / R term enter, so the origin is free).  Column c is answered after
    column c + near has joined, from query heights made at that moment by a
    second cursor ``near`` columns behind: the cell above the line into
    ``up`` (for the next line), the cell below straight into H.
    """
    N, M = A.shape
    c_lo, c_hi = _line_columns(k, phase, s, N, M)
    if c_lo > c_hi:
        up[:] = np.nan
    else:
        up[:c_lo] = np.nan
        up[c_hi + 1:] = np.nan
    if cells:
        # cells that only the previous line serves: this one has left the grid
        # past the last row there
        p_lo, p_hi = _line_columns(k - 1, phase, s, N, M)
        for c in range(max(p_lo, c_hi + 1 if c_lo <= c_hi else p_lo), p_hi + 1):
            r = k - 1 + cr[c]
            if r < N:
                _put_cell(H, r, c, prev_up[c], np.nan, A[r, c], cw[c])
    if c_lo > c_hi:
        return
    # the last `near` columns see nothing in their far field
    cq = c_hi
    tq = 0.0
    while cq >= c_lo and cq > c_hi - near:
        r0 = k + fl[cq]
        w = wt[cq]
        qu, qd = _query_heights(A, G, r0, w, cq, 0.0, 0.0)
        up[cq] = np.nan if math.isnan(qu) else -np.inf
        if cells:
            _put_cell(H, k - 1 + cr[cq], cq, prev_up[cq], -np.inf, qd, cw[cq])
        cq -= 1
        if cq >= c_lo:
            tq -= _column_step(k, cq, fl, wt, h_r, h_c)
    top = 0
    iu = 0
    idn = 0
    t = 0.0
    for c in range(c_hi, c_lo - 1, -1):
        r0 = k + fl[c]
        w = wt[c]
        ri = r0 + 1 if w >= 0.5 else r0
        if xk[c] and r0 + 1 <= N - 1:
            # the row grid line crossed between columns c and c + 1
            f = xf[c]
            te = t + f * h_r[ri] * h_c[c]
            ze = _grid_line_height(A[r0 + 1, c], A[r0 + 1, c + 1], f)
            if not math.isnan(ze):
                top = _push(hull_t, hull_u, top, te, ze - 0.5 * te * te * inv_re)
        za = A[r0, c]
        if w == 0.0:
            z = za
        else:
            z = _grid_line_height(za, A[r0 + 1, c], w)
        if not math.isnan(z):
            top = _push(hull_t, hull_u, top, t, z - 0.5 * t * t * inv_re)
        if cq >= c_lo and cq == c - near:
            r0q = k + fl[cq]
            wq = wt[cq]
            riq = r0q + 1 if wq >= 0.5 else r0q
            qu, qd = _query_heights(A, G, r0q, wq, cq, lat * mn_row[riq] * mn_col[cq],
                                    0.5 * tq * tq * inv_re)
            up[cq], iu = _far_tangent(hull_t, hull_u, top, iu, tq, qu, inv_re)
            if cells:
                hd, idn = _far_tangent(hull_t, hull_u, top, idn, tq, qd, inv_re)
                _put_cell(H, k - 1 + cr[cq], cq, prev_up[cq], hd, qd, cw[cq])
            cq -= 1
            if cq >= c_lo:
                tq -= _column_step(k, cq, fl, wt, h_r, h_c)
        if c > c_lo:
            t -= _column_step(k, c - 1, fl, wt, h_r, h_c)


@njit(cache=True, nogil=True)
def _sweep_one_line(n, first, last, pos, zs, ts, tc, qu, qd, near, W, c0, inv_re, up, dn,
                    hull_t, hull_u):
    """Far-field horizon tangents of the two cells beside every column of a line
    from its samples (``_line_samples``): the general case, used with a finite
    radius (the unlimited one is ``_sweep_line_unlimited``, in one pass).

    The far field of column c is every sample of the line at pos >= c + near
    (and <= c + W with a window); the near field in front of it is marched
    along the cell's own ray (``_near_horizon``).  Backward pass: upper convex
    hull of the samples ahead (Dozier et al. 1981); column c is answered just
    before the first sample below c + near joins it, by a short walk from the
    previous answer.  With a window the hull is restarted at block boundaries
    (blocks of W - near columns, aligned on global columns so that tiles
    agree) and the rest of the window, a prefix of the next block, is answered
    by a forward hull and a walk.  Earth curvature enters as t_x / R.
    ``up[c]`` / ``dn[c]``: the cells at ceil(row) and ceil(row) - 1 (NaN: no
    cell, -inf: nothing in the far field).
    """
    L = W - near  # far-field length in columns (W > 0 only)
    # the far field starts at pos >= c + near (near >= 1), pos > c (near = 0)
    edge = near - 1e-9 if near > 0 else 1e-9
    M = up.shape[0]
    up[:max(first, 0)] = np.nan
    dn[:max(first, 0)] = np.nan
    up[last + 1:] = np.nan
    dn[last + 1:] = np.nan
    if first > last:
        return
    if W > 0 and L < 1:
        for c in range(first, last + 1):
            up[c] = -np.inf if not math.isnan(qu[c]) else np.nan
            dn[c] = -np.inf if not math.isnan(qd[c]) else np.nan
        return
    top = 0
    block = -1
    qc = last          # next column to answer
    iu = 0
    idn = 0
    for j in range(n - 1, -2, -1):
        pj = pos[j] if j >= 0 else -1e300
        # answer the columns whose far field starts above this sample
        while qc >= first and pj < qc + edge:
            tx = tc[qc]
            # with a window, only this block's samples count; none yet when the
            # far field starts in a lower block
            avail = 0 if W > 0 and (qc + near + c0) // L != block else top
            up[qc], iu = _far_tangent(hull_t, hull_u, avail, iu, tx, qu[qc], inv_re)
            dn[qc], idn = _far_tangent(hull_t, hull_u, avail, idn, tx, qd[qc], inv_re)
            qc -= 1
        if j < 0:
            break
        ux = zs[j]
        if math.isnan(ux):
            continue
        if W > 0:
            b = int(math.floor(pj + c0)) // L
            if b != block:
                top = 0
                block = b
        top = _push(hull_t, hull_u, top, ts[j], ux)
    if W <= 0:
        return
    # forward hull over the prefix of the next block: pos in [next_start, c + W],
    # answered by a walk from the previous column's tangent
    m = 0
    block = -1
    j = 0
    fu = 0
    fd = 0
    for c in range(first, last + 1):
        b = (c + near + c0) // L
        if b != block:
            block = b
            m = 0
            fu = 0
            fd = 0
            start = (b + 1) * L - c0
            while j < n and pos[j] < start:
                j += 1
        while j < n and pos[j] <= c + W + 1e-9:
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
        tx = tc[c]
        for side in range(2):
            uq = qu[c] if side == 0 else qd[c]
            if math.isnan(uq):
                continue
            lo = _walk_tangent(hull_t, hull_u, m, min(fu if side == 0 else fd, m - 1), tx, uq)
            g = (hull_u[lo] - uq) / (hull_t[lo] - tx) + tx * inv_re
            if side == 0:
                fu = lo
                if not (g <= up[c]):
                    up[c] = g
            else:
                fd = lo
                if not (g <= dn[c]):
                    dn[c] = g


@njit(cache=True, parallel=True, error_model="numpy")
def near_field(Z, nr0, nc0, nr1, nc1, nw, nf2, nif, step, inv_re, has_nan, H):
    """Raise every cell's horizon tangent H to that of its near field: its own ray.

    The ray from a cell centre crosses the grid lines at the same offsets
    from every cell of the tile, so the samples are a pattern made once per
    direction (``horizons.near_pattern``, offsets in the tile's own frame):
    sample j interpolates, with weight nw[j], between cells (r + nr0, c + nc0)
    and (r + nr1, c + nc1), nf column steps of the sweep away (nif = 1 / nf,
    nf2 = nf^2); one such step is ``step[r]`` metres.  These are the grid-line
    crossings a sweep line samples, so this is the exact near horizon of
    model.md section 4's surface.  Each sample is one pass over a row of
    cells, which vectorises (a plain loop where there is no nodata and no
    earth curvature).  Samples off the tile are skipped; NaN cells stay NaN.
    Run after ``sweep``, in place, so that the sweep never reads it back.
    """
    N, M = Z.shape
    nn = nr0.shape[0]
    plain = not has_nan and inv_re == 0.0
    for r in prange(N):
        zr = Z[r]
        out = H[r]
        kr = 0.5 * inv_re * step[r] * step[r]
        for j in range(nn):
            ra = r + nr0[j]
            rb = r + nr1[j]
            if ra < 0 or rb < 0 or ra > N - 1 or rb > N - 1:
                continue
            a0 = nc0[j]
            b0 = nc1[j]
            c0 = max(0, -a0, -b0)
            L = min(M, M - a0, M - b0) - c0
            if L <= 0:
                continue
            za = Z[ra, c0 + a0:c0 + a0 + L]
            zb = Z[rb, c0 + b0:c0 + b0 + L]
            zo = zr[c0:c0 + L]
            oo = out[c0:c0 + L]
            w = nw[j]
            fi = nif[j] / step[r]
            if plain:
                for c in range(L):
                    g = (za[c] + w * (zb[c] - za[c]) - zo[c]) * fi
                    oo[c] = max(oo[c], g)
            else:
                f2 = nf2[j] * kr
                for c in range(L):
                    g = (_grid_line_height(za[c], zb[c], w) - zo[c] - f2) * fi
                    if g > oo[c]:
                        oo[c] = g


@njit(cache=True, nogil=True, inline="always")
def _between_lines(h0, h1, w):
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
    if math.isnan(h1) or w < 1e-9:
        return h0
    if h0 == -np.inf or h1 == -np.inf:
        return -np.inf
    lin = h0 + w * (h1 - h0)
    harm = (1.0 - w) * min(h0, 0.0) + w * min(h1, 0.0)
    if h0 > 0.0 and h1 > 0.0:
        harm += h0 * h1 / ((1.0 - w) * h1 + w * h0)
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


@njit(cache=True, nogil=True, inline="always", error_model="numpy")
def _atan_pos(x):
    """atan(x) for x >= 0 to 3.2e-13, branch-free (selects) so that loops vectorise."""
    big = x > 1.0
    y = min(x, 1.0 / x)
    red = y > _TAN_PI_8
    y = (y - 1.0) / (y + 1.0) if red else y
    u = y * y
    a = y * (_A0 + u * (_A1 + u * (_A2 + u * (_A3 + u * (_A4 + u * (_A5 + u * (_A6 + u * _A7)))))))
    a = a + 0.25 * math.pi if red else a
    return HALF_PI - a if big else a


@njit(cache=True, parallel=True, error_model="numpy")
def radiance_from_tan(H, P, Q, C, sin_phi, cos_phi, weight, V, SV):
    """Add one sector of model.md eq. (section 2) from its horizon tangents H.

    cos(d) cos^2 T + sin(d)cos(eps) (pi/2 - T - sin T cos T), with
    T = max(Theta, 0, tangent plane), written with tan T only (one atan);
    SV gets sin(max(Theta, 0)) for the sky-view factor.  NaN cells (nodata)
    give NaN; the caller masks them.
    """
    N, M = P.shape
    for r in prange(N):
        h_row = H[r]
        p_row = P[r]
        q_row = Q[r]
        c_row = C[r]
        v_row = V[r]
        s_row = SV[r]
        for c in range(M):
            h = h_row[c]
            h = h if h > 0.0 else 0.0  # also NaN / -inf: nothing above the horizontal
            cosd = c_row[c]
            g = p_row[c] * sin_phi + q_row[c] * cos_phi
            t = g if g > h else h
            c2 = 1.0 / (1.0 + t * t)
            v_row[c] += weight * (cosd * c2 - g * cosd * (HALF_PI - _atan_pos(t) - t * c2))
            s_row[c] += weight * (h / math.sqrt(1.0 + h * h))


@njit(cache=True, parallel=True)
def sweep(A, phase, s, h_r, h_c, mn_row, mn_col, W, c0, inv_re, kmin, nlines,
          G, lat, near, H, nchunk):
    """Horizon tangents of one azimuth over the whole (oriented) tile into H.

    Lines k = kmin .. kmin + nlines - 1 are swept in contiguous runs, one run
    per chunk; each pair of neighbouring lines then serves the cells between
    them (one per column) with their far field (beyond the first ``near``
    columns), blended from the two lines, each seen from the cell's own
    height carried to the line; no per-line buffer outlives two lines.  The
    near field is added afterwards (``near_field``).  H: -inf where nothing
    is known ahead, NaN at nodata cells.
    """
    N, M = A.shape
    per = (nlines - 1 + nchunk - 1) // nchunk
    fl = np.empty(M, dtype=np.int64)
    wt = np.empty(M)
    xf = np.empty(M)
    xk = np.empty(M, dtype=np.bool_)
    cr = np.empty(M, dtype=np.int64)
    cw = np.empty(M)
    _column_table(phase, s, M, fl, wt, xf, xk, cr, cw)
    # one pass per line; a single oriented row has cells beside no line,
    # which only the general path's cell loop visits
    fused = W <= 0 and near >= 1 and N >= 2
    for ch in prange(nchunk):
        lo = ch * per
        hi = min(lo + per, nlines - 1)
        if lo >= hi:
            continue
        hull_t = np.empty(2 * M)
        hull_u = np.empty(2 * M)
        prev_up = np.empty(M)
        cur_up = np.empty(M)
        if fused:
            # the run's first line only feeds the next line's cells (the run
            # before this one writes the cells below it)
            for li in range(lo, hi + 1):
                prev_up, cur_up = cur_up, prev_up
                _sweep_line_unlimited(A, kmin + li, phase, s, fl, wt, xf, xk, h_r, h_c, mn_row,
                                      mn_col, inv_re, G, lat, near, cur_up, prev_up, cr, cw,
                                      li > lo, H, hull_t, hull_u)
            continue
        pos = np.empty(2 * M)
        ts = np.empty(2 * M)
        zs = np.empty(2 * M)
        tc = np.empty(M)
        qu = np.empty(M)
        qd = np.empty(M)
        prev_dn = np.empty(M)
        cur_dn = np.empty(M)
        for li in range(lo, hi + 1):
            prev_up, cur_up = cur_up, prev_up
            prev_dn, cur_dn = cur_dn, prev_dn
            k = kmin + li
            n, first, last = _line_samples(A, k, phase, s, fl, wt, xf, xk, h_r, h_c,
                                           mn_row, mn_col, inv_re, pos, ts, zs, tc, qu, qd,
                                           G, lat)
            _sweep_one_line(n, first, last, pos, zs, ts, tc, qu, qd, near, W, c0, inv_re,
                            cur_up, cur_dn, hull_t, hull_u)
            if li == lo:
                continue
            # the cells between lines k - 1 and k
            c_lo = 0
            c_hi = M - 1
            if s > 0.0:
                # cells with 0 <= ceil(k - 1 + phase + s c) <= N - 1
                c_lo = max(0, int(math.floor((-k - phase) / s)))
                c_hi = min(M - 1, int(math.ceil((N - k - phase) / s)))
            for c in range(c_lo, c_hi + 1):
                r = k - 1 + cr[c]
                if 0 <= r < N:
                    _put_cell(H, r, c, prev_up[c], cur_dn[c], A[r, c], cw[c])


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
