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
from .lines import column_step, line_samples
from .records import FarQuery, FarVertices, LineSamples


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
    for li in range(lo, hi):
        k = d.lines.first + li
        n, first, last = line_samples(d, k, line)
        if first > last:
            continue
        _backward(d, k, (line, n, first, last), q, v, back)
        if d.lines.window > 0:
            _forward(d, k, (line, n, first, last), q, v, fwd)


@njit(cache=True, nogil=True)
def _backward(d, k, samples, q, v, hull):
    """The hull of the samples ahead, restarted at blocks of window - near columns
    with a window (aligned on global columns); column c answered once every
    sample at pos >= c + near has joined (as the windowed sweep, method §4.6)."""
    line, n, first, last = samples
    pos, ts, us = line.pos, line.t, line.u
    hull_t, hull_u = hull
    window, near, origin = d.lines.window, d.lines.near, d.lines.block_origin
    length = window - near
    edge = near - ON_GRID_LINE
    top = 0
    block = -1
    qc = last
    start = (0, 0)
    for j in range(n - 1, -2, -1):
        pj = pos[j] if j >= 0 else BEFORE_EVERY_COLUMN
        while qc >= first and pj < qc + edge:
            avail = top if window <= 0 or (qc + near + origin) // length == block else 0
            start = _serve_column(d, k, qc, line.query_t[qc], (hull_t, hull_u, avail, 1), start,
                                  q, v)
            qc -= 1
        if j < 0:
            break
        if window > 0:
            b = int(math.floor(pj + origin)) // length
            if b != block:
                top = 0
                block = b
        top = push_near(hull_t, hull_u, top, ts[j], us[j])


@njit(cache=True, nogil=True)
def _forward(d, k, samples, q, v, hull):
    """The rest of each column's window, a prefix of the next block, by a hull built
    from the near end (method §4.6); raises the vertices where steeper."""
    line, n, first, last = samples
    pos, ts, us = line.pos, line.t, line.u
    hull_t, hull_u = hull
    window, near, origin = d.lines.window, d.lines.near, d.lines.block_origin
    length = window - near
    m = 0
    block = -1
    j = 0
    start = (0, 0)
    for c in range(first, last + 1):
        b = (c + near + origin) // length
        if b != block:
            block = b
            m = 0
            start = (0, 0)
            begin = (b + 1) * length - origin
            while j < n and pos[j] < begin:
                j += 1
        while j < n and pos[j] <= c + window + ON_GRID_LINE:
            m = push_far(hull_t, hull_u, m, ts[j], us[j])
            j += 1
        if m > 0:
            start = _serve_column(d, k, c, line.query_t[c], (hull_t, hull_u, m, -1), start, q, v)


@njit(cache=True, nogil=True, inline="always")
def _served_rows(k, c, d):
    """The cells line k serves at column c: the nearer one of the two beside it and,
    at the grid's first or last row, the edge cell no line inside the grid is
    nearer.  Returns (row, second row or -1, the line's row there)."""
    n_rows = d.surface.heights.shape[0]
    r0 = k + d.columns.row[c]
    w = d.columns.frac[c]
    y = r0 + w
    if w < 0.5:
        extra = r0 + 1 if (w > 0.0 and r0 + 1 == n_rows - 1) else -1
        return r0, extra, y
    return r0 + 1, (0 if r0 == 0 else -1), y


@njit(cache=True, nogil=True)
def _serve_column(d, k, c, t_line, hull, start, q, v):
    """The vertices of the cells line k serves at column c from the hull
    ``(t, u, length, nearer)`` (nearer: +1 where the chain runs far to near, -1
    near to far).  Where ``nearer`` is +1 (the backward pass) the vertices are
    written, else raised where steeper.  Returns the walks' next starts."""
    ra, rb, y = _served_rows(k, c, d)
    h = column_step(k, c, d.columns, d.steps)
    a = d.steps.across[c]
    for r in (ra, rb):
        if r < 0:
            continue
        tq = t_line + (r - y) * d.lines.slope * a * a / h
        s_hi = _vertex(hull, start[0], tq, q.hi[r, c], d.surface.inv_re, v.dist_hi, v.z_hi, r, c)
        s_lo = _vertex(hull, start[1], tq, q.lo[r, c], d.surface.inv_re, v.dist_lo, v.z_lo, r, c)
        start = (s_hi, s_lo)
    return start


@njit(cache=True, nogil=True, inline="always")
def vertex_tan(dist, z_vertex, z, delta, inv_re):
    """Horizon tangent from height z, ``delta`` metres ahead of the block centre, to a
    vertex ``dist`` metres ahead of it (curvature drop from the cell, method §5)."""
    t = dist - delta
    if not (t > 0.0):
        return -np.inf
    return (z_vertex - z) / t - 0.5 * t * inv_re


@njit(cache=True, nogil=True, inline="always")
def _vertex(hull, start, tq, h, inv_re, dist, zv, r, c):
    """The vertex of steepest slope from (tq, h) into dist[r, c], zv[r, c]; the
    nearer of two equally steep.  Returns the walk's end (next start)."""
    hull_t, hull_u, top, nearer = hull
    if math.isnan(h):
        return start
    if top == 0:
        if nearer > 0:
            dist[r, c] = np.nan
        return start
    uq = h - 0.5 * tq * tq * inv_re
    i = walk(hull_t, hull_u, top, min(start, top - 1), tq, uq)
    j = i + nearer
    while 0 <= j < top and not steeper(tq, uq, hull_t[i], hull_u[i], hull_t[j], hull_u[j]):
        i = j
        j = i + nearer
    new_dist = hull_t[i] - tq
    new_z = hull_u[i] + 0.5 * hull_t[i] * hull_t[i] * inv_re
    if nearer < 0 and not math.isnan(dist[r, c]):
        if not (vertex_tan(new_dist, new_z, h, 0.0, inv_re)
                > vertex_tan(dist[r, c], zv[r, c], h, 0.0, inv_re)):
            return i
    dist[r, c] = new_dist
    zv[r, c] = new_z
    return i


@njit(cache=True, parallel=True, error_model="numpy")
def carry_down(z, H, v, where, dx_rows, ray):
    """Raise each fine cell's tangent H to the steeper of its block's two vertices
    seen from its own height and position along the ray (method §5.1).

    where = (dr, dc, f): cell (i, j) of z is in block ((i + dr) // f, (j + dc) // f)
    of v's arrays; ray = (dy, sin phi, cos phi, 1 / R).  NaN cells stay NaN.
    """
    dist_hi, z_hi, dist_lo, z_lo = v
    dr, dc, f = where
    dy, sin_phi, cos_phi, inv_re = ray
    n, m = z.shape
    half = 0.5 * (f - 1)
    for i in prange(n):
        a = (i + dr) // f
        north = -((i + dr) - a * f - half) * dy
        dx = dx_rows[i]
        for j in range(m):
            zf = z[i, j]
            if math.isnan(zf):
                continue
            b = (j + dc) // f
            delta = ((j + dc) - b * f - half) * dx * sin_phi + north * cos_phi
            best = H[i, j]
            if not math.isnan(dist_hi[a, b]):
                best = max(best, vertex_tan(dist_hi[a, b], z_hi[a, b], zf, delta, inv_re))
            if not math.isnan(dist_lo[a, b]):
                best = max(best, vertex_tan(dist_lo[a, b], z_lo[a, b], zf, delta, inv_re))
            H[i, j] = best
