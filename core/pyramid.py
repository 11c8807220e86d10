"""Coarse copies of the DEM for the far field (method.html section 5.1).

A :class:`Pyramid` holds, for each far-field level of a
:class:`core.far_field.FarFieldPlan`, the maximum height of every
``factor`` x ``factor`` block of the *whole* raster, blocks aligned on the
global grid (block (a, b) is rows a f .. a f + f - 1, columns b f ..), NaN
where a block has no data.  The maximum keeps each crest's height; only its
position moves, to the block centre (method §5.1).  Stored as float32: the
first level (2 x 2 blocks) is 1 / 4 of the raster's cells, all levels together
4 / 15 (16 / 15 of a byte per cell).
"""
import numpy as np

from .geometry import GridGeometry


def block_max(z, factor):
    """float32 maximum of each factor x factor block of z (NaN ignored; NaN where
    a block is all NaN); a partial last block row / column takes what there is."""
    n, m = z.shape
    a, b = -(-n // factor), -(-m // factor)
    pad = np.full((a * factor, b * factor), np.nan, dtype=np.float32)
    pad[:n, :m] = z
    cols = np.fmax.reduce(pad.reshape(a * factor, b, factor), axis=2)
    return np.fmax.reduce(cols.reshape(a, factor, b), axis=1)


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
    """Block maxima of the whole raster, one array per far-field level (method §5.1)."""

    def __init__(self, plan, levels, shape, geometry):
        self.plan = plan
        self.levels = list(levels)
        self.shape = tuple(shape)
        self.geometry = geometry
        self._geometries = [level_geometry(geometry, f, a.shape[0])
                            for f, a in zip(plan.factors, self.levels)]

    @classmethod
    def from_array(cls, z, geometry, plan):
        """The pyramid of a raster held in memory (float heights, NaN = nodata)."""
        return cls.from_blocks(lambda r0, r1, c0, c1: z[r0:r1, c0:c1], z.shape, geometry, plan)

    @classmethod
    def from_blocks(cls, read, shape, geometry, plan, block_rows=1024, progress=None):
        """The pyramid read in bands of rows: ``read(r0, r1, c0, c1)`` returns float64
        heights (NaN nodata, Z factor applied); ``progress(frac)`` returning True
        cancels (InterruptedError).  Memory: one band plus the levels."""
        rows, cols = shape
        first = plan.factors[0]
        band = max(first, (int(block_rows) // first) * first)
        # filled in place: no second copy of the first level while it is made
        levels = [np.empty((-(-rows // first), -(-cols // first)), dtype=np.float32)]
        for r0 in range(0, rows, band):
            r1 = min(rows, r0 + band)
            part = block_max(np.asarray(read(r0, r1, 0, cols), dtype=np.float64), first)
            levels[0][r0 // first:r0 // first + part.shape[0]] = part
            if progress is not None and progress(r1 / rows):
                raise InterruptedError("cancelled")
        for f_prev, f in zip(plan.factors, plan.factors[1:]):
            levels.append(block_max(levels[-1], f // f_prev))
        return cls(plan, levels, shape, geometry)

    @property
    def nbytes(self):
        return int(sum(a.nbytes for a in self.levels))

    def level_shape(self, li):
        return self.levels[li].shape

    def level_geometry(self, li):
        return self._geometries[li]

    def heights(self, li, r0, r1, c0, c1):
        """A window of level li's block maxima as float64 (NaN: no data)."""
        return np.ascontiguousarray(self.levels[li][r0:r1, c0:c1], dtype=np.float64)

    def describe(self):
        return self.plan.describe() + f" Pyramid: {self.nbytes / 2 ** 20:,.1f} MiB."

