"""Everything one sweep direction needs, computed once in plain Python
(method.html section 4.1: directions and lines).

A direction (azimuth phi) is swept in an *oriented* frame: the tile is
transposed and flipped so that the viewing direction steps +1 column per
sample and +s rows (0 <= s <= 1).  Sweep line k passes the oriented row
``k + phase + s * column``; lines are placed in the *global* raster's
coordinates, so that every tile of one raster uses the same lines and a tile
with a halo reproduces the untiled result cell for cell.

:func:`plan_direction` returns a :class:`DirectionPlan`: the orientation, the
line range and phase (:class:`Lines`), the column table (:class:`Columns`),
the metres of one step along and across the lines (:class:`Steps`) and the
near-field pattern of each cell's own ray (:class:`NearPattern`, method §4.4).
The records are named tuples of scalars and arrays, the form in which the
Numba kernels (``core/kernels``) take them.  Nothing here needs Numba.
"""
import math
from collections import namedtuple
from dataclasses import dataclass

import numpy as np

from ..tolerances import AXIS_SNAP, ON_GRID_LINE

# Sub-rays per sector for the mean / maximum sector values (method §2).
SUB_RAYS = 4
# Columns of each cell's own ray marched before the sweep lines take over
# (method §4.4).  Measured against the dense reference at 32 sectors (mean /
# p99 |dV|), Delft lidar 0, 4, 8, 16: 0.0108/0.096, 0.0026/0.013,
# 0.0025/0.0095, 0.0023/0.0090 (the 32-azimuth quadrature alone:
# 0.0021/0.0090); each column costs about 0.4 ns per cell and direction
# (vectorised), and the far field starts there.
NEAR_COLUMNS = 8

# A search radius of at most this many columns is marched directly: the near
# field (each cell's own ray over the grid-line crossings, method §4.4) reaches
# the whole radius and no sweep line runs (method §4.9).  Measured crossover
# against the windowed sweep: scripts/small_radius.py.
DIRECT_MARCH_COLUMNS = 256

# On a run of one tile (no halo to cut), an automatic radius spanning more than this many
# columns in every direction is searched to the raster's edges instead: the unlimited sweep
# then costs less than the windowed sweep or the direct march of that reach, and is exact
# (method §5).  Measured crossover of the direct march against the unlimited sweep:
# scripts/whole_search.py.
WHOLE_SEARCH_COLUMNS = 160

# The lines of one direction (method §4.1): line k passes the oriented row
# k + phase + slope * column; lines first .. first + count - 1 cover the tile.
# window: the far field's length in columns (0: unlimited, method §4.6); near:
# the columns of each cell's own ray (method §4.4); block_origin: the global
# oriented column of the tile's column 0, which aligns the window's blocks.
Lines = namedtuple("Lines", ["phase", "slope", "first", "count", "window", "near", "block_origin"])

# Where every line crosses column c, relative to its own number k (the same
# for all lines, method §4.1): it passes between oriented rows k + row[c] and
# k + row[c] + 1, a fraction frac[c] of the way (0 on a cell centre); before
# column c + 1 it crosses a row grid line if crosses[c], a fraction
# crossing[c] of a column step on.  The cell between lines k and k + 1 at
# column c is row k + cell_row[c], a fraction cell_frac[c] from line k.
Columns = namedtuple("Columns", ["row", "frac", "crossing", "crosses", "cell_row", "cell_frac"])

# Metres of one column step along a line at oriented (row, column):
# along_row[row] * along_col[column] (one of the two is all ones); across[c]:
# metres of one oriented row at column c, signed so that the gradient record
# of the heights gives the height change along it (method §4.3).
Steps = namedtuple("Steps", ["along_row", "along_col", "across"])

# The oriented heights, the gradient along the oriented rows (P or Q of the
# Horn normal, method §1) and the earth curvature 1 / R (0: flat, method §5).
Surface = namedtuple("Surface", ["heights", "gradient", "inv_re"])

# What the sweep kernel takes for one direction.
Direction = namedtuple("Direction", ["surface", "lines", "columns", "steps"])

# Samples of a cell's own ray (method §4.4), offsets in the tile's own frame:
# sample j interpolates, with weight[j], from cell (r + row_a[j], c + col_a[j])
# to (r + row_b[j], c + col_b[j]), at dist[j] column steps from the cell
# (dist2 = dist^2, inv_dist = 1 / dist).
NearPattern = namedtuple("NearPattern",
                         ["row_a", "col_a", "row_b", "col_b", "weight", "dist2", "inv_dist"])


def sector_azimuths(n_sectors):
    """Sector centres phi_i = (i + 1/2) 2 pi / Ns (radians, clockwise from north; method §2)."""
    return (np.arange(n_sectors) + 0.5) * (2.0 * math.pi / n_sectors)


def sub_ray_azimuths(phi, n_sectors, n_rays=SUB_RAYS):
    """``n_rays`` azimuths spread evenly across the sector centred on phi (method §2)."""
    width = 2.0 * math.pi / n_sectors
    return phi + ((np.arange(n_rays) + 0.5) / n_rays - 0.5) * width


class Orientation:
    """Transpose/flip that turns azimuth phi into +1 column, +s rows per sample (method §4.1)."""

    __slots__ = ("transpose", "flip_c", "flip_r", "s", "key")

    def __init__(self, phi, dx_ref, dy):
        dc = math.sin(phi) / dx_ref
        dr = -math.cos(phi) / dy
        # snap round-off so axis and diagonal directions give exact lines
        if abs(dc) < AXIS_SNAP:
            dc = 0.0
        if abs(dr) < AXIS_SNAP:
            dr = 0.0
        self.transpose = abs(dc) < abs(dr)
        if self.transpose:
            major, minor = dr, dc
        else:
            major, minor = dc, dr
        self.flip_c = major < 0
        self.flip_r = minor < 0
        s = abs(minor) / abs(major)
        self.s = 1.0 if abs(s - 1.0) < AXIS_SNAP else s
        self.key = (self.transpose, self.flip_c, self.flip_r)

    def offsets(self, dr, dc):
        """Oriented (row, column) offsets seen in the tile's own frame."""
        if self.flip_r:
            dr = -dr
        if self.flip_c:
            dc = -dc
        return (dc, dr) if self.transpose else (dr, dc)

    def flips(self, a):
        """An array already in this orientation's axis order, flipped as it is (a view)."""
        if self.flip_c:
            a = a[:, ::-1]
        if self.flip_r:
            a = a[::-1, :]
        return a

    def view(self, a):
        """The array seen in this orientation (a view, no copy)."""
        return self.flips(a.T if self.transpose else a)

    def oriented_shape(self, shape):
        return (shape[1], shape[0]) if self.transpose else tuple(shape)


def _near_samples(s, near):
    """(row_a, col_a, row_b, col_b, weight, distance) of each sample, oriented frame."""
    rows = []
    for i in range(1, near + 1):
        y0, y1 = s * (i - 1), s * i
        m = math.floor(y1 - ON_GRID_LINE)
        if s > 0 and m > math.floor(y0 + ON_GRID_LINE):
            f = (m - y0) / s
            if ON_GRID_LINE < f < 1.0 - ON_GRID_LINE:
                rows.append((m, i - 1, m, i, f, i - 1 + f))
        fl = math.floor(y1 + ON_GRID_LINE)
        w = y1 - fl
        if w < ON_GRID_LINE:
            rows.append((fl, i, fl, i, 0.0, float(i)))
        else:
            rows.append((fl, i, fl + 1, i, w, float(i)))
    return np.array(rows, dtype=np.float64).reshape(-1, 6)


def near_pattern(s, near):
    """Samples of a cell's own ray over its first ``near`` columns (oriented frame, method §4.4).

    For the ray row = r + s * i (0 <= s <= 1) at column c + i: where it crosses
    each column (between rows r + floor(s i) and the next) and, in between,
    each row grid line (between columns c + i - 1 and c + i), in order of
    distance.  Returns (nr0, nc0, nr1, nc1, weight, length^2, 1/length) with
    the length in column steps; :func:`plan_direction` turns the offsets into
    the tile's own frame (:meth:`Orientation.offsets`) for the near-field kernel.
    """
    a = _near_samples(s, near)
    ints = [np.ascontiguousarray(a[:, k], dtype=np.int64) for k in range(4)]
    f = a[:, 5]
    return (*ints, np.ascontiguousarray(a[:, 4]), f * f, 1.0 / f)


def column_table(phase, s, n_cols):
    """The :class:`Columns` record of lines with this phase and slope (method §4.1)."""
    c = np.arange(n_cols)
    u = phase + s * c
    row = np.floor(u + ON_GRID_LINE).astype(np.int64)
    frac = u - row
    frac[frac < ON_GRID_LINE] = 0.0
    between = frac > 0.0
    crossing = np.zeros(n_cols)
    crosses = np.zeros(n_cols, dtype=np.bool_)
    if s > 0.0 and n_cols > 1:
        f = (row[:-1] + 1 - u[:-1]) / s
        crosses[:-1] = ((np.floor(u[:-1] + s - ON_GRID_LINE).astype(np.int64) > row[:-1])
                        & (f > ON_GRID_LINE) & (f < 1.0 - ON_GRID_LINE))
        crossing[:-1] = np.where(crosses[:-1], f, 0.0)
    return Columns(row, frac, crossing, crosses, np.where(between, row + 1, row),
                   np.where(between, 1.0 - frac, 0.0))


def line_range(o, tile_shape, origin, shape):
    """(phase, first line, number of lines, global column of oriented column 0) (method §4.1).

    Global lines row = k + s * col become local rows k' + phase + s * col; the
    integer part of the offset only renumbers lines.  The lines first ..
    first + count - 1 reach every cell of the tile.
    """
    N, M = o.oriented_shape(tile_shape)
    GN, GM = o.oriented_shape(shape)
    r0, c0 = origin
    if o.transpose:
        r0, c0 = c0, r0
    block_origin = GM - (c0 + M) if o.flip_c else c0
    sc = o.s * block_origin
    phase = sc - math.floor(sc)
    first = int(math.floor(-phase - o.s * (M - 1))) - 1
    return phase, first, N + 1 - first, block_origin


def steps(o, geometry, tile_shape):
    """(:class:`Steps` without its sign, metres of a column step per tile row, per-line step).

    The near field works in the tile's own frame: a column step of the sweep
    is ``ray_step[row]`` metres there.  Along a line in the oriented frame it
    is along_row[row] * along_col[col]; one oriented row across it is across[col].
    """
    N, M = o.oriented_shape(tile_shape)
    g = geometry
    dx_rows = np.ascontiguousarray(g.dx_rows, dtype=np.float64)
    if o.transpose:
        ray_step = np.hypot(g.dy, o.s * dx_rows)
        across = np.ascontiguousarray(dx_rows[::-1] if o.flip_c else dx_rows)
        h_ref = math.hypot(g.dy, o.s * g.dx_ref)
        along = (np.ones(N), np.ascontiguousarray(ray_step[::-1] if o.flip_c else ray_step))
    else:
        ray_step = np.hypot(dx_rows, o.s * g.dy)
        across = np.full(M, g.dy)
        h_ref = math.hypot(g.dx_ref, o.s * g.dy)
        along = (np.ascontiguousarray(ray_step[::-1] if o.flip_r else ray_step), np.ones(M))
    return Steps(along[0], along[1], across), ray_step, h_ref


def search_method(radius, geometry):
    """How a sweep of search radius ``radius`` (metres, 0: unlimited) finds the horizons, in
    words for the log: the direct march where the radius spans at most DIRECT_MARCH_COLUMNS
    columns (method §4.9), the line sweep elsewhere.  A column step is longest on the
    diagonals, so a radius may span more columns along the axes than between them."""
    most = window_columns(radius, min(geometry.dx_ref, geometry.dy))  # along an axis
    least = window_columns(radius, math.hypot(geometry.dx_ref, geometry.dy))  # a diagonal
    if 0 < most <= DIRECT_MARCH_COLUMNS:
        return "direct march of each cell's ray"
    if 0 < least <= DIRECT_MARCH_COLUMNS:
        return (f"direct march where the radius spans at most {DIRECT_MARCH_COLUMNS} columns, "
                "line sweep in the other directions")
    return "line sweep"


def whole_search_pays(radius, geometry):
    """Whether, on a tile without halo, the unlimited sweep costs less than a search of
    ``radius`` metres in every direction: the radius spans more than WHOLE_SEARCH_COLUMNS
    columns even on the diagonals, where a column step is longest (method §5)."""
    diagonal = math.hypot(float(geometry.dx_rows.max()), geometry.dy)
    return window_columns(radius, diagonal) > WHOLE_SEARCH_COLUMNS


def window_columns(radius, h_ref):
    """Far-field window in columns for a search radius (0: unlimited, method §4.6, §5)."""
    if radius > 0:
        return max(1, int(math.floor(radius / h_ref + ON_GRID_LINE)))
    return 0


def gradient_across(o):
    """Which Horn gradient ("P" east, "Q" north) runs along the oriented rows, and its sign.

    An oriented row step is east (+p) in a transposed frame and south (-q)
    otherwise, reversed when the rows are flipped (method §4.3).
    """
    sign = -1.0 if o.flip_r else 1.0
    return ("P", sign) if o.transpose else ("Q", -sign)


@dataclass(frozen=True)
class DirectionPlan:
    """One sweep direction, planned (method §4.1): see :func:`plan_direction`."""

    orientation: Orientation
    lines: Lines
    columns: Columns
    steps: Steps          # across already carries the gradient's sign
    gradient: str         # "P" or "Q": the Horn gradient along the oriented rows
    ray_step: np.ndarray  # metres of one column step, per row of the tile
    near: NearPattern     # offsets in the tile's own frame


def plan_direction(phi, geometry, tile_shape, origin=(0, 0), shape=None, radius=0.0,
                   near_columns=None):
    """Plan the sweep of azimuth phi over a tile of ``tile_shape`` at ``origin`` of a
    raster of ``shape`` (default: the tile), with a search radius in metres (0: unlimited)
    and a near field of ``near_columns`` columns (None: NEAR_COLUMNS, method §4.4)."""
    o = Orientation(phi, geometry.dx_ref, geometry.dy)
    shape = tuple(tile_shape) if shape is None else tuple(shape)
    phase, first, count, block_origin = line_range(o, tile_shape, origin, shape)
    step, ray_step, h_ref = steps(o, geometry, tile_shape)
    window = window_columns(radius, h_ref)
    near = NEAR_COLUMNS if near_columns is None else int(near_columns)
    if 0 < window <= DIRECT_MARCH_COLUMNS:
        near = window   # the direct march: the near field is the whole search (method §4.9)
    elif window > 0:
        near = min(near, window)
    gradient, sign = gradient_across(o)
    nr0, nc0, nr1, nc1, nw, nf2, nif = near_pattern(o.s, near)
    nr0, nc0 = o.offsets(nr0, nc0)
    nr1, nc1 = o.offsets(nr1, nc1)
    M = o.oriented_shape(tile_shape)[1]
    return DirectionPlan(
        orientation=o,
        lines=Lines(float(phase), float(o.s), first, count, window, near, int(block_origin)),
        columns=column_table(phase, o.s, M),
        steps=Steps(step.along_row, step.along_col, sign * step.across),
        gradient=gradient,
        ray_step=ray_step,
        near=NearPattern(nr0, nc0, nr1, nc1, nw, nf2, nif))


def oriented_rect(o, tile_shape, rect):
    """Rectangle (r0, r1, c0, c1) of a tile of ``tile_shape`` seen in orientation o
    (the same cells in :meth:`Orientation.view`'s rows and columns)."""
    r0, r1, c0, c1 = rect
    n, m = tile_shape
    if o.transpose:
        r0, r1, c0, c1, n, m = c0, c1, r0, r1, m, n
    if o.flip_c:
        c0, c1 = m - c1, m - c0
    if o.flip_r:
        r0, r1 = n - r1, n - r0
    return r0, r1, c0, c1


def crop_to_core(plan, tile_shape, core):
    """The part of the oriented tile that a windowed sweep needs for the cells of
    ``core`` (r0, r1, c0, c1 in the tile), method §4.6: their own rows and
    columns and those ahead of them within the window (lines climb s rows a
    column), with two cells to spare for the lines beside them and the row
    crossings.  Returns (row slice, column slice, Lines, Columns, Steps) of the
    oriented tile, the lines the same global lines as the whole tile's; None
    where that is the whole tile (or the radius is unlimited)."""
    lines = plan.lines
    if lines.window <= 0:
        return None
    o = plan.orientation
    N, M = o.oriented_shape(tile_shape)
    r0, r1, c0, c1 = oriented_rect(o, tile_shape, core)
    R0, R1 = max(0, r0 - 2), min(N, r1 + int(math.ceil(o.s * lines.window)) + 2)
    C0, C1 = max(0, c0 - 2), min(M, c1 + lines.window + 2)
    if (R0, R1, C0, C1) == (0, N, 0, M):
        return None
    block_origin = lines.block_origin + C0
    n, m = R1 - R0, C1 - C0
    sc = o.s * block_origin
    phase = sc - math.floor(sc)
    first = int(math.floor(-phase - o.s * (m - 1))) - 1
    st = plan.steps
    return (slice(R0, R1), slice(C0, C1),
            Lines(float(phase), lines.slope, first, n + 1 - first, lines.window, lines.near,
                  int(block_origin)),
            column_table(phase, o.s, m),
            Steps(st.along_row[R0:R1], st.along_col[C0:C1], st.across[C0:C1]))
