"""The far field's kernels (method.html section 5.1): block extremes of a tile,
the hull vertices of one pyramid level's sweep, and their carry-down to the
fine cells.

A level's sweep uses the lines, samples and hull of the full-resolution sweep
(``lines.column_samples``, ``hull``) on the level's coarse grid, with the same
window logic as the windowed sweep (method §4.6): the far field of coarse
column c is every sample at pos in [c + near, c + window] (window 0: no end).
Each coarse cell is served by its nearest line, asking for the vertex that
sets the horizon from its query height (the middle of its block's extremes).  A
tie between two vertices goes to the nearer one, so that the vertex, not only
the tangent, is the same whatever the tile.
"""
import math

import numpy as np
from numba import njit, prange

from ..horizon.direction import Columns, Direction, Lines, Steps, Surface
from ..tolerances import BEFORE_EVERY_COLUMN, ON_GRID_LINE
from .hull import Hull, steeper, walk
from .lines import (PREFETCH_COLUMNS, column_samples, column_step, line_columns,
                    prefetch_ahead, store_sample)
from .records import FarVertices, LineQueries, LineSamples
from .window import backward_push, backward_top, forward_window


@njit(cache=True, nogil=True, parallel=True)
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


@njit(cache=True, nogil=True, parallel=True)
def far_vertices(d, query, v, nchunk):
    """The horizon-setting vertex of every coarse cell of one level and direction,
    seen from its query height (NaN: no query), into v (method §5.1); cells
    without a query or without a vertex in the level's reach are not written, so
    the caller fills v with "no vertex" (records.NO_VERTEX_DIST, height -inf) first."""
    # a parallel loop's body takes arrays and scalars only: records made again per chunk
    heights, gradient, inv_re = d.surface
    phase, slope, first, count, window, near, block_origin = d.lines
    row, frac, crossing, crosses, cell_row, cell_frac = d.columns
    along_row, along_col, across = d.steps
    dist, zv = v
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
        _vertex_run(chunk, query, FarVertices(dist, zv), lo, hi)


@njit(cache=True, nogil=True)
def _vertex_run(d, query, v, lo, hi):
    """Lines first + lo .. first + hi - 1: each serves its own cells."""
    n_cols = d.surface.heights.shape[1]
    back = Hull(np.empty(2 * n_cols), np.empty(2 * n_cols))
    fwd = Hull(np.empty(2 * n_cols), np.empty(2 * n_cols))
    line = LineSamples(np.empty(2 * n_cols), np.empty(2 * n_cols), np.empty(2 * n_cols),
                       np.empty(n_cols), np.empty(n_cols), np.empty(n_cols))
    lq = LineQueries(np.empty(n_cols, dtype=np.int64), np.empty(n_cols), np.empty(n_cols),
                     np.empty(n_cols), np.empty(n_cols))
    window = (d.lines.window, d.lines.near, d.lines.block_origin, d.surface.inv_re)
    for li in range(lo, hi):
        k = d.lines.first + li
        n, first, last = _level_samples(d, k, line)
        if first > last:
            continue
        _line_queries(d, k, (first, last, line.query_t), query, lq)
        samples = (line.pos, line.t, line.u, n, first, last)
        _backward(samples, window, lq, back)
        if window[0] > 0:
            _forward(samples, window, lq, fwd)
        _scatter(lq, first, last, window[3], v)


@njit(cache=True, nogil=True)
def _level_samples(d, k, line):
    """Line k's samples and its columns' distances, as ``lines.line_samples`` stores
    them but without the cell-height queries (a level asks from its own heights)."""
    n_rows, n_cols = d.surface.heights.shape
    first, last = line_columns(k, d.lines, n_rows, n_cols)
    pos, ts, us, query_t = line.pos, line.t, line.u, line.query_t
    t = 0.0
    n = 0
    for c in range(first, last + 1):
        if c + PREFETCH_COLUMNS <= last:
            prefetch_ahead(d.surface.heights, d.columns.row, k, c + PREFETCH_COLUMNS)
        query_t[c] = t
        p_row, t_row, u_row, u_col = column_samples(d, k, c, t)
        n = store_sample(pos, ts, us, n, c, t, u_col)
        n = store_sample(pos, ts, us, n, p_row, t_row, u_row)
        t += column_step(k, c, d.columns, d.steps)
    return n, first, last


@njit(cache=True, nogil=True)
def _line_queries(d, k, span, query, lq):
    """The cell line k serves at each column (the nearer of the two beside it; the
    level's NaN ring gives every cell a line nearer it inside the grid), its own
    distance along the ray and its query height."""
    first, last, query_t = span
    row, frac = d.columns.row, d.columns.frac
    along_row, along_col, across = d.steps.along_row, d.steps.along_col, d.steps.across
    slope = d.lines.slope
    rows, t, h, dist = lq.row, lq.t, lq.h, lq.dist
    for c in range(first, last + 1):
        if c + PREFETCH_COLUMNS <= last:
            prefetch_ahead(query, row, k, c + PREFETCH_COLUMNS)
        r0 = k + row[c]
        w = frac[c]
        up = 1 if w >= 0.5 else 0
        r = r0 + up
        rows[c] = r
        h[c] = query[r, c]
        # the cell centre's offset across the line moves it along the ray
        a = across[c]
        t[c] = query_t[c] + (up - w) * slope * a * a / (along_row[r] * along_col[c])
        dist[c] = np.nan


@njit(cache=True, nogil=True)
def _scatter(lq, first, last, inv_re, v):
    """A line's vertices into the level's arrays, heights back from the curvature
    drop along the line (kept in metres ahead of the cell from here on); a cell
    with no query or no vertex is not written (the caller's "no vertex" stays)."""
    rows, t_q, h, vd, vz = lq.row, lq.t, lq.h, lq.dist, lq.z
    dist, zv = v
    for c in range(first, last + 1):
        if math.isnan(h[c]) or math.isnan(vd[c]):
            continue
        r = rows[c]
        dist[r, c] = vd[c]
        zv[r, c] = vz[c] + 0.5 * (vd[c] + t_q[c]) ** 2 * inv_re


@njit(cache=True, nogil=True)
def _backward(samples, window, lq, hull):
    """The hull of the samples ahead, restarted at blocks of window - near columns
    with a window (aligned on global columns); column c answered once every
    sample at pos >= c + near has joined (as the windowed sweep, method §4.6)."""
    pos, ts, us, n, first, last = samples
    # records taken apart once: a member read inside a loop costs a reference count
    t_q, h, vd, vz = lq.t, lq.h, lq.dist, lq.z
    hull_t, hull_u = hull
    width, near, origin, inv_re = window
    edge = near - ON_GRID_LINE
    top = 0
    block = -1
    qc = last
    i = 0
    for j in range(n - 1, -2, -1):
        pj = pos[j] if j >= 0 else BEFORE_EVERY_COLUMN
        while qc >= first and pj < qc + edge:
            avail = backward_top(top, block, qc, width, near, origin)
            if avail > 0 and not math.isnan(h[qc]):
                tq = t_q[qc]
                i = _vertex(hull_t, hull_u, avail, 1, i, tq, h[qc] - 0.5 * tq * tq * inv_re)
                vd[qc] = hull_t[i] - tq
                vz[qc] = hull_u[i]
            qc -= 1
        if j < 0:
            break
        top, block = backward_push(hull_t, hull_u, top, block, pj, ts[j], us[j], width, near,
                                   origin)


@njit(cache=True, nogil=True)
def _forward(samples, window, lq, hull):
    """The rest of each column's window, a prefix of the next block, by a hull built
    from the near end (method §4.6); raises the vertex where steeper."""
    pos, ts, us, n, first, last = samples
    t_q, h, vd, vz = lq.t, lq.h, lq.dist, lq.z
    hull_t, hull_u = hull
    width, near, origin, inv_re = window
    m = 0
    block = -1
    j = 0
    i = 0
    for c in range(first, last + 1):
        m, block, j, restarted = forward_window(pos, ts, us, n, hull_t, hull_u, c, width, near,
                                                origin, m, block, j)
        if restarted:
            i = 0
        if m > 0 and not math.isnan(h[c]):
            tq = t_q[c]
            uq = h[c] - 0.5 * tq * tq * inv_re
            i = _vertex(hull_t, hull_u, m, -1, i, tq, uq)
            # raised where steeper than the backward pass's vertex (none: dist NaN)
            if not ((vz[c] - uq) / vd[c] >= (hull_u[i] - uq) / (hull_t[i] - tq)):
                vd[c] = hull_t[i] - tq
                vz[c] = hull_u[i]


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


@njit(cache=True, nogil=True, parallel=True, error_model="numpy")
def carry_down(z, H, v, where, dx_rows, ray):
    """Raise each fine cell's tangent H to that of its block's vertex seen from its
    own height and position along the ray (method §5.1).

    where = (block row of each row of z, its offset from the block centre in
    cells, the same for each column); v: per block, the vertex's distance
    ahead of the block centre and its height (no vertex: height -inf); ray =
    (dy, sin phi, cos phi, 1 / R).  NaN cells stay NaN.  A cell delta metres
    ahead of the block centre is D - delta from the vertex; 1 / (D - delta) =
    (1 + delta / D) / D to within (delta / D)^2 < 1 / (2 K^2), which keeps the
    loop free of divisions.
    """
    dist, zv = v
    block_row, off_row, block_col, off_col = where
    dy, sin_phi, cos_phi, inv_re = ray
    n, m = z.shape
    for i in prange(n):
        a = block_row[i]
        step = dx_rows[i] * sin_phi
        north = -off_row[i] * dy * cos_phi
        zi = z[i]
        hi = H[i]
        inv = 1.0 / dist[a]
        za = zv[a]
        da = dist[a]
        for j in range(m):
            b = block_col[j]
            delta = north + off_col[j] * step
            g = (za[b] - zi[j]) * inv[b] * (1.0 + delta * inv[b]) - 0.5 * (da[b] - delta) * inv_re
            if g > hi[j]:
                hi[j] = g


@njit(cache=True, nogil=True, parallel=True, error_model="numpy")
def carry_level(query, v, parent, where, ray):
    """Keep, per cell of a level, the better of its own vertex and its parent
    block's (the next coarser level's combined vertex), both seen from the cell's
    query height and centre (method §5.1): the fine cells then carry one vertex
    down, whatever the number of levels.

    v: the level's (dist, z), overwritten; parent: the coarser level's; where =
    (parent row of each row, the row's centre offset from the parent's centre
    in fine cells, the same for columns, fine-cell dx of each parent row); ray =
    (dy, sin phi, cos phi, 1 / R).  Equal tangents keep the cell's own vertex.
    """
    dist, zv = v
    pd, pz = parent
    p_row, off_row, p_col, off_col, dx_parent = where
    dy, sin_phi, cos_phi, inv_re = ray
    n, m = dist.shape
    for a in prange(n):
        A = p_row[a]
        north = -off_row[a] * dy * cos_phi
        step = dx_parent[A] * sin_phi
        for b in range(m):
            q = query[a, b]
            if math.isnan(q):
                continue
            B = p_col[b]
            D = pd[A, B] - (north + off_col[b] * step)
            g_up = (pz[A, B] - q) / D - 0.5 * D * inv_re
            d = dist[a, b]
            if g_up > (zv[a, b] - q) / d - 0.5 * d * inv_re:
                dist[a, b] = D
                zv[a, b] = pz[A, B]
