"""Tiles with a halo: memory bounded by the tile, cancel between tiles.

Each tile is read with a halo wide enough that every cell of its core sees
its whole search radius, so a tiled run equals an untiled one.
"""
from dataclasses import dataclass


@dataclass(frozen=True)
class Tile:
    # window read from the raster (core + halo), global indices, end exclusive
    r0: int
    r1: int
    c0: int
    c1: int
    # core written back, global indices
    wr0: int
    wr1: int
    wc0: int
    wc1: int

    @property
    def read_shape(self):
        return (self.r1 - self.r0, self.c1 - self.c0)

    @property
    def core(self):
        """Slices of the core inside the read window."""
        return (slice(self.wr0 - self.r0, self.wr1 - self.r0),
                slice(self.wc0 - self.c0, self.wc1 - self.c0))

    @property
    def core_box(self):
        """(r0, r1, c0, c1) of the core inside the read window (the sweeps' ``core`` crop)."""
        return (self.wr0 - self.r0, self.wr1 - self.r0, self.wc0 - self.c0, self.wc1 - self.c0)


def plan_tiles(nrows, ncols, tile_size, halo_rows, halo_cols):
    """Cover the raster with cores of at most ``tile_size`` cells a side.

    When a halo would reach across the raster anyway, one tile is used.
    """
    if tile_size <= 0 or (tile_size + 2 * halo_rows >= nrows and tile_size + 2 * halo_cols >= ncols):
        return [Tile(0, nrows, 0, ncols, 0, nrows, 0, ncols)]
    tiles = []
    for wr0 in range(0, nrows, tile_size):
        wr1 = min(nrows, wr0 + tile_size)
        for wc0 in range(0, ncols, tile_size):
            wc1 = min(ncols, wc0 + tile_size)
            tiles.append(Tile(max(0, wr0 - halo_rows), min(nrows, wr1 + halo_rows),
                              max(0, wc0 - halo_cols), min(ncols, wc1 + halo_cols),
                              wr0, wr1, wc0, wc1))
    return tiles


def halo_cells(radius, dx_min, dy):
    """Halo (rows, cols) that holds every sample within ``radius`` metres, plus Horn's ring."""
    import math

    return (int(math.ceil(radius / dy)) + 2, int(math.ceil(radius / dx_min)) + 2)
