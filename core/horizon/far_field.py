"""The far field: horizons from coarse copies of the DEM beyond a full-resolution window
(method.html section 5.1).

A cell's horizon is the larger of two parts: the full-resolution windowed
sweep out to ``near_radius`` (method §4.6) and, farther out, one sweep per
level of a :class:`core.horizon.pyramid.Pyramid` (block maxima of ``factor`` x
``factor`` cells, aligned on the global grid).  Level l covers distances
``[start_l, end_l]``; its blocks grow in step with its distance
(``start_l = K factor_l cell``, factors 2, 8, 32 ...), so the relative error
of a far tangent, half a block's diagonal over the distance, is the same
``1 / (sqrt 2 K)`` at every level and :func:`plan_far_field` picks K from the
tolerance (method §5.1).

Each level's sweep finds, per coarse cell, the hull vertex that sets the
horizon from the block's middle height (its distance ahead of the block
centre and its height); every fine cell then takes that vertex's tangent seen
from its own height and its own position along the ray
(:class:`TileFarField`).  The levels are carried down level by level first, each
block keeping the steeper of its own vertex and its parent's, so the fine cells
carry one vertex whatever the number of levels (O(1) per fine cell).
"""
import math
import os
from dataclasses import dataclass

import numpy as np

from .direction import Direction, Surface, oriented_rect, plan_direction
from ..geometry import DEFAULT_TOLERANCE, GridGeometry
from ..kernels.records import NO_VERTEX_DIST, FarVertices
from ..numba_runtime import KERNEL_LOCK, chunk_count, kernels

# Factor of the first coarse level, and between levels: blocks of 2, 8, 32 ... cells.
# The full-resolution window ends where the first level starts, K x FIRST_FACTOR
# cells out, and it is the tiles' halo: 2 x 2 first blocks halve the halo of 4 x 4
# ones (a tile of the same memory computes more cells: 10,000^2 fractal, K = 233,
# tiles of 3,162^2 cells read: cores of 2,214^2 rather than 1,282^2, 1.5 rather
# than 3.0 cells swept per core cell); the first level is then 1/4 of the cells
# (float32: 1/8 of the raster's float64 bytes), the others 1/64 together.
FIRST_FACTOR = 2
LEVEL_RATIO = 4
# Coarse cells from a level's start to its cells (K): bounds on the search.
MIN_K, MAX_K = 16, 512
# Rasters whose extent is below this many fine cells (diagonal) keep the plain sweep.
MIN_EXTENT_CELLS = 512
# Rasters of at most this many cells keep the plain sweep by default: one tile of
# them fits in 2 GB (core.run.jobs.BYTES_PER_CELL), and there the unlimited sweep is
# exact and faster than the window plus the levels.  5,000^2 (1 m fractal) through
# qgis_process at the defaults (scripts/bench_far.py's run_size, load 1.6): 31.6 s and a
# peak of 1.60 GiB (1.72 GB) in one tile, against 92.3 s and 1.05 GiB with the far field
# (SKYSHADE_FAR_FIELD_MIN_CELLS=0); it started at 4,096^2 while the sweep held 120 bytes a
# cell.  Without a sky-view sum at the defaults the exact 5,000^2 peaked at 1.41 GiB
# (help/far_field_bench.md, 2026-12-25).  The environment variable overrides it
# (benchmarks, tests).
MIN_CELLS = int(os.environ.get("SKYSHADE_FAR_FIELD_MIN_CELLS", 5000 * 5000))
# The full-resolution window reaches this many first-level blocks past the
# first level's start, so that no terrain falls between the two.
OVERLAP_BLOCKS = 2
# A level ending within this factor of the limit runs on to it (no short last level).
MERGE_LAST = 2.0


@dataclass(frozen=True)
class FarFieldPlan:
    """Levels of the far field (method §5.1).

    near_radius : metres of the full-resolution window (the tiles' halo)
    levels      : ((factor, start_m, end_m), ...), the last ending at the
                  raster's extent or at the hard ``radius``
    bound       : the V error bound the levels guarantee (crest displacement)
    k           : coarse cells from a level's start to its cells
    unlimited   : whether the last level runs to the raster's edge (no radius)
    """

    near_radius: float
    levels: tuple
    bound: float
    k: int
    unlimited: bool = True

    @property
    def factors(self):
        return tuple(f for f, _, _ in self.levels)

    def describe(self):
        """One log line: levels, switch distances and the bound."""
        parts = ", ".join(f"{f}x{f} cells from {s:,.0f} m to {e:,.0f} m"
                          for f, s, e in self.levels)
        return (f"Far field: full resolution to {self.near_radius:,.0f} m, then block maxima of "
                f"{parts}; error bound {self.bound:.2g} in V (method 5.1).")


def _slope_factor(theta_max, max_slope):
    """max over 0 <= theta <= theta_max of dV / e (method §5.1): a tangent raised by
    a factor (1 + e) moves V by at most e (2 sin^2 cos^2 + (2/pi) sin(delta) sin cos^3)."""
    th = np.linspace(0.0, max(theta_max, 0.0), 257)
    s, c = np.sin(th), np.cos(th)
    g = 2.0 * s * s * c * c + (2.0 / math.pi) * math.sin(max_slope) * s * c ** 3
    return float(g.max())


def level_bound(k, relief, max_slope, cell):
    """V error bound of levels whose first starts at k x FIRST_FACTOR cells (method §5.1).

    A block's maximum is placed at its centre, at most half its diagonal from
    the crest: dtan / tan <= (factor cell / sqrt 2) / start = 1 / (sqrt 2 k) at
    every level.  The far horizon cannot exceed atan(relief / start of level 1).
    """
    e = 1.0 / (math.sqrt(2.0) * k)
    theta = math.atan(relief / (k * FIRST_FACTOR * cell)) if relief > 0 else 0.0
    return e * _slope_factor(theta, max_slope)


def plan_far_field(shape, geometry, relief, max_slope, radius=0.0, tolerance=DEFAULT_TOLERANCE,
                   *, min_cells=None):
    """The far field's levels for a raster (method §5.1), or None where the plain
    full-resolution sweep covers it (decided from the raster alone, never the tile).

    shape: (rows, cols); relief: the scene's relief in metres; max_slope: its
    steepest facet (radians); radius: a hard cut in metres (0: none); min_cells:
    rasters of at most this many cells keep the plain sweep (0: plan for any; None:
    MIN_CELLS).
    """
    rows, cols = shape
    if rows * cols <= (MIN_CELLS if min_cells is None else min_cells):
        return None
    cell = float(max(geometry.dx_rows.max(), geometry.dy))
    extent = math.hypot(cols * float(geometry.dx_rows.max()), rows * geometry.dy)
    limit = min(extent, radius) if radius and radius > 0 else extent
    if math.hypot(rows, cols) < MIN_EXTENT_CELLS or not relief > 0:
        return None
    k = MIN_K
    while k < MAX_K and level_bound(k, relief, max_slope, cell) > tolerance:
        k += 1
    start = k * FIRST_FACTOR * cell
    near_radius = start + OVERLAP_BLOCKS * FIRST_FACTOR * cell
    if near_radius >= limit:
        return None
    levels = []
    factor = FIRST_FACTOR
    while start < limit:
        end = start * LEVEL_RATIO
        # a level may reach farther than 4 x its start without loosening the bound
        # (its blocks only shrink relative to the distance): the last one runs
        # on to the limit rather than leave a short level (a pass over every cell)
        if end * MERGE_LAST >= limit:
            end = limit
        levels.append((factor, start, end))
        start, factor = end, factor * LEVEL_RATIO
    return FarFieldPlan(near_radius, tuple(levels), level_bound(k, relief, max_slope, cell), k,
                        not (radius and 0 < radius < extent))


# -- one tile ------------------------------------------------------------------------------------

class TileFarField:
    """The far field of one tile of the raster (method §5.1), for a HorizonSweep.

    pyramid : the raster's :class:`core.horizon.pyramid.Pyramid` (with its plan)
    z       : the tile's heights (halo included), origin: its (row, col) in the raster
    core    : (r0, r1, c0, c1), the cells of z that get a far field (None: all); the
              others' horizons are not raised (a tile's halo cells are not written)
    """

    def __init__(self, pyramid, z, geometry, origin, core=None):
        self.K = kernels("kernels.horizon_entry")
        self.plan = pyramid.plan
        n, m = z.shape
        i0, i1, j0, j1 = (0, n, 0, m) if core is None else core
        self.box = (slice(i0, i1), slice(j0, j1))
        # the core's rows and columns in the raster
        r0, c0 = int(origin[0]) + i0, int(origin[1]) + j0
        # the levels' windows this tile reads (a level the pyramid does not hold is made
        # now, from the raster: Pyramid.for_core)
        self.pyramid = pyramid.for_core((r0, r0 + i1 - i0, c0, c0 + j1 - j0))
        self.dx_rows = np.ascontiguousarray(geometry.dx_rows[i0:i1], dtype=np.float64)
        self.dy = float(geometry.dy)
        self.queries = []
        self.cells = []
        for f, _, _ in self.plan.levels:
            a0, a1, b0, b1 = core_blocks((r0, r0 + i1 - i0, c0, c0 + j1 - j0), f)
            # the core's blocks whole where the tile holds them (a block's extremes
            # then come from all its cells, the same in every tile)
            s0, s1 = max(0, a0 * f - r0 + i0), min(n, a1 * f - r0 + i0)
            t0, t1 = max(0, b0 * f - c0 + j0), min(m, b1 * f - c0 + j0)
            hi = np.empty((a1 - a0, b1 - b0))
            lo = np.empty((a1 - a0, b1 - b0))
            with KERNEL_LOCK:
                self.K.block_extremes(np.ascontiguousarray(z[s0:s1, t0:t1]),
                                      r0 - i0 + s0 - a0 * f, c0 - j0 + t0 - b0 * f, f, hi, lo)
            # one query per block, from the middle of its extremes: the vertex seen
            # from its highest and from its lowest cell coincide almost always (the
            # block is small beside the distance), so one vertex is carried down
            self.queries.append(((a0, a1, b0, b1), 0.5 * (hi + lo)))
            self.cells.append(_cell_blocks(r0, i1 - i0, a0, f) + _cell_blocks(c0, j1 - j0, b0, f))
        self.parents = [self._parent_blocks(li) for li in range(len(self.plan.levels) - 1)]
        self._windows = {}

    def _parent_blocks(self, li):
        """Where each block of level li lies in its parent block of level li + 1: the
        ``where`` record of carry_level (method §5.1), from global indices only, so
        that every tile gets the same numbers."""
        f = self.plan.levels[li][0]
        (a0, a1, b0, b1), _ = self.queries[li]
        (p0, p1, q0, _), _ = self.queries[li + 1]
        dx = self.pyramid.level_geometry(li + 1).dx_rows[p0:p1] / (LEVEL_RATIO * f)
        return (_parent_of(a0, a1, p0, f) + _parent_of(b0, b1, q0, f)
                + (np.ascontiguousarray(dx, dtype=np.float64),))

    def _region(self, li, phi):
        """Coarse window a level's sweep needs for azimuth phi (:func:`level_region`)."""
        return level_region(self.plan, li, self.pyramid.level_shape(li),
                            self.pyramid.level_geometry(li), self.queries[li][0], phi)

    def raise_horizons(self, phi, H, z, inv_re):
        """Raise H (the tile's horizon tangents, azimuth phi) to every level's far field:
        the levels' vertices carried from the coarsest level down to the first, the
        better one kept per cell, then one carry-down to the core's fine cells (method §5.1)."""
        ray = (self.dy, math.sin(phi), math.cos(phi), inv_re)
        v = self._vertices(len(self.plan.levels) - 1, phi, inv_re)
        for li in range(len(self.plan.levels) - 2, -1, -1):
            own = self._vertices(li, phi, inv_re)
            with KERNEL_LOCK:
                self.K.carry_level(self.queries[li][1], own, v, self.parents[li], ray)
            v = own
        with KERNEL_LOCK:
            self.K.carry_down(z[self.box], H[self.box], v, self.cells[0], self.dx_rows, ray)

    def _vertices(self, li, phi, inv_re):
        """FarVertices of the core's blocks of level li (no vertex: height -inf), views
        of the level window's arrays: valid until the next direction's sweep of it."""
        f, start, end = self.plan.levels[li]
        last = self.plan.unlimited and li == len(self.plan.levels) - 1
        return _sweep_level(self.K, phi, self._window(li, phi), (start, 0.0 if last else end),
                            inv_re)

    def _window(self, li, phi):
        """The :class:`LevelWindow` of level li for azimuth phi, kept while the next
        direction needs the same region (the sectors of an octant run one after another)."""
        region = self._region(li, phi)
        kept = self._windows.get(li)
        if kept is not None and kept.region == region:
            return kept
        R0, R1, C0, C1 = region
        (a0, a1, b0, b1), mid = self.queries[li]
        cn, cm = self.pyramid.level_shape(li)
        # a ring of NaN around the level: every cell then has a line nearer it
        # inside the grid (lines run only inside it, method §4.1)
        pads = ((int(R0 == 0), int(R1 == cn)), (int(C0 == 0), int(C1 == cm)))
        top, left = a0 - R0 + pads[0][0], b0 - C0 + pads[1][0]
        inner = (slice(top, top + a1 - a0), slice(left, left + b1 - b0))

        g = self.pyramid.level_geometry(li)
        g = GridGeometry(np.pad(g.dx_rows[R0:R1], pads[0], mode="edge"), g.dy, g.dx_ref)
        origin = (R0 + 1 - pads[0][0], C0 + 1 - pads[1][0])
        shape = (R1 - R0 + sum(pads[0]), C1 - C0 + sum(pads[1]))
        self._windows[li] = None  # the previous region's arrays go first
        arrays = _level_arrays(self.pyramid, li, region, pads, (inner, mid))
        window = LevelWindow(region, arrays, shape, g, (origin, (cn + 2, cm + 2), inner))
        self._windows[li] = window
        return window


def core_blocks(core, f):
    """(a0, a1, b0, b1): the blocks of factor f that hold a tile's core, ``core`` =
    (r0, r1, c0, c1) its rows and columns in the raster."""
    r0, r1, c0, c1 = core
    return r0 // f, (r1 - 1) // f + 1, c0 // f, (c1 - 1) // f + 1


def level_region(plan, li, level_shape, geometry, blocks, phi=None):
    """(R0, R1, C0, C1): the window of level li that a sweep of the blocks ``blocks``
    (:func:`core_blocks`) reads: the blocks and, ahead of them towards azimuth phi, the
    level's reach; phi None: towards every azimuth (a tile's whole need); the whole level
    when it is the last and unlimited (method §5.1).  ``geometry``: the level's."""
    f, _, end = plan.levels[li]
    a0, a1, b0, b1 = blocks
    cn, cm = level_shape
    if plan.unlimited and li == len(plan.levels) - 1:
        return 0, cn, 0, cm
    reach = int(math.ceil(end / min(geometry.dy, float(geometry.dx_rows.min())))) + 3
    if phi is None:
        ahead = dict(north=reach, south=reach, west=reach, east=reach)
    else:
        east, south = math.sin(phi), -math.cos(phi)
        ahead = dict(north=reach if south < -1e-12 else 2, south=reach if south > 1e-12 else 2,
                     west=reach if east < -1e-12 else 2, east=reach if east > 1e-12 else 2)
    return (max(0, a0 - ahead["north"]), min(cn, a1 + ahead["south"]),
            max(0, b0 - ahead["west"]), min(cm, b1 + ahead["east"]))


class LevelWindow:
    """The part of one pyramid level a tile's sweep reads for the directions of one
    region (``TileFarField._region``): ``arrays`` its heights with their NaN ring and
    the blocks' query heights (NaN elsewhere); ``shape``, ``geometry`` and
    ``where`` = (origin and shape of the window in the level's grid with its ring,
    slices of the tile's blocks); ``vertices`` the FarVertices the sweep writes, in the
    window's frame.  A direction reads and writes them through its oriented views."""

    def __init__(self, region, arrays, shape, geometry, where):
        self.region = region
        self.arrays = arrays
        self.shape = shape
        self.geometry = geometry
        self.where = where
        self.vertices = FarVertices(np.empty(shape), np.empty(shape))

    def oriented(self, o):
        """(heights, query) seen in the frame of orientation o: views of the window's
        arrays (method §4.1)."""
        return tuple(o.view(a) for a in self.arrays)


def _level_arrays(pyramid, li, region, pads, queries):
    """A level window's heights with their NaN ring (``pads``) and the query heights
    ``queries`` = (slices of the tile's blocks, their heights), NaN elsewhere."""
    heights = _pad(pyramid.heights(li, *region), pads)
    query = np.full(heights.shape, np.nan)
    inner, mid = queries
    query[inner] = mid
    return heights, query


def _cell_blocks(start, count, first_block, f):
    """(block index within the tile's blocks, offset from the block centre in cells)
    of ``count`` consecutive global rows or columns from ``start``."""
    g = np.arange(start, start + count)
    blocks = g // f
    offsets = (g - blocks * f - 0.5 * (f - 1)).astype(np.float64)
    return (blocks - first_block).astype(np.int64), offsets


def _parent_of(first, end, first_parent, f):
    """(parent index within the tile's parent blocks, the block centre's offset from
    the parent's centre in fine cells) of blocks ``first`` .. ``end - 1`` of factor f."""
    g = np.arange(first, end)
    parent = g // LEVEL_RATIO
    offsets = ((g + 0.5) * f - (parent + 0.5) * (LEVEL_RATIO * f)).astype(np.float64)
    return (parent - first_parent).astype(np.int64), offsets


def _pad(a, pads):
    return np.pad(a, pads, constant_values=np.nan) if any(map(any, pads)) else a


def _sweep_level(K, phi, window, reach, inv_re):
    """(dist, z) of the tile's blocks: the hull vertex that sets each one's horizon
    from its query height (method §5.1); NaN where none.  reach: (start, end)
    metres, end 0: unlimited."""
    origin, shape, inner = window.where
    start, end = reach
    plan = plan_direction(phi, window.geometry, window.shape, origin, shape, 0.0)
    o = plan.orientation
    h_ref = _h_ref(o, window.geometry)
    near = max(1, int(math.floor(start / h_ref)) - 1)
    width = int(math.floor(end / h_ref)) + 2 if end > 0 else 0
    lines = _lines_through(o, plan.lines._replace(window=width, near=near), window.shape,
                           inner)
    oh, oq = window.oriented(o)
    out = window.vertices
    # the lines write every block cell with a query and a vertex; the others have none,
    # and nothing of the previous direction is read back
    out.dist[inner] = NO_VERTEX_DIST
    out.z[inner] = -np.inf
    # no cell-height queries on a level: the gradient is not read (the heights stand in)
    d = Direction(Surface(oh, oh, inv_re), lines, plan.columns, plan.steps)
    nchunk = max(1, min(lines.count, chunk_count()))
    with KERNEL_LOCK:
        K.far_vertices(d, oq, FarVertices(o.view(out.dist), o.view(out.z)), nchunk)
    return FarVertices(out.dist[inner], out.z[inner])


def _lines_through(o, lines, shape, inner):
    """Only the lines that pass the tile's blocks (``inner``, slices of the window):
    the others serve no cell with a query.  Line k passes oriented row
    k + phase + s c; two lines to spare on each side."""
    r0, r1, c0, c1 = oriented_rect(o, shape, (inner[0].start, inner[0].stop,
                                              inner[1].start, inner[1].stop))
    if r1 <= r0 or c1 <= c0:
        return lines._replace(count=0)
    k_lo = int(math.floor(r0 - lines.phase - lines.slope * (c1 - 1))) - 2
    k_hi = int(math.ceil(r1 - 1 - lines.phase - lines.slope * c0)) + 2
    lo = max(0, k_lo - lines.first)
    hi = min(lines.count, k_hi - lines.first + 1)
    return lines._replace(first=lines.first + lo, count=max(0, hi - lo))


def _h_ref(o, g):
    if o.transpose:
        return math.hypot(g.dy, o.s * g.dx_ref)
    return math.hypot(g.dx_ref, o.s * g.dy)
