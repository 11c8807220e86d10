"""The line sweep of one direction: far-field horizon tangents (method.html section 4).

Lines k = first .. first + count - 1 of a :class:`core.horizon.direction.Direction`
are swept in contiguous runs, one run per chunk of a parallel loop.  Each
line's samples (``lines.column_samples``) go into one upper convex hull
(``hull``); each column's two neighbouring cells ask it for their far-field
tangent from their query heights (``lines.queries_at``); each pair of
neighbouring lines then serves the cells between them, blended
(``blend.put_cell``, method §4.5).  No per-line buffer outlives two lines.

Two query strategies share that generator and hull:

* unlimited radius (:func:`_sweep_line_unlimited`): one backward pass per
  line, each sample joining the hull as it is made, each column answered once
  the samples ``near`` columns ahead of it have joined (method §4.2);
* windowed (finite radius, :func:`_sweep_line_windowed`): the same one pass,
  with the hull restarted at block boundaries; each block's columns are
  finished, when the pass leaves the block, by a forward hull over the
  block ahead, asked only where a bound says it may raise them (method §4.6).
  A single oriented row, or a window no longer than the near field, takes the
  general stored path (:func:`_run_stored`).

:func:`strategy` chooses in Python and :func:`sweep` takes the choice as a
literal, so that a first run compiles only the path it takes.

The near field (each cell's own ray) is added afterwards (``near_field``,
method §4.4).  Tangents: -inf where nothing is known ahead, NaN at nodata.
"""
import math

import numpy as np
from numba import njit, prange, types
from numba.extending import overload

from ..horizon.direction import Columns, Direction, Lines, Steps, Surface
from ..tolerances import BEFORE_EVERY_COLUMN, ON_GRID_LINE
from .blend import put_cell
from .hull import Hull, push_far, push_near, tangent
from .indexing import at
from .lines import cell_columns, gather_columns, line_columns, line_samples
from .records import Answers, LineColumns, LinePair, LineSamples, Tangents
from .window import backward_push, backward_top, forward_window


UNLIMITED, WINDOWED, STORED = 0, 1, 2


def strategy(lines, n_rows):
    """Which sweep serves a direction of these :class:`Lines` over an oriented tile of
    ``n_rows`` rows: one pass per line, unlimited or windowed (a window with a far field
    after the near one), else the general stored path (a single oriented row has cells
    beside no line, which only the stored path's cell loop visits; a window no longer than
    the near field has no far field).  Chosen in Python, so that a run compiles only the
    kernel it calls (method §4.7)."""
    if lines.near >= 1 and n_rows >= 2 and (lines.window <= 0 or lines.window - lines.near >= 1):
        return UNLIMITED if lines.window <= 0 else WINDOWED
    return STORED


@njit(cache=True, nogil=True, parallel=True)
def sweep(d, H, nchunk, strategy):
    """Far-field horizon tangents of direction ``d`` into H (the oriented view of the tile),
    by ``strategy`` (:func:`strategy`; typed as a literal, so that only its path is compiled,
    method §4.7) over ``nchunk`` runs of lines."""
    # a parallel loop's body takes arrays and scalars only: the records are
    # taken apart here and made again in each chunk
    heights, gradient, inv_re = d.surface
    phase, slope, first, count, window, near, block_origin = d.lines
    row, frac, crossing, crosses, cell_row, cell_frac = d.columns
    along_row, along_col, across = d.steps
    per = (count - 1 + nchunk - 1) // nchunk
    for ch in prange(nchunk):
        lo = ch * per
        hi = min(lo + per, count - 1)
        if lo >= hi:
            continue
        chunk = Direction(Surface(heights, gradient, inv_re),
                          Lines(phase, slope, first, count, window, near, block_origin),
                          Columns(row, frac, crossing, crosses, cell_row, cell_frac),
                          Steps(along_row, along_col, across))
        run_lines(strategy, chunk, lo, hi, H)


def run_lines(strategy, d, lo, hi, H):
    """Lines first + lo .. first + hi of ``d`` by the run of ``strategy`` (a literal)."""


@overload(run_lines, jit_options={"cache": True, "nogil": True})
def _run_lines(strategy, d, lo, hi, H):
    if not isinstance(strategy, types.IntegerLiteral):
        return None
    run = {UNLIMITED: _run_unlimited, WINDOWED: _run_windowed,
           STORED: _run_stored}[strategy.literal_value]

    def impl(strategy, d, lo, hi, H):
        run(d, lo, hi, H)
    return impl


# -- unlimited radius: one backward pass per line ---------------------------------------------

@njit(cache=True, nogil=True, inline="always")
def _line_columns(n_cols):
    """Buffers of one line's gathered columns (``lines.gather_columns``)."""
    return LineColumns(np.empty(n_cols), np.empty(n_cols), np.empty(n_cols), np.empty(n_cols),
                       np.empty(n_cols), np.empty(n_cols), np.empty(n_cols))


@njit(cache=True, nogil=True)
def _run_unlimited(d, lo, hi, H):
    """Lines first + lo .. first + hi; the run's first line only feeds the next
    line's cells (the run before this one writes the cells below it)."""
    n_cols = d.surface.heights.shape[1]
    hull = Hull(np.empty(2 * n_cols), np.empty(2 * n_cols))
    cols = _line_columns(n_cols)
    prev_up = np.empty(n_cols)
    cur_up = np.empty(n_cols)
    for li in range(lo, hi + 1):
        prev_up, cur_up = cur_up, prev_up
        _sweep_line_unlimited(d, LinePair(d.lines.first + li, li > lo, cur_up, prev_up, H), hull,
                              cols)


@njit(cache=True, nogil=True)
def _sweep_line_unlimited(d, pair, hull, cols):
    """Line k = ``pair.k`` in one backward pass, and (if ``pair.serves``) the cells
    between it and the previous line (method §4.2).

    The line's columns are gathered first (``lines.gather_columns``: its samples and
    query heights, from its far end; distances run negative from there, and only
    differences and the t_q / R term enter, so the origin is free).  Then each sample
    joins the hull in that order, and column c is answered once column c + near has
    joined: the cell above the line into ``pair.up`` (for the next line), the cell
    below straight into the tangents.
    """
    first, last, cq = _begin_line(d, pair, cols)
    if first > last:
        return
    # the records taken apart once a line (see lines.samples_at)
    inv_re = d.surface.inv_re
    cell_row, cell_frac = d.columns.cell_row, d.columns.cell_frac
    k, serves, up_out, prev_up, tangents = pair
    ts, p_row, t_row, u_row, u_col, q_up, q_down = cols
    near = d.lines.near
    hull_t, hull_u = hull
    top = 0
    iu = 0
    idn = 0
    for c in range(last, first - 1, -1):
        i = at(c)
        if not math.isnan(u_row[i]):
            top = push_near(hull_t, hull_u, top, t_row[i], u_row[i])
        if not math.isnan(u_col[i]):
            top = push_near(hull_t, hull_u, top, ts[i], u_col[i])
        if cq >= first and cq == c - near:
            q = at(cq)
            tq, down = ts[q], q_down[q]
            up_out[q], iu = tangent(hull_t, hull_u, top, iu, tq, q_up[q], inv_re)
            if serves:
                h_down, idn = tangent(hull_t, hull_u, top, idn, tq, down, inv_re)
                put_cell(tangents, k - 1 + cell_row[q], cq, prev_up[q], h_down, down,
                         cell_frac[q])
            cq -= 1


@njit(cache=True, nogil=True, inline="always")
def _begin_line(d, pair, cols):
    """What both one-pass sweeps do first on line k = ``pair.k``: its columns (first,
    last), NaN in ``pair.up`` off them, the cells only the previous line serves, its
    columns gathered into ``cols`` (``lines.gather_columns``) and its last ``near``
    columns, which see no far field.  Returns (first, last, the next column to answer)."""
    n_rows, n_cols = d.surface.heights.shape
    first, last = line_columns(pair.k, d.lines, n_rows, n_cols)
    up = pair.up
    for c in range(0, min(first, n_cols)):
        up[at(c)] = np.nan
    for c in range(max(last + 1, 0), n_cols):
        up[at(c)] = np.nan
    if pair.serves:
        _cells_past_line(d, pair, first, last)
    if first > last:
        return first, last, last
    gather_columns(d, pair.k, first, last, cols)
    return first, last, _columns_without_far_field(d, pair, first, last, cols)


@njit(cache=True, nogil=True)
def _cells_past_line(d, pair, first, last):
    """Cells that only the previous line serves: this one has left the grid past
    the last row there (or never entered it)."""
    heights = d.surface.heights
    cell_row, cell_frac = d.columns.cell_row, d.columns.cell_frac
    k, serves, up, prev_up, tangents = pair
    n_rows, n_cols = heights.shape
    p_first, p_last = line_columns(k - 1, d.lines, n_rows, n_cols)
    for c in range(max(p_first, last + 1 if first <= last else p_first), p_last + 1):
        r = k - 1 + cell_row[at(c)]
        if 0 <= r < n_rows:
            put_cell(tangents, r, c, prev_up[at(c)], np.nan, heights[at(r), at(c)],
                     cell_frac[at(c)])


@njit(cache=True, nogil=True)
def _columns_without_far_field(d, pair, first, last, cols):
    """The line's last ``near`` columns see nothing in their far field: -inf (NaN at
    nodata).  Returns the next column to answer."""
    cell_row, cell_frac = d.columns.cell_row, d.columns.cell_frac
    k, serves, up, prev_up, tangents = pair
    q_up, q_down = cols.up, cols.down
    cq = last
    while cq >= first and cq > last - d.lines.near:
        q = at(cq)
        up[q] = np.nan if math.isnan(q_up[q]) else -np.inf
        if serves:
            put_cell(tangents, k - 1 + cell_row[q], cq, prev_up[q], -np.inf, q_down[q],
                     cell_frac[q])
        cq -= 1
    return cq


# -- finite radius: one pass per line, block hulls --------------------------------------------

@njit(cache=True, nogil=True)
def _run_windowed(d, lo, hi, H):
    """Lines first + lo .. first + hi, each in one backward pass with a window
    (the run's first line only feeds the next line's cells)."""
    n_cols = d.surface.heights.shape[1]
    size = 2 * n_cols + 2
    forward = Hull(np.empty(size), np.empty(size))
    hull = Hull(np.empty(size), np.empty(size))
    cols = _line_columns(n_cols)
    answers = Answers(np.empty(n_cols), np.empty(n_cols))
    prev_up = np.empty(n_cols)
    cur_up = np.empty(n_cols)
    for li in range(lo, hi + 1):
        prev_up, cur_up = cur_up, prev_up
        _sweep_line_windowed(d, LinePair(d.lines.first + li, li > lo, cur_up, prev_up, H), hull,
                             forward, cols, answers)


@njit(cache=True, nogil=True)
def _sweep_line_windowed(d, pair, hull, forward, cols, answers):
    """Line k = ``pair.k`` in one backward pass with a window of ``d.lines.window``
    columns, and (if ``pair.serves``) the cells between it and the previous line
    (method §4.6).

    As in the unlimited pass, the line's columns are gathered first, the samples
    join the hull in that order and column c is asked once column c + near has
    joined; the hull restarts at blocks of window - near columns (aligned on
    global columns, so that tiles agree) and answers the part of c's window
    inside its own block.  The rest,
    a prefix of the block ahead (its gathered columns), is added as the pass
    leaves the block (:func:`_finish_block`)."""
    first, last, cq = _begin_line(d, pair, cols)
    if first > last:
        return
    near, length, origin = d.lines.near, d.lines.window - d.lines.near, d.lines.block_origin
    # the records taken apart once a line (see lines.samples_at)
    inv_re = d.surface.inv_re
    hull_t, hull_u = hull
    ts, p_row, t_row, u_row, u_col, q_up, q_down = cols
    a_hup, a_hdown = answers
    top = iu = idn = 0
    block_start = last + 1    # the first column of the block being made
    umax = -np.inf
    behind = (0, -1, -np.inf)  # the block ahead: its columns, their samples' highest u
    asked = cq                # columns asked since the block began: cq + 1 .. asked
    for c in range(last, first - 1, -1):
        if c < block_start:
            # a new block: the one just left becomes the block ahead
            _finish_block(d, pair, forward, cols, answers, (cq + 1, asked), behind)
            behind = (block_start, min(last, block_start + length - 1), umax)
            block_start = ((c + origin) // length) * length - origin
            asked = cq
            umax, top = -np.inf, 0
        i = at(c)
        if not math.isnan(u_row[i]):
            top = push_near(hull_t, hull_u, top, t_row[i], u_row[i])
            umax = max(umax, u_row[i])
        if not math.isnan(u_col[i]):
            top = push_near(hull_t, hull_u, top, ts[i], u_col[i])
            umax = max(umax, u_col[i])
        if cq >= first and cq == c - near:
            q = at(cq)
            a_hup[q], iu = tangent(hull_t, hull_u, top, iu, ts[q], q_up[q], inv_re)
            a_hdown[q], idn = tangent(hull_t, hull_u, top, idn, ts[q], q_down[q], inv_re)
            cq -= 1
    _finish_block(d, pair, forward, cols, answers, (cq + 1, asked), behind)


@njit(cache=True, nogil=True)
def _finish_block(d, pair, forward, line, answers, cols, behind):
    """Columns cols[0] .. cols[1] of ``line`` (its gathered columns), asked in one
    block, raised by the block ahead's samples up to c + window (method §4.6), then
    handed on: the cell above the line into ``pair.up``, the one below into the
    tangents.

    Those samples (``behind``: the block's first and last column, and their highest
    u) join a forward hull from their near end as the columns go forward, only as
    far as a cell asks: seen from a cell they rise no more steeply than a bound
    (:func:`_may_rise`), and where that does not pass the block's own tangent the
    hull is not asked (nor made)."""
    hull_t, hull_u = forward
    a_t, p_row, t_row, u_row, u_col, a_up, a_down = line
    a_hup, a_hdown = answers
    k, serves, up_out, prev_up, tangents = pair
    cell_row, cell_frac = d.columns.cell_row, d.columns.cell_frac
    b0, b1, umax = behind
    inv_re = d.surface.inv_re
    window_end = d.lines.window + ON_GRID_LINE
    bound = _block_bound(line, b0, b1, umax)
    top = iu = idn = 0
    j, row_next = b0, False   # the next sample to join: column j's, or its row crossing's
    for c in range(cols[0], cols[1] + 1):
        tq, up, down, h_up, h_down = a_t[c], a_up[c], a_down[c], a_hup[c], a_hdown[c]
        ask_up = _may_rise(bound, tq, up, h_up, inv_re)
        ask_down = serves and _may_rise(bound, tq, down, h_down, inv_re)
        if ask_up or ask_down:
            reach = c + window_end
            while j <= b1:
                if row_next:
                    if not math.isnan(u_row[j]):
                        if p_row[j] > reach:
                            break
                        top = push_far(hull_t, hull_u, top, t_row[j], u_row[j])
                    j += 1
                elif not math.isnan(u_col[j]):
                    if j > reach:
                        break
                    top = push_far(hull_t, hull_u, top, a_t[j], u_col[j])
                row_next = not row_next
            if ask_up:
                h, iu = tangent(hull_t, hull_u, top, iu, tq, up, inv_re)
                h_up = h_up if h <= h_up else h
            if ask_down:
                h, idn = tangent(hull_t, hull_u, top, idn, tq, down, inv_re)
                h_down = h_down if h <= h_down else h
        up_out[c] = h_up
        if serves:
            put_cell(tangents, k - 1 + cell_row[c], c, prev_up[c], h_down, down, cell_frac[c])


@njit(cache=True, nogil=True, inline="always")
def _block_bound(line, b0, b1, umax):
    """(umax, t of the block's nearest sample, t of its farthest) for :func:`_may_rise`:
    the block of columns b0 .. b1 of ``line`` (a column's own sample is nearer than
    its row crossing); an empty block never rises."""
    ts, _, t_row, u_row, u_col, _, _ = line
    t_near = t_far = np.nan
    for j in range(b0, b1 + 1):
        if not math.isnan(u_col[j]):
            t_near = ts[j]
            break
        if not math.isnan(u_row[j]):
            t_near = t_row[j]
            break
    for j in range(b1, b0 - 1, -1):
        if not math.isnan(u_row[j]):
            t_far = t_row[j]
            break
        if not math.isnan(u_col[j]):
            t_far = ts[j]
            break
    if math.isnan(t_near):
        return -np.inf, 1.0, 1.0
    return umax, t_near, t_far


@njit(cache=True, nogil=True, inline="always")
def _may_rise(bound, tq, uq, h, inv_re):
    """Whether samples no higher than umax and no nearer than t_near (``bound``:
    umax, t_near, t_far) may raise tangent h of a query cell at (tq, uq): seen
    from it they rise no more steeply than (umax - uq) / (t_near - tq), or,
    where umax is below the cell, than over the farthest one's distance
    (division is monotone, so the bound holds in floating point too and a
    skip changes no bit).  An empty block (umax -inf) never does."""
    umax, t_near, t_far = bound
    reach = t_near if umax >= uq else t_far
    return not ((umax - uq) / (reach - tq) + tq * inv_re <= h)


# -- the general path: stored samples, block hulls, then a cell loop ----------------------------

@njit(cache=True, nogil=True)
def _run_stored(d, lo, hi, H):
    """Lines first + lo .. first + hi with stored samples; then the cells between
    each pair of them (the run's first line only feeds the next line's cells).
    Only a single oriented row, or a window no longer than the near field, takes it."""
    n_cols = d.surface.heights.shape[1]
    hull = Hull(np.empty(2 * n_cols), np.empty(2 * n_cols))
    line = LineSamples(np.empty(2 * n_cols), np.empty(2 * n_cols), np.empty(2 * n_cols),
                       np.empty(n_cols), np.empty(n_cols), np.empty(n_cols))
    prev = Tangents(np.empty(n_cols), np.empty(n_cols))
    cur = Tangents(np.empty(n_cols), np.empty(n_cols))
    for li in range(lo, hi + 1):
        prev, cur = cur, prev
        k = d.lines.first + li
        n, first, last = line_samples(d, k, line)
        _sweep_line_stored(d, line, n, first, last, cur, hull)
        if li > lo:
            _cells_between(d, k, prev.up, cur.down, H)


@njit(cache=True, nogil=True)
def _sweep_line_stored(d, line, n, first, last, tan, hull):
    """Far-field tangents ``tan`` of the two cells beside every column of a line
    from its stored samples, with a window of ``d.lines.window`` columns or none
    (method §4.6).  The far field of column c is every sample at pos >= c + near
    (and <= c + window).  ``tan.up[c]`` / ``tan.down[c]``: the cells at ceil(row)
    and ceil(row) - 1 (NaN: no cell, -inf: nothing in the far field)."""
    tan.up[:max(first, 0)] = np.nan
    tan.down[:max(first, 0)] = np.nan
    # a line may leave the grid before column 0 (last < -1): clear it all, or
    # the cells between it and the previous line would read another line's
    # (or an unwritten) tangent
    tan.up[max(last + 1, 0):] = np.nan
    tan.down[max(last + 1, 0):] = np.nan
    if first > last:
        return
    lines = d.lines
    if lines.window > 0 and lines.window - lines.near < 1:
        for c in range(first, last + 1):
            tan.up[c] = -np.inf if not math.isnan(line.query_up[c]) else np.nan
            tan.down[c] = -np.inf if not math.isnan(line.query_down[c]) else np.nan
        return
    _backward_blocks(lines, d.surface.inv_re, line, n, first, last, tan, hull)
    if lines.window > 0:
        _forward_windows(lines, d.surface.inv_re, line, n, first, last, tan, hull)


@njit(cache=True, nogil=True)
def _backward_blocks(lines, inv_re, line, n, first, last, tan, hull):
    """Backward pass: the hull of the samples ahead, restarted at block boundaries
    with a window (blocks of window - near columns, aligned on global columns
    so that tiles agree); column c is answered just before the first sample
    below c + near joins it, by a short walk from the previous answer."""
    # records taken apart once: a member read inside a loop costs a reference count
    pos, ts, us, query_t, query_up, query_down = line
    tan_up, tan_down = tan
    hull_t, hull_u = hull
    window, near, origin = lines.window, lines.near, lines.block_origin
    edge = near - ON_GRID_LINE if near > 0 else ON_GRID_LINE
    top = 0
    block = -1
    qc = last
    i_up = 0
    i_down = 0
    for j in range(n - 1, -2, -1):
        pj = pos[j] if j >= 0 else BEFORE_EVERY_COLUMN
        while qc >= first and pj < qc + edge:
            # with a window only this block's samples count; none yet when the
            # far field starts in a lower block
            avail = backward_top(top, block, qc, window, near, origin)
            tan_up[qc], i_up = tangent(hull_t, hull_u, avail, i_up, query_t[qc], query_up[qc],
                                       inv_re)
            tan_down[qc], i_down = tangent(hull_t, hull_u, avail, i_down, query_t[qc],
                                           query_down[qc], inv_re)
            qc -= 1
        if j < 0:
            break
        top, block = backward_push(hull_t, hull_u, top, block, pj, ts[j], us[j], window, near,
                                   origin)


@njit(cache=True, nogil=True)
def _forward_windows(lines, inv_re, line, n, first, last, tan, hull):
    """Forward pass: the rest of each column's window, a prefix of the next block
    (pos in [next block's start, c + window]), by a hull built from the near
    end and a walk from the previous column's tangent; raises ``tan``."""
    pos, ts, us, query_t, query_up, query_down = line
    tan_up, tan_down = tan
    hull_t, hull_u = hull
    window, near, origin = lines.window, lines.near, lines.block_origin
    m = 0
    block = -1
    j = 0
    i_up = 0
    i_down = 0
    for c in range(first, last + 1):
        m, block, j, restarted = forward_window(pos, ts, us, n, hull_t, hull_u, c, window, near,
                                                origin, m, block, j)
        if restarted:
            i_up = 0
            i_down = 0
        if m == 0:
            continue
        h_up, i_up = tangent(hull_t, hull_u, m, i_up, query_t[c], query_up[c], inv_re)
        h_down, i_down = tangent(hull_t, hull_u, m, i_down, query_t[c], query_down[c], inv_re)
        if not (h_up <= tan_up[c]):
            tan_up[c] = h_up
        if not (h_down <= tan_down[c]):
            tan_down[c] = h_down


@njit(cache=True, nogil=True)
def _cells_between(d, k, prev_up, cur_down, H):
    """The cells between lines k - 1 and k (method §4.5)."""
    heights = d.surface.heights
    cell_row = d.columns.cell_row
    cell_frac = d.columns.cell_frac
    n_rows, n_cols = heights.shape
    c_lo, c_hi = cell_columns(k, d.lines, n_rows, n_cols)
    for c in range(c_lo, c_hi + 1):
        r = k - 1 + cell_row[c]
        if 0 <= r < n_rows:
            put_cell(H, r, c, prev_up[c], cur_down[c], heights[r, c], cell_frac[c])
