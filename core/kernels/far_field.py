"""The far field's kernels (method.html section 5.1): block extremes of a tile,
the hull vertices of one pyramid level's sweep, and their carry-down to the
fine cells.

A level's sweep uses the lines, samples and hull of the full-resolution sweep
(``lines.line_samples``, ``hull``) on the level's coarse grid, with the same
window logic as the windowed sweep (method §4.6): the far field of coarse
column c is every sample at pos in [c + near, c + window] (window 0: no end).
Each coarse cell is served by its nearest line, asking for the vertex that
sets the horizon from the block's highest and from its lowest fine cell.  A
tie between two vertices goes to the nearer one, so that the vertex, not only
the tangent, is the same whatever the tile.
"""
import math

import numpy as np
from numba import njit, prange

from ..direction import Columns, Direction, Lines, Steps, Surface
from ..tolerances import BEFORE_EVERY_COLUMN, ON_GRID_LINE
from .hull import Hull, push_far, push_near, steeper, walk
from .lines import line_samples
from .records import FarQuery, FarVertices, LineQueries, LineSamples


@njit(cache=True, parallel=True)
def block_extremes(z, dr, dc, f, hi, lo):
    """Highest and lowest height of each f x f block of z into hi, lo (NaN ignored;
    NaN where a block has none).  Cell (i, j) of z lies in block
    ((i + dr) // f, (j + dc) // f): blocks aligned on the global grid."""
    n, m = z.shape
    for a in prange(hi.shape[0]):
        hi[a, :] = np.nan
        lo[a, :] = np.nan
        for i in range(max(0, a * f - dr), min(n, (a + 1) * f - dr)):
            for j in range(m):
                v = z[i, j]
                if math.isnan(v):
                    continue
                b = (j + dc) // f
                if not (v <= hi[a, b]):
                    hi[a, b] = v
                if not (v >= lo[a, b]):
                    lo[a, b] = v


@njit(cache=True, parallel=True)
def far_vertices(d, q, v, nchunk):
    """The horizon-setting vertices of one level and direction (method §5.1) into v."""
    # a parallel loop's body takes arrays and scalars only: records made again per chunk
    heights, gradient, inv_re = d.surface
    phase, slope, first, count, window, near, block_origin = d.lines
    row, frac, crossing, crosses, cell_row, cell_frac = d.columns
    along_row, along_col, across = d.steps
    q_hi, q_lo = q
    dist_hi, z_hi, dist_lo, z_lo = v
    per = (count + nchunk - 1) // nchunk
    for ch in prange(nchunk):
        lo = ch * per
        hi = min(lo + per, count)
        if lo >= hi:
            continue
        chunk = Direction(Surface(heights, gradient, inv_re),
                          Lines(phase, slope, first, count, window, near, block_origin),
                          Columns(row, frac, crossing, crosses, cell_row, cell_frac),
                          Steps(along_row, along_col, across))
        _vertex_run(chunk, FarQuery(q_hi, q_lo), FarVertices(dist_hi, z_hi, dist_lo, z_lo),
                    lo, hi)


@njit(cache=True, nogil=True)
def _vertex_run(d, q, v, lo, hi):
    """Lines first + lo .. first + hi - 1: each serves its own cells."""
    n_cols = d.surface.heights.shape[1]
    back = Hull(np.empty(2 * n_cols), np.empty(2 * n_cols))
    fwd = Hull(np.empty(2 * n_cols), np.empty(2 * n_cols))
    line = LineSamples(np.empty(2 * n_cols), np.empty(2 * n_cols), np.empty(2 * n_cols),
                       np.empty(n_cols), np.empty(n_cols), np.empty(n_cols))
    lq = LineQueries(np.empty(n_cols, dtype=np.int64), np.empty(n_cols), np.empty(n_cols),
                     np.empty(n_cols), np.empty(n_cols), np.empty(n_cols), np.empty(n_cols),
                     np.empty(n_cols))
    window = (d.lines.window, d.lines.near, d.lines.block_origin, d.surface.inv_re)
    for li in range(lo, hi):
        k = d.lines.first + li
        n, first, last = line_samples(d, k, line)
        if first > last:
            continue
        _line_queries(d, k, (first, last, line.query_t), q, lq)
        samples = (line.pos, line.t, line.u, n, first, last)
        _backward(samples, window, lq, back)
        if window[0] > 0:
            _forward(samples, window, lq, fwd)
        _scatter(lq, first, last, window[3], v)


@njit(cache=True, nogil=True)
def _line_queries(d, k, span, q, lq):
    """The cell line k serves at each column (the nearer of the two beside it; the
    level's NaN ring gives every cell a line nearer it inside the grid), its own
    distance along the ray and its block's highest / lowest fine heights."""
    first, last, query_t = span
    row, frac = d.columns.row, d.columns.frac
    along_row, along_col, across = d.steps.along_row, d.steps.along_col, d.steps.across
    slope = d.lines.slope
    q_hi, q_lo = q
    rows, t, hi, lo = lq.row, lq.t, lq.hi, lq.lo
    for c in range(first, last + 1):
        r0 = k + row[c]
        w = frac[c]
        up = 1 if w >= 0.5 else 0
        r = r0 + up
        rows[c] = r
        hi[c] = q_hi[r, c]
        lo[c] = q_lo[r, c]
        # the cell centre's offset across the line moves it along the ray
        a = across[c]
        t[c] = query_t[c] + (up - w) * slope * a * a / (along_row[r] * along_col[c])
        lq.dist_hi[c] = np.nan
        lq.dist_lo[c] = np.nan


@njit(cache=True, nogil=True)
def _scatter(lq, first, last, inv_re, v):
    """A line's vertices into the level's arrays, heights back from the curvature
    drop along the line (kept in metres ahead of the cell from here on)."""
    rows, t_q, h_hi = lq.row, lq.t, lq.hi
    vd_hi, vz_hi, vd_lo, vz_lo = lq.dist_hi, lq.z_hi, lq.dist_lo, lq.z_lo
    dist_hi, z_hi, dist_lo, z_lo = v
    for c in range(first, last + 1):
        r = rows[c]
        if math.isnan(h_hi[c]):
            continue
        t = t_q[c]
        dist_hi[r, c] = vd_hi[c]
        z_hi[r, c] = vz_hi[c] + 0.5 * (vd_hi[c] + t) ** 2 * inv_re
        dist_lo[r, c] = vd_lo[c]
        z_lo[r, c] = vz_lo[c] + 0.5 * (vd_lo[c] + t) ** 2 * inv_re


@njit(cache=True, nogil=True)
def _backward(samples, window, lq, hull):
    """The hull of the samples ahead, restarted at blocks of window - near columns
    with a window (aligned on global columns); column c answered once every
    sample at pos >= c + near has joined (as the windowed sweep, method §4.6)."""
    pos, ts, us, n, first, last = samples
    # records taken apart once: a member read inside a loop costs a reference count
    t_q, h_hi, h_lo = lq.t, lq.hi, lq.lo
    vd_hi, vz_hi, vd_lo, vz_lo = lq.dist_hi, lq.z_hi, lq.dist_lo, lq.z_lo
    hull_t, hull_u = hull
    width, near, origin, inv_re = window
    length = width - near
    edge = near - ON_GRID_LINE
    top = 0
    block = -1
    qc = last
    s_hi = 0
    s_lo = 0
    for j in range(n - 1, -2, -1):
        pj = pos[j] if j >= 0 else BEFORE_EVERY_COLUMN
        while qc >= first and pj < qc + edge:
            avail = top if width <= 0 or (qc + near + origin) // length == block else 0
            if avail > 0 and not math.isnan(h_hi[qc]):
                tq = t_q[qc]
                drop = 0.5 * tq * tq * inv_re
                s_hi = _vertex(hull_t, hull_u, avail, 1, s_hi, tq, h_hi[qc] - drop)
                s_lo = _vertex(hull_t, hull_u, avail, 1, s_lo, tq, h_lo[qc] - drop)
                vd_hi[qc] = hull_t[s_hi] - tq
                vz_hi[qc] = hull_u[s_hi]
                vd_lo[qc] = hull_t[s_lo] - tq
                vz_lo[qc] = hull_u[s_lo]
            qc -= 1
        if j < 0:
            break
        if width > 0:
            b = int(math.floor(pj + origin)) // length
            if b != block:
                top = 0
                block = b
        top = push_near(hull_t, hull_u, top, ts[j], us[j])


@njit(cache=True, nogil=True)
def _forward(samples, window, lq, hull):
    """The rest of each column's window, a prefix of the next block, by a hull built
    from the near end (method §4.6); raises the vertices where steeper."""
    pos, ts, us, n, first, last = samples
    t_q, h_hi, h_lo = lq.t, lq.hi, lq.lo
    vd_hi, vz_hi, vd_lo, vz_lo = lq.dist_hi, lq.z_hi, lq.dist_lo, lq.z_lo
    hull_t, hull_u = hull
    width, near, origin, inv_re = window
    length = width - near
    m = 0
    block = -1
    j = 0
    s_hi = 0
    s_lo = 0
    for c in range(first, last + 1):
        b = (c + near + origin) // length
        if b != block:
            block = b
            m = 0
            s_hi = 0
            s_lo = 0
            begin = (b + 1) * length - origin
            while j < n and pos[j] < begin:
                j += 1
        while j < n and pos[j] <= c + width + ON_GRID_LINE:
            m = push_far(hull_t, hull_u, m, ts[j], us[j])
            j += 1
        if m > 0 and not math.isnan(h_hi[c]):
            tq = t_q[c]
            drop = 0.5 * tq * tq * inv_re
            s_hi = _vertex(hull_t, hull_u, m, -1, s_hi, tq, h_hi[c] - drop)
            s_lo = _vertex(hull_t, hull_u, m, -1, s_lo, tq, h_lo[c] - drop)
            # raised where steeper than the backward pass's vertex (none: dist NaN)
            if not (_slope(vd_hi[c], vz_hi[c], h_hi[c] - drop)
                    >= _slope(hull_t[s_hi] - tq, hull_u[s_hi], h_hi[c] - drop)):
                vd_hi[c] = hull_t[s_hi] - tq
                vz_hi[c] = hull_u[s_hi]
            if not (_slope(vd_lo[c], vz_lo[c], h_lo[c] - drop)
                    >= _slope(hull_t[s_lo] - tq, hull_u[s_lo], h_lo[c] - drop)):
                vd_lo[c] = hull_t[s_lo] - tq
                vz_lo[c] = hull_u[s_lo]


@njit(cache=True, nogil=True, inline="always")
def _slope(dist, u, uq):
    """Slope from a query of reduced height uq to a vertex dist metres ahead (NaN: none)."""
    return (u - uq) / dist


@njit(cache=True, nogil=True, inline="always")
def _vertex(hull_t, hull_u, top, nearer, start, tq, uq):
    """Index of the vertex of steepest slope from (tq, uq) over the chain's first
    ``top`` vertices, walking from ``start``; of two equally steep the nearer
    (nearer: +1 where the chain runs far to near, -1 near to far), so that the
    vertex, not only the tangent, is the same whatever the tile."""
    i = walk(hull_t, hull_u, top, min(start, top - 1), tq, uq)
    j = i + nearer
    while 0 <= j < top and not steeper(tq, uq, hull_t[i], hull_u[i], hull_t[j], hull_u[j]):
        i = j
        j = i + nearer
    return i


@njit(cache=True, parallel=True, error_model="numpy")
def carry_down(z, H, v, where, dx_rows, ray):
    """Raise each fine cell's tangent H to the steeper of its block's two vertices
    seen from its own height and position along the ray (method §5.1).

    where = (block row of each row of z, its offset from the block centre in
    cells, the same for each column); v: per block,
    the vertex distances ahead of the block centre (a block with no vertex:
    height -inf); ray = (dy, sin phi, cos phi, 1 / R).  NaN cells stay NaN.
    A cell delta metres ahead of the block centre is D - delta from a vertex;
    1 / (D - delta) = (1 + delta / D) / D to within (delta / D)^2 < 1 / (2 K^2),
    which keeps the loop free of divisions.
    """
    dist_hi, z_hi, dist_lo, z_lo = v
    block_row, off_row, block_col, off_col = where
    dy, sin_phi, cos_phi, inv_re = ray
    n, m = z.shape
    for i in prange(n):
        a = block_row[i]
        step = dx_rows[i] * sin_phi
        north = -off_row[i] * dy * cos_phi
        zi = z[i]
        hi = H[i]
        d1, z1, d2, z2 = dist_hi[a], z_hi[a], dist_lo[a], z_lo[a]
        for j in range(m):
            b = block_col[j]
            delta = north + off_col[j] * step
            g1 = _tan_ahead(d1[b], z1[b], zi[j], delta, inv_re)
            g2 = _tan_ahead(d2[b], z2[b], zi[j], delta, inv_re)
            g = max(g1, g2)
            if g > hi[j]:
                hi[j] = g


@njit(cache=True, nogil=True, inline="always", error_model="numpy")
def _tan_ahead(dist, z_vertex, z, delta, inv_re):
    """Tangent from height z, delta metres ahead of the block centre, to a vertex
    dist metres ahead of it (curvature drop from the cell, method §5)."""
    inv = 1.0 / dist
    return (z_vertex - z) * inv * (1.0 + delta * inv) - 0.5 * (dist - delta) * inv_re
