"""What a tile with walls needs of the sweep (method.html section 4.8).

The sweep (method §4) models the grid-line surface with lines a cell apart,
blended (§4.5), beyond a near field of NEAR_COLUMNS columns (§4.4); with one
ray per sector the azimuth quadrature of §2 adds its own error.  On natural
terrain both are far below the tolerance; beside walls (a height step of many
cell sizes between neighbours: buildings on a lidar DSM, quarry faces) they
are not, and more sectors do not remove the blend's part (method §4.8 has the
measured split).  A tile whose core holds a wall is swept with a near field of
WALL_NEAR_COLUMNS columns (each cell's own ray, exact on the grid-line surface)
and SUB_RAYS rays a sector for V and the sky-view factor; any other tile is
swept as before, at the same cost.
"""
import numpy as np

from .direction import NEAR_COLUMNS

# A wall: a height step to one of the 8 neighbours of more than WALL_SLOPE times
# the distance between their centres (a facet steeper than 76 degrees).
WALL_SLOPE = 4.0
# Cells within this many cells (a square) of a wall count as beside it.
WALL_REACH = 16
# The near field of a tile with walls (columns), and its rays per sector (odd:
# the sector's centre ray, whose horizons are handed on, is one of them).
WALL_NEAR_COLUMNS = 64
SUB_RAYS = 3


# rows of heights whose steps wall_cells compares at a time: its float64 temporaries are
# this many rows, not the tile's
WALL_BLOCK_ROWS = 256


def wall_cells(z, geometry, reach=WALL_REACH, slope=WALL_SLOPE):
    """Boolean mask of the cells of ``z`` within ``reach`` cells of a wall (see WALL_SLOPE).

    NaN cells are never selected and never make a wall.  O(cells): one pass per
    neighbour offset, in blocks of WALL_BLOCK_ROWS rows, and the square of the reach as
    a dilation along the rows, then along the columns; every array of the tile's size is
    Boolean (a byte a cell), so that the test costs no more memory than the sweep holds.
    """
    z = np.asarray(z, dtype=np.float64)
    n, m = z.shape
    dx = np.asarray(geometry.dx_rows, dtype=np.float64)[:, None]
    dy = float(geometry.dy)
    wall = np.zeros((n, m), dtype=bool)  # both ends of a step
    # (dr, dc): the neighbour (r + dr, c + dc) of cell (r, c); cells and neighbours as the
    # column slices of both
    with np.errstate(invalid="ignore"):
        for dr, dc in ((0, 1), (1, 0), (1, 1), (1, -1)):
            cells = slice(max(0, -dc), m - max(0, dc))
            near = slice(max(0, dc), m - max(0, -dc))
            for r0 in range(0, n - dr, WALL_BLOCK_ROWS):
                r1 = min(r0 + WALL_BLOCK_ROWS, n - dr)
                step = np.abs(z[r0 + dr:r1 + dr, near] - z[r0:r1, cells])
                steep = step > slope * np.hypot(dc * dx[r0:r1], dr * dy)  # NaN: False
                wall[r0:r1, cells] |= steep
                wall[r0 + dr:r1 + dr, near] |= steep
    if not wall.any():
        return wall
    # within reach of a wall: a wall in the (2 reach + 1)^2 square around the cell, along
    # the rows and then along the columns (the transposed view's rows)
    _dilate_rows(wall, reach)
    _dilate_rows(wall.T, reach)
    wall &= ~np.isnan(z)
    return wall


def _dilate_rows(mask, reach):
    """``mask`` (Boolean) made True, in place, within ``reach`` cells along its rows of a
    True cell: shifts of 1, 2, 4, ... cells, each OR-ed with the mask before it, so that the
    reach grows to 1, 3, 7, ... and then by what is left."""
    done, shift = 0, 1
    before = np.empty_like(mask)   # the mask before each shift, one buffer for all
    while done < reach:
        k = min(shift, reach - done)
        np.copyto(before, mask)
        mask[:, k:] |= before[:, :-k]
        mask[:, :-k] |= before[:, k:]
        done += k
        shift *= 2


def sweep_needs(z, geometry, core=None):
    """(near-field columns, rays per sector) for sweeping a tile of heights ``z``
    whose cells ``core`` = (r0, r1, c0, c1) count (None: all): WALL_NEAR_COLUMNS and
    SUB_RAYS where a core cell stands within WALL_REACH cells of a wall, else
    NEAR_COLUMNS and 1."""
    mask = wall_cells(z, geometry)
    if core is not None:
        r0, r1, c0, c1 = core
        mask = mask[r0:r1, c0:c1]
    if mask.any():
        return WALL_NEAR_COLUMNS, SUB_RAYS
    return NEAR_COLUMNS, 1
