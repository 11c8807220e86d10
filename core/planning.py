"""Planning a run without QGIS: the scene's statistics, the search radius, the far field and
the tiles (method §5, §5.1 and §6), for the Python API, the command line and Dask.

These are the rules the QGIS algorithms apply (algorithms/common.py read_scene_statistics and
plan_run), written once without a ``qgis`` import; a problem is a :class:`InputProblem`
naming the parameter and the fix, as QGIS words it.
"""
import math
from dataclasses import dataclass
from typing import Optional

import numpy as np

from .far_field import plan_far_field
from .geometry import curvature_matters
from .horizons import scene_statistics
from .tiling import halo_cells, plan_tiles

# The tile rules of the QGIS algorithms (algorithms/common.py): smallest core, tiles a run,
# memory a tile may take.
MIN_TILE = 16
MAX_TILES = 64
DEFAULT_TILE = 1024
MEMORY_LIMIT = 6e9
MAX_HEIGHT = 1e12


class InputProblem(ValueError):
    """A parameter SkyShade cannot use: ``str()`` is "PARAM: problem. Fix." as in QGIS."""

    def __init__(self, param, problem, fix):
        self.param = param
        fix = fix if fix.endswith((".", ")")) else fix + "."
        super().__init__(f"{param}: {problem}. {fix}")


@dataclass(frozen=True)
class Scene:
    """The whole raster's lowest and highest height, steepest facet (radians; 90 degrees
    where the raster has nodata, method §6) and whether it has nodata."""
    lowest: float
    highest: float
    steepest: float
    holes: bool

    @property
    def relief(self):
        return self.highest - self.lowest


def read_scene(read, shape, geometry, block=1024, cancelled=None):
    """:class:`Scene` of a raster read in bands of ``block`` rows (one row of overlap for
    the facets' slopes) by ``read(r0, r1, c0, c1)``; ``cancelled()`` True stops
    (InterruptedError)."""
    rows, cols = shape
    lo, hi, steep, holes = math.inf, -math.inf, 0.0, False
    for r0 in range(0, rows, block):
        r1 = min(rows, r0 + block + 1)
        z = read(r0, r1, 0, cols)
        holes = holes or bool(np.isnan(z).any())
        a, b, s = scene_statistics(z, geometry.rows(r0, r1))
        if math.isfinite(a):
            lo, hi, steep = min(lo, a), max(hi, b), max(steep, s)
        if cancelled is not None and cancelled():
            raise InterruptedError("cancelled")
    if not math.isfinite(lo):
        raise InputProblem("INPUT", "the band holds no valid height (all nodata)",
                           "Choose another band or fix the raster's nodata value")
    if max(abs(lo), abs(hi)) > MAX_HEIGHT:
        raise InputProblem("Z_FACTOR", f"heights x Z_FACTOR reach {max(abs(lo), abs(hi)):.3g} m, "
                           f"beyond what the slope arithmetic can square ({MAX_HEIGHT:g} m)",
                           "Give a smaller Z factor, or check the band's scale and nodata value")
    return Scene(lo, hi, 0.5 * math.pi if holes else steep, holes)


@dataclass(frozen=True)
class RunPlan:
    """Tiles and sweep of a run: ``radius`` the sweep's (metres, 0 = unlimited), ``far``
    the :class:`core.far_field.FarFieldPlan` or None, ``halo`` (rows, cols) of the tiles."""
    tiles: list
    radius: float
    curvature: bool
    far: Optional[object]
    halo: tuple
    notes: tuple = ()


def _extent(shape, geometry):
    return math.hypot(shape[1] * float(geometry.dx_rows.max()), shape[0] * geometry.dy)


def plan_radius_run(shape, geometry, radius, tile_size, bytes_per_cell, what="search"):
    """Tiles for a sweep radius in metres (0 = none needed), as QGIS's plan_run: one tile
    and an unlimited sweep where the radius reaches across the raster; a too-small
    TILE_SIZE raised; a tile that would not fit in memory refused naming RADIUS."""
    rows, cols = shape
    extent = _extent(shape, geometry)
    notes = []
    if not radius > 0:
        radius = geometry.min_cell  # nothing rises above the cells: one cell keeps tiles exact
    if radius >= extent:
        tiles, radius, halo = plan_tiles(rows, cols, 0, 0, 0), 0.0, (0, 0)
    else:
        halo = halo_cells(radius, float(geometry.dx_rows.min()), geometry.dy)
        tile_size = _raised_tile(shape, max(halo), tile_size, bytes_per_cell, notes)
        tiles = plan_tiles(rows, cols, tile_size, *halo)
    biggest = max(t.read_shape[0] * t.read_shape[1] for t in tiles)
    if biggest * bytes_per_cell > MEMORY_LIMIT:
        shown = f"{radius:.0f} m" if radius > 0 else "the whole raster"
        raise InputProblem("RADIUS", f"a {what} radius of {shown} needs tiles of {biggest:,} "
                           f"cells (~{biggest * bytes_per_cell / 1e9:.0f} GB)",
                           "Give a smaller radius in metres")
    return RunPlan(tiles, radius, curvature_matters(radius if radius > 0 else extent), None,
                   tuple(halo), tuple(notes))


def _raised_tile(shape, halo, tile_size, bytes_per_cell, notes):
    rows, cols = shape
    smallest = max(MIN_TILE, 4 * halo, int(math.ceil(math.sqrt(rows * cols / MAX_TILES))))
    fits = int(math.sqrt(MEMORY_LIMIT / bytes_per_cell)) - 2 * halo
    smallest = min(smallest, max(tile_size, fits))
    if 0 < tile_size < smallest:
        notes.append(f"TILE_SIZE {tile_size} raised to {smallest} cells (halo of {halo} cells).")
        return smallest
    return tile_size


def plan_far_run(shape, geometry, far, radius, tile_size, bytes_per_cell):
    """Tiles of a far-field run (method §5.1): halo = the far field's near radius, cores of
    TILE_SIZE (raised as in :func:`plan_radius_run`)."""
    notes = []
    halo = halo_cells(far.near_radius, float(geometry.dx_rows.min()), geometry.dy)
    tile_size = _raised_tile(shape, max(halo), tile_size, bytes_per_cell, notes)
    tiles = plan_tiles(shape[0], shape[1], tile_size, *halo)
    extent = _extent(shape, geometry)
    reach = min(extent, radius) if radius > 0 else extent
    return RunPlan(tiles, far.near_radius, curvature_matters(reach), far, tuple(halo),
                   tuple(notes) + (far.describe(),))


def plan_horizon_run(shape, geometry, scene, radius, tile_size, tolerance, bytes_per_cell,
                     min_radius=0.0):
    """The run of the horizon sweep (skyshade:horizon): the far field where the raster
    needs one (``radius`` > 0 is a hard cut), else the automatic or given radius (method
    §5); ``min_radius``: a point shadow's exact reach (shadow_radius)."""
    from .geometry import automatic_radius
    cut = max(radius, min_radius) if radius > 0 else 0.0
    far = plan_far_field(shape, geometry, scene.relief, scene.steepest, cut, tolerance)
    if far is not None:
        return plan_far_run(shape, geometry, far, cut, tile_size, bytes_per_cell)
    r = radius if radius > 0 else automatic_radius(scene.relief, scene.steepest, tolerance)
    return plan_radius_run(shape, geometry, max(r, min_radius), tile_size, bytes_per_cell)
