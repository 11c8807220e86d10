"""The grid-line surface along one sweep line (method.html sections 3, 4.1 and 4.3).

Line k of a direction (``core.horizon.direction``) passes the oriented row
``k + phase + s * column``.  Its heights are sampled where it crosses grid
lines: every column grid line, and every row grid line crossed between two
columns.  On grid lines the bilinear surface is linear, so these samples and
the straight segments between them carry every corner of the surface the line
passes, and an open plane gives exact horizons (method §3).  Heights are
reduced by the earth-curvature drop t^2 / 2R at the distance t along the line
(method §5; exact with the constant t_x / R added at query time).

:func:`column_samples` is the one sample generator of both sweeps; the
unlimited sweep walks it backward, the windowed one forward into arrays
(:func:`line_samples`).
"""
import math

import numpy as np
from numba import njit

from ..tolerances import ON_GRID_LINE
from .indexing import at, prefetch

# How many columns ahead of its cursor the gathering pass asks for the heights and gradient
# of the row its line reaches there (method §4.7); 16 was slower, 64 no faster.
PREFETCH_COLUMNS = 32


@njit(cache=True, nogil=True, inline="always")
def grid_line_height(za, zb, w):
    """Height a fraction w of the way from za to zb along a grid line, where the
    bilinear surface is linear; an unknown end (NaN) takes the other's height,
    so a line bridges a one-cell hole (method §3).  NaN only if both are unknown."""
    za1 = zb if math.isnan(za) else za
    zb1 = za if math.isnan(zb) else zb
    return za1 + w * (zb1 - za1)


@njit(cache=True, nogil=True, inline="always")
def curved(z, t, inv_re):
    """Height z at distance t reduced by the earth-curvature drop t^2 / 2R (method §5)."""
    return z - 0.5 * t * t * inv_re


@njit(cache=True, nogil=True, inline="always")
def line_columns(k, lines, n_rows, n_cols):
    """First and last column where line k is inside the grid
    (0 <= k + phase + s c <= n_rows - 1); first > last where it never is (method §4.1)."""
    s = lines.slope
    phase = lines.phase
    if s > 0.0:
        return (max(0, int(math.ceil((-k - phase - ON_GRID_LINE) / s))),
                min(n_cols - 1, int(math.floor((n_rows - 1 - k - phase + ON_GRID_LINE) / s))))
    if k + phase < -ON_GRID_LINE or k + phase > n_rows - 1 + ON_GRID_LINE:
        return 1, 0
    return 0, n_cols - 1


@njit(cache=True, nogil=True, inline="always")
def cell_columns(k, lines, n_rows, n_cols):
    """Columns that may hold a cell between lines k - 1 and k: those where
    0 <= ceil(k - 1 + phase + s c) <= n_rows - 1, with a column to spare (method §4.5)."""
    s = lines.slope
    if s > 0.0:
        return (max(0, int(math.floor((-k - lines.phase) / s))),
                min(n_cols - 1, int(math.ceil((n_rows - k - lines.phase) / s))))
    return 0, n_cols - 1


@njit(cache=True, nogil=True, inline="always")
def nearer_row(k, c, columns):
    """The oriented row nearer line k at column c (whose metres per step count there)."""
    return k + columns.row[c] + (1 if columns.frac[c] >= 0.5 else 0)


@njit(cache=True, nogil=True, inline="always")
def column_step(k, c, columns, steps):
    """Metres along line k from column c to the next (method §4.1)."""
    return steps.along_row[nearer_row(k, c, columns)] * steps.along_col[c]


@njit(cache=True, nogil=True, inline="always")
def column_samples(d, k, c, t):
    """The samples of line k at column c, t metres along it (method §3).

    Returns (pos, t_row, u_row, u_col): the row grid line crossed between
    columns c and c + 1 (also the last row, where the line leaves the grid)
    at position pos (in columns) and distance t_row, and the column crossing
    at distance t; heights u are reduced by the curvature drop.  u is NaN
    where unknown (nodata on both ends) and u_row also where there is no
    row crossing.  (:func:`samples_at` with the records taken apart.)
    """
    columns = d.columns
    return samples_at(d.surface.heights, d.surface.inv_re, columns.row, columns.frac,
                      columns.crossing, columns.crosses, d.steps.along_row, d.steps.along_col,
                      k, c, t)


@njit(cache=True, nogil=True, inline="always")
def step_at(row, frac, along_row, along_col, k, c):
    """:func:`column_step` from the record's arrays themselves."""
    return along_row[at(k + row[at(c)] + (1 if frac[at(c)] >= 0.5 else 0))] * along_col[at(c)]


@njit(cache=True, nogil=True, inline="always")
def samples_at(heights, inv_re, row, frac, crossing, crosses, along_row, along_col, k, c, t):
    """:func:`column_samples` from the records' arrays themselves: the sweeps' inner
    loops take the records apart once per line (a record's member read inside a loop
    costs a reference count, an atomic shared by the threads)."""
    r0, u_col = column_crossing(heights, inv_re, row, frac, k, c, t)
    if not crosses_row(heights, crosses, r0, c):
        return float(c), t, np.nan, u_col
    pos, te, u_row = row_crossing(heights, inv_re, crossing, r0, c, t,
                                  step_at(row, frac, along_row, along_col, k, c))
    return pos, te, u_row, u_col


@njit(cache=True, nogil=True, inline="always")
def column_crossing(heights, inv_re, row, frac, k, c, t):
    """Line k's sample on column grid line c, t metres along it: (the oriented row at
    or below it, its height reduced by the curvature drop; NaN where unknown)."""
    r0 = k + row[at(c)]
    w = frac[at(c)]
    za = heights[at(r0), at(c)]
    z = za if w == 0.0 else grid_line_height(za, heights[at(r0 + 1), at(c)], w)
    return r0, curved(z, t, inv_re)


@njit(cache=True, nogil=True, inline="always")
def crosses_row(heights, crosses, r0, c):
    """Whether the line crosses row grid line r0 + 1 between columns c and c + 1 (also
    the last row, where it leaves the grid)."""
    return crosses[at(c)] and r0 + 1 <= heights.shape[0] - 1


@njit(cache=True, nogil=True, inline="always")
def row_crossing(heights, inv_re, crossing, r0, c, t, step):
    """The sample where the line crosses row grid line r0 + 1 after column c (at t
    metres; ``step``: metres from column c to the next): (position in columns, distance,
    height reduced by the curvature drop; NaN where unknown)."""
    f = crossing[at(c)]
    te = t + f * step
    ze = grid_line_height(heights[at(r0 + 1), at(c)], heights[at(r0 + 1), at(c + 1)], f)
    return c + f, te, curved(ze, te, inv_re)


@njit(cache=True, nogil=True, inline="always")
def query_heights(d, k, c, t):
    """Query heights of the two cells beside line k at column c, t metres along it (method §4.3).

    The line passes between two cell centres there, the cells at ceil(row)
    (above) and one row below; each is seen from its own height carried
    along its own (Horn) tangent plane to the line.  On a plane that is the
    line's height, so planes stay exact; at a one-cell pit or mast it stays
    the cell's height.  On a cell centre (frac 0) that cell is above the
    line and the one a row lower below it.  Reduced by the curvature drop.
    (:func:`queries_at` with the records taken apart.)
    """
    return queries_at(d.surface.heights, d.surface.gradient, d.surface.inv_re, d.columns.row,
                      d.columns.frac, d.steps.across, k, c, t)


@njit(cache=True, nogil=True, inline="always")
def queries_at(heights, gradient, inv_re, row, frac, across, k, c, t):
    """:func:`query_heights` from the records' arrays themselves (see :func:`samples_at`)."""
    r0 = k + row[at(c)]
    w = frac[at(c)]
    step = across[at(c)]
    drop = 0.5 * t * t * inv_re
    za = heights[at(r0), at(c)]
    if w == 0.0:
        up = za - drop
        down = (heights[at(r0 - 1), at(c)] + gradient[at(r0 - 1), at(c)] * step - drop
                if r0 >= 1 else np.nan)
    else:
        up = heights[at(r0 + 1), at(c)] + gradient[at(r0 + 1), at(c)] * step * (w - 1.0) - drop
        down = za + gradient[at(r0), at(c)] * step * w - drop
    return up, down


@njit(cache=True, nogil=True, inline="always")
def prefetch_ahead(a, row, k, c):
    """Ask the processor for the cells of ``a`` that line k reaches at column c (its rows
    k + row[c] and the next): the gathering pass's, and a far-field level's, look ahead."""
    prefetch(a, k + row[at(c)] + 1, c)


@njit(cache=True, nogil=True)
def gather_columns(d, k, first, last, cols):
    """Line k's columns ``last`` down to ``first`` into ``cols`` (a LineColumns): the
    distance along the line from its far end, the samples (:func:`samples_at`) and the
    query heights (:func:`queries_at`).  The one pass over the heights; the hull pass
    then reads only these buffers.  It asks the processor for the row the line reaches
    ``PREFETCH_COLUMNS`` columns ahead (method §4.7)."""
    heights, gradient, inv_re = d.surface
    row, frac, crossing, crosses, _, _ = d.columns
    along_row, along_col, across = d.steps
    ts, p_row, t_row, u_row, u_col, up, down = cols
    t = 0.0
    step = 0.0
    for c in range(last, first - 1, -1):
        i = at(c)
        if c < last:
            step = step_at(row, frac, along_row, along_col, k, c)
            t -= step
        if c >= first + PREFETCH_COLUMNS:
            prefetch_ahead(heights, row, k, c - PREFETCH_COLUMNS)
            prefetch_ahead(gradient, row, k, c - PREFETCH_COLUMNS)
        ts[i] = t
        r0, u_col[i] = column_crossing(heights, inv_re, row, frac, k, c, t)
        if crosses_row(heights, crosses, r0, c):
            # the last column's step (to where the line leaves the grid) only where it crosses
            p_row[i], t_row[i], u_row[i] = row_crossing(
                heights, inv_re, crossing, r0, c, t,
                step if c < last else step_at(row, frac, along_row, along_col, k, c))
        else:
            u_row[i] = np.nan
        up[i], down[i] = queries_at(heights, gradient, inv_re, row, frac, across, k, c, t)


@njit(cache=True, nogil=True)
def line_samples(d, k, line):
    """Store line k's samples (:func:`column_samples`, in order of distance, unknown
    ones left out) and its columns' query distances and heights into ``line``.
    Returns (samples, first column, last column); none where first > last."""
    n_rows, n_cols = d.surface.heights.shape
    first, last = line_columns(k, d.lines, n_rows, n_cols)
    # taken apart once: a record's member read inside a loop costs a reference count
    pos, ts, us, query_t, query_up, query_down = line
    t = 0.0
    n = 0
    for c in range(first, last + 1):
        query_t[c] = t
        query_up[c], query_down[c] = query_heights(d, k, c, t)
        p_row, t_row, u_row, u_col = column_samples(d, k, c, t)
        n = store_sample(pos, ts, us, n, c, t, u_col)
        n = store_sample(pos, ts, us, n, p_row, t_row, u_row)
        t += column_step(k, c, d.columns, d.steps)
    return n, first, last


@njit(cache=True, nogil=True, inline="always")
def store_sample(pos, ts, us, n, p, t, u):
    """Sample n of the line, unless unknown (which no hull would take); returns the count."""
    if math.isnan(u):
        return n
    pos[n] = p
    ts[n] = t
    us[n] = u
    return n + 1
