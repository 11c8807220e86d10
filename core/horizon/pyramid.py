"""Coarse copies of the DEM for the far field (method.html section 5.1).

A :class:`Pyramid` gives, for each far-field level of a
:class:`core.horizon.far_field.FarFieldPlan`, the maximum height of every
``factor`` x ``factor`` block of the raster, blocks aligned on the global grid
(block (a, b) is rows a f .. a f + f - 1, columns b f ..), NaN where a block
has no data.  The maximum keeps each crest's height; only its position moves,
to the block centre (method §5.1).  Stored as float32.

The first level (2 x 2 blocks) is 1 / 4 of the raster's cells, the others 1 / 60
together.  A tile reads only a window of each level but the last (its blocks and
the level's reach around them, :func:`core.horizon.far_field.level_region`), so the
first level need not be held whole: where it is not, each tile makes its window
from the raster itself (:meth:`Pyramid.for_core`: about (core + 16 K)^2 cells
read in bands, K of the plan), and memory per tile stays bounded however large
the raster.  A block's maximum comes from its own cells only, so the window is
the same numbers as the whole level's.
"""
import numpy as np

from .far_field import core_blocks, level_region
from ..geometry import GridGeometry

BAND_ROWS = 1024


def block_max(z, factor):
    """float32 maximum of each factor x factor block of z (NaN ignored; NaN where
    a block is all NaN); a partial last block row / column takes what there is."""
    n, m = z.shape
    a, b = -(-n // factor), -(-m // factor)
    pad = np.full((a * factor, b * factor), np.nan, dtype=np.float32)
    pad[:n, :m] = z
    # factor^2 strided passes: 10 times faster than reducing a (.., factor) axis
    out = pad[0::factor, 0::factor].copy()
    for i in range(factor):
        for j in range(factor):
            if i or j:
                np.fmax(out, pad[i::factor, j::factor], out=out)
    return out


def read_block_max(read, factor, box, band_rows=BAND_ROWS, progress=None):
    """The block maxima of factor x factor blocks of the raster's cells ``box`` = (r0, r1,
    c0, c1) (r0, c0 multiples of factor), read in bands of rows: ``read(r0, r1, c0, c1)``
    returns float64 heights (NaN nodata, Z factor applied); ``progress(frac)`` returning
    True cancels (InterruptedError).  Memory: one band plus the result."""
    r0, r1, c0, c1 = box
    band = max(factor, (int(band_rows) // factor) * factor)
    # filled in place: no second copy while it is made
    out = np.empty((-(-(r1 - r0) // factor), -(-(c1 - c0) // factor)), dtype=np.float32)
    for b0 in range(r0, r1, band):
        b1 = min(r1, b0 + band)
        part = block_max(np.asarray(read(b0, b1, c0, c1), dtype=np.float64), factor)
        out[(b0 - r0) // factor:(b0 - r0) // factor + part.shape[0]] = part
        if progress is not None and progress((b1 - r0) / (r1 - r0)):
            raise InterruptedError("cancelled")
    return out


def level_geometry(geometry, factor, n_coarse):
    """The GridGeometry of a level: each coarse row's east-west size the mean of its
    block's rows (geographic rasters) times the factor; the same line slopes
    (dx_ref and dy both scaled) as the fine grid."""
    dx = np.asarray(geometry.dx_rows, dtype=np.float64)
    starts = np.arange(n_coarse) * factor
    sums = np.add.reduceat(dx, starts)
    counts = np.minimum(factor, dx.shape[0] - starts)
    return GridGeometry(sums / counts * factor, geometry.dy * factor, geometry.dx_ref * factor)


class Pyramid:
    """Block maxima of the raster, one window per far-field level (method §5.1).

    plan     : the :class:`core.horizon.far_field.FarFieldPlan`
    levels   : per level a float32 array (a window of the level, at ``origins``), or None:
               not held, made per tile from ``read`` (:meth:`for_core`)
    shape    : the raster's (rows, cols); geometry: its GridGeometry
    read     : ``read(r0, r1, c0, c1)`` float64 heights of the raster (needed where a level
               is not held; picklable to go to Dask workers: a source's bound method)
    origins  : per level the (row, col) of its window in the level (None: (0, 0))
    """

    def __init__(self, plan, levels, shape, geometry, read=None, origins=None):
        self.plan = plan
        self.levels = list(levels)
        self.shape = tuple(shape)
        self.geometry = geometry
        self.read = read
        self.origins = list(origins or [(0, 0)] * len(self.levels))
        self.shapes = [(-(-self.shape[0] // f), -(-self.shape[1] // f)) for f in plan.factors]
        self._geometries = [level_geometry(geometry, f, n) for f, (n, _) in
                            zip(plan.factors, self.shapes)]

    @classmethod
    def from_array(cls, z, geometry, plan, hold_first=True):
        """The pyramid of a raster held in memory (float heights, NaN = nodata)."""
        return cls.from_blocks(lambda r0, r1, c0, c1: z[r0:r1, c0:c1], z.shape, geometry, plan,
                               hold_first=hold_first)

    @classmethod
    def from_blocks(cls, read, shape, geometry, plan, block_rows=BAND_ROWS, progress=None,
                    hold_first=False):
        """The pyramid read once in bands of rows (:func:`read_block_max`).

        hold_first: whether the first level is held whole (it always is when it is also
        the last level: a tile then reads all of it).  Not held, the bands are reduced
        straight to the second level's blocks, and each tile makes its window of the
        first from ``read`` (10,000^2 at the defaults, 36 tiles: 0.15 s a tile, against
        0.6 s for the whole pass holding it, and 101 MiB held instead of 6)."""
        rows, cols = shape
        hold_first = hold_first or len(plan.factors) == 1
        first = 0 if hold_first else 1
        levels = [None] * first + [read_block_max(read, plan.factors[first], (0, rows, 0, cols),
                                                  block_rows, progress)]
        for f_prev, f in zip(plan.factors[first:], plan.factors[first + 1:]):
            levels.append(block_max(levels[-1], f // f_prev))
        return cls(plan, levels, shape, geometry, None if hold_first else read)

    @property
    def nbytes(self):
        """Bytes of the levels held."""
        return int(sum(a.nbytes for a in self.levels if a is not None))

    @property
    def held(self):
        """How many levels are held (the others are made per tile)."""
        return sum(a is not None for a in self.levels)

    def level_shape(self, li):
        """The whole level's (rows, cols) of blocks."""
        return self.shapes[li]

    def level_geometry(self, li):
        return self._geometries[li]

    def tile_region(self, li, core):
        """(R0, R1, C0, C1): the window of level li a tile with core ``core`` (its rows and
        columns in the raster) reads, for every azimuth (core.horizon.far_field.level_region)."""
        return level_region(self.plan, li, self.shapes[li], self._geometries[li],
                            core_blocks(core, self.plan.factors[li]))

    def fine_cells(self, li, region):
        """(r0, r1, c0, c1): the raster's cells under blocks ``region`` of level li."""
        R0, R1, C0, C1 = region
        f = self.plan.factors[li]
        return R0 * f, min(self.shape[0], R1 * f), C0 * f, min(self.shape[1], C1 * f)

    def for_core(self, core, make=True):
        """This pyramid cut to what one tile reads (``core``: (r0, r1, c0, c1), its rows
        and columns in the raster): each level's window (views of the levels held), the
        levels not held made from ``read`` (``make``), or left out (the client of a Dask
        run cuts the windows it sends with a task, and the worker makes the rest)."""
        levels, origins = [], []
        for li, a in enumerate(self.levels):
            R0, R1, C0, C1 = self.tile_region(li, core)
            if a is not None:
                a = self._held(li, R0, R1, C0, C1)
            elif make:
                a = read_block_max(self.read, self.plan.factors[li],
                                   self.fine_cells(li, (R0, R1, C0, C1)))
            levels.append(a)
            origins.append((R0, C0))
        return Pyramid(self.plan, levels, self.shape, self.geometry, self.read, origins)

    def heights(self, li, r0, r1, c0, c1):
        """A window of level li's block maxima as float64 (NaN: no data); rows and
        columns in the whole level."""
        return np.ascontiguousarray(self._held(li, r0, r1, c0, c1), dtype=np.float64)

    def _held(self, li, r0, r1, c0, c1):
        """A view of blocks r0:r1, c0:c1 of level li (rows and columns in the whole level)."""
        a, (o0, o1) = self.levels[li], self.origins[li]
        if a is None or r0 < o0 or c0 < o1 or r1 - o0 > a.shape[0] or c1 - o1 > a.shape[1]:
            raise ValueError(f"level {li}: blocks ({r0}:{r1}, {c0}:{c1}) are not held")
        return a[r0 - o0:r1 - o0, c0 - o1:c1 - o1]
