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


def wall_cells(z, geometry, reach=WALL_REACH, slope=WALL_SLOPE):
    """Boolean mask of the cells of ``z`` within ``reach`` cells of a wall (see WALL_SLOPE).

    NaN cells are never selected and never make a wall.  O(cells): one pass per
    neighbour offset and a summed-area table for the reach.
    """
    z = np.asarray(z, dtype=np.float64)
    n, m = z.shape
    dx = np.asarray(geometry.dx_rows, dtype=np.float64)[:, None]
    dy = float(geometry.dy)
    zp = np.pad(z, 1, constant_values=np.nan)
    wp = np.zeros((n + 2, m + 2), dtype=bool)  # walls, padded: both ends of a step
    with np.errstate(invalid="ignore"):
        for dr, dc in ((0, 1), (1, 0), (1, 1), (1, -1)):
            near = zp[1 + dr:1 + dr + n, 1 + dc:1 + dc + m]
            steep = np.abs(near - z) > slope * np.hypot(dc * dx, dr * dy)  # NaN: False
            wp[1:-1, 1:-1] |= steep
            wp[1 + dr:1 + dr + n, 1 + dc:1 + dc + m] |= steep
    wall = wp[1:-1, 1:-1]
    if not wall.any():
        return wall
    # within reach of a wall: the wall count of the (2 reach + 1)^2 square > 0
    s = np.zeros((n + 1, m + 1), dtype=np.int64)
    s[1:, 1:] = np.cumsum(np.cumsum(wall, axis=0), axis=1)
    r0 = np.clip(np.arange(n) - reach, 0, n)
    r1 = np.clip(np.arange(n) + reach + 1, 0, n)
    c0 = np.clip(np.arange(m) - reach, 0, m)
    c1 = np.clip(np.arange(m) + reach + 1, 0, m)
    count = (s[r1][:, c1] - s[r0][:, c1] - s[r1][:, c0] + s[r0][:, c0])
    return (count > 0) & ~np.isnan(z)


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
