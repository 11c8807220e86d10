"""Planning a run: the scene's statistics, the search radius, the far field and the tiles
(method §5, §5.1 and §6) -- the one set of rules of the QGIS algorithms, the Python API,
the command line and Dask.

No ``qgis`` import: a problem is an :class:`InputProblem` naming the parameter and the fix
in English, with a ``code`` and ``values`` from which the QGIS glue
(algorithms/plan_messages.py) words it through ``tr()``; a raised TILE_SIZE is a
:class:`TileRaise` record, worded the same way.  The constants below are defined here
once; the QGIS glue imports them.
"""
import math
import numbers
from dataclasses import dataclass
from typing import Optional

import numpy as np

from ..horizon import far_field as _far_field
from ..geometry import DEFAULT_TOLERANCE, automatic_radius, curvature_matters
from ..horizon.direction import whole_search_pays
from ..horizon.horizons import scene_statistics
from ..hillshade.shadows import shadow_radius
from .tiling import halo_cells, plan_tiles

#: TILE_SIZE is raised to at least MIN_TILE, to 4 halos (a tile then reads at most
#: (1 + 2 halo / tile)^2 = 2.25 times the cells it computes; TILE_SIZE 7 with a 32-cell halo
#: read 103 times) and to a size giving at most MAX_TILES tiles (each tile costs a fixed
#: setup per sector or source: TILE_SIZE 1 on 1,000 x 1,000 cells, clamped to 4 halos only,
#: still took 183 s instead of 3 s), never beyond what MEMORY_LIMIT allows
MIN_TILE = 16
MAX_TILES = 64
DEFAULT_TILE = 1024
#: working memory allowed for one tile before RADIUS is refused (bytes)
MEMORY_LIMIT = 6e9
#: With the far field, TILE_SIZE is raised towards 4 halos (less halo read per cell computed)
#: only as far as a tile's working memory stays under this (the 2 GB of a 20,000^2 run).
#: A raised size is then evened out over the raster (even_split).
FAR_TILE_BYTES = 1.2e9
#: Z_FACTOR and heights beyond these overflow the squares of the slope arithmetic (1e155^2)
MAX_Z_FACTOR = 1e6
MAX_HEIGHT = 1e12


class InputProblem(ValueError):
    """A parameter SkyShade cannot use: ``str()`` is "PARAM: problem. Fix." as in QGIS.

    ``code`` and ``values`` (a dict) say which problem it is, for a caller that words it
    in another language (the QGIS glue); None for problems only the API raises."""

    def __init__(self, param, problem, fix, *, code=None, values=None):
        self.param, self.problem = param, problem
        self.fix = fix if fix.endswith((".", ")")) else fix + "."
        self.code, self.values = code, dict(values or {})
        super().__init__(f"{param}: {problem}. {self.fix}")


def is_number(v):
    """Whether ``v`` is one real number (not a string, an array or None)."""
    return isinstance(v, (numbers.Real, np.number)) and not isinstance(v, (str, bytes)) and \
        np.ndim(v) == 0


def short(value, limit=80):
    """``repr(value)`` as a problem quotes it: at most ``limit`` characters."""
    text = repr(value)
    return text if len(text) <= limit else text[:limit - 4] + " ..."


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
    (InterruptedError).  The steepest facet bounds every line of sight only where the
    sweeps do not bridge nodata (a cliff behind a gap); with nodata it is taken as 90 deg."""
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
                           "Choose another band or fix the raster's nodata value",
                           code="all_nodata")
    height = max(abs(lo), abs(hi))
    if height > MAX_HEIGHT:
        raise InputProblem("Z_FACTOR", f"heights x Z_FACTOR reach {height:.3g} m, beyond what "
                           f"the slope arithmetic can square ({MAX_HEIGHT:g} m)",
                           "Give a smaller Z factor, or check the band's scale and nodata value",
                           code="heights_overflow", values=dict(height=height))
    return Scene(lo, hi, 0.5 * math.pi if holes else steep, holes)


@dataclass(frozen=True)
class TileRaise:
    """TILE_SIZE ``asked`` raised to ``size`` cells for a halo of ``halo`` cells (``far``:
    the far field's rule, without the MAX_TILES one)."""
    asked: int
    size: int
    halo: int
    far: bool

    @property
    def ratio(self):
        """How many times the cells it computes the asked size's tile would read."""
        return ((self.asked + 2 * self.halo) / self.asked) ** 2

    @property
    def max_ratio(self):
        return (1 + 2 * self.halo / self.size) ** 2

    def describe(self):
        if self.far:
            return (f"TILE_SIZE {self.asked} raised to {self.size} cells: with the far field's "
                    f"halo of {self.halo} cells on each side, {self.asked}-cell tiles would read "
                    f"up to {self.ratio:.0f} times the cells they compute (from this size on at "
                    f"most {self.max_ratio:.2f} times).")
        return (f"TILE_SIZE {self.asked} raised to {self.size} cells: with a halo of {self.halo} "
                f"cells on each side, {self.asked}-cell tiles would read up to {self.ratio:.0f} "
                f"times the cells they compute (from this size on at most "
                f"{self.max_ratio:.2f} times), and a run is kept to about {MAX_TILES} tiles "
                f"(each has a fixed cost per sector or source).")


@dataclass(frozen=True)
class WholeSearch:
    """An automatic radius of ``radius`` metres on a run of one tile, searched to the
    raster's edges instead (direction.whole_search_pays, method §5)."""
    radius: float

    def describe(self):
        return (f"One tile: the whole raster is searched, not only the automatic radius of "
                f"{self.radius:,.0f} m (on a tile without halo the unlimited sweep costs less "
                "than a search of that reach, and it is exact).")


@dataclass(frozen=True)
class RunPlan:
    """Tiles and sweep of a run: ``radius`` the sweep's (metres, 0 = unlimited), ``far``
    the :class:`core.horizon.far_field.FarFieldPlan` or None, ``halo`` (rows, cols) of the tiles,
    ``raised`` a :class:`TileRaise` or None, ``whole`` a :class:`WholeSearch` or None."""
    tiles: list
    radius: float
    curvature: bool
    far: Optional[object]
    halo: tuple
    raised: Optional[TileRaise] = None
    whole: Optional[WholeSearch] = None

    @property
    def biggest(self):
        """Cells of the largest tile's window (halo included)."""
        return max(t.read_shape[0] * t.read_shape[1] for t in self.tiles)

    @property
    def notes(self):
        """The plan in words: the far field's levels, a raised TILE_SIZE, a whole search."""
        return tuple(n.describe() for n in (self.far, self.raised, self.whole) if n is not None)


def plan_far(shape, geometry, relief, steepest, radius, tolerance=DEFAULT_TOLERANCE):
    """The run's :class:`core.horizon.far_field.FarFieldPlan` for a sweep radius (metres; the
    automatic one, or RADIUS as a hard cut), or None where the exact sweep is kept
    (rasters of at most core.horizon.far_field.MIN_CELLS cells, or a radius the full-resolution
    window covers; method §5.1)."""
    if not relief > 0:
        return None
    return _far_field.plan_far_field(shape, geometry, relief, steepest, radius, tolerance)


def _tile_rule(shape, halo, tile_size, bytes_per_cell, far):
    """(TILE_SIZE after the rules of MIN_TILE, 4 halos, MAX_TILES and memory, then split evenly
    (:func:`even_split`), TileRaise or None).  With the far field: as many tiles as it takes;
    a tile reads at most FAR_TILE_BYTES."""
    rows, cols = shape
    if far:
        fits = int(math.sqrt(FAR_TILE_BYTES / bytes_per_cell)) - 2 * halo
        smallest = max(MIN_TILE, min(4 * halo, fits))
    else:
        smallest = max(MIN_TILE, 4 * halo, int(math.ceil(math.sqrt(rows * cols / MAX_TILES))))
        fits = int(math.sqrt(MEMORY_LIMIT / bytes_per_cell)) - 2 * halo
        smallest = min(smallest, max(tile_size, fits))
    if 0 < tile_size < smallest and tile_size < max(rows, cols):   # one tile needs no raise
        size = even_split(max(rows, cols), smallest, max(smallest, fits))
        return size, TileRaise(tile_size, size, halo, far)
    return tile_size, None


def even_split(length, size, most):
    """The side of the fewest equal tiles across ``length`` cells that are at least ``size``
    and at most ``most`` cells, else ``size``.  A raised TILE_SIZE so covers the raster
    without a thin last tile: every tile reads two halos, so the count of tiles a side, not
    their size, sets the halo read (a 10,000^2 far field: 5 tiles of 2,000 a side rather
    than 6 of 1,888, the last of them 560 wide)."""
    even = -(-length // max(1, length // size))
    return even if even <= most else size


def plan_run(shape, geometry, radius, tile_size, bytes_per_cell, far=None, what="search",
             automatic=False):
    """The :class:`RunPlan` for a sweep radius (metres, 0 = none needed) or a far-field
    plan ``far`` (its tiles read a halo of the near radius, the pyramid covers the rest,
    method §5.1; TILE_SIZE 0 there means DEFAULT_TILE).  A radius reaching across the
    raster means one tile and an unlimited sweep; so does an ``automatic`` radius (the
    tolerance's or a shadow's reach, not RADIUS) on a run of one tile where the unlimited
    sweep costs less (:class:`WholeSearch`, method §5).  Refuses, naming RADIUS (code
    "tiles_too_big"), a plan whose tiles would not fit in MEMORY_LIMIT."""
    rows, cols = shape
    g = geometry
    extent = math.hypot(cols * float(g.dx_rows.max()), rows * g.dy)
    reach = None
    if far is not None:
        reach, radius = far.levels[-1][2], far.near_radius
        tile_size = tile_size if tile_size > 0 else DEFAULT_TILE
    if not radius > 0:
        radius = g.min_cell  # nothing can rise above the cells (flat): one cell keeps tiles exact
    raised, halo, whole = None, (0, 0), None
    if radius >= extent:
        tiles, radius = plan_tiles(rows, cols, 0, 0, 0), 0.0
    else:
        halo = halo_cells(radius, float(g.dx_rows.min()), g.dy)
        tile_size, raised = _tile_rule(shape, max(halo), tile_size, bytes_per_cell,
                                       far is not None)
        tiles = plan_tiles(rows, cols, tile_size, *halo)
        if automatic and far is None and len(tiles) == 1 and whole_search_pays(radius, g):
            whole, halo, radius = WholeSearch(radius), (0, 0), 0.0
            tiles = plan_tiles(rows, cols, 0, 0, 0)
    plan = RunPlan(tiles, radius, curvature_matters(reach or (radius if radius > 0 else extent)),
                   far, tuple(halo), raised, whole)
    if plan.biggest * bytes_per_cell > MEMORY_LIMIT:
        shown = f"{radius:.0f} m" if radius > 0 else "the whole raster"
        raise InputProblem("RADIUS", f"a {what} radius of {shown} needs tiles of "
                           f"{plan.biggest:,} cells (~{plan.biggest * bytes_per_cell / 1e9:.0f} "
                           "GB)", "Give a smaller radius in metres, or a TILE_SIZE above 0"
                           if tile_size <= 0 else "Give a smaller radius in metres",
                           code="tiles_too_big",
                           values=dict(what=what, radius=radius, biggest=plan.biggest,
                                       gigabytes=plan.biggest * bytes_per_cell / 1e9,
                                       tile_size=tile_size, raised=raised, far=far))
    return plan


def horizon_radius(relief, steepest, radius, tolerance, min_radius=0.0):
    """The horizon sweep's radius (method §5): RADIUS where given, else the automatic one
    for the scene's relief and steepest facet; at least ``min_radius`` (a point shadow's
    exact reach, core.hillshade.shadows.shadow_radius)."""
    r = radius if radius > 0 else automatic_radius(relief, steepest, tolerance)
    return max(r, min_radius)


def pointshade_radius(relief, darkening, altitude, radius):
    """(shadow search radius in metres, whether shadows are cast) of skyshade:pointshade
    (method §8): none where nothing darkens or nothing rises, else RADIUS where given, else
    the exact relief / tan(altitude)."""
    shadows = darkening > 0 and relief > 0
    if not shadows:
        return 0.0, False
    return (radius if radius > 0 else shadow_radius(relief, altitude)), True


def multihillshade_radius(relief, lowest, radius):
    """(shadow search radius in metres, the lowest shadowed inclination or None) of
    skyshade:multihillshade (method §7, §8): none on a flat raster or without shadows, else
    RADIUS where given, else the exact relief / tan(lowest)."""
    if lowest is None or not relief > 0:
        return 0.0, None
    return (radius if radius > 0 else shadow_radius(relief, lowest)), lowest


def plan_horizon_run(shape, geometry, scene, radius, tile_size, tolerance, bytes_per_cell,
                     min_radius=0.0):
    """The run of the horizon sweep (skyshade:horizon): :func:`horizon_radius`, the far
    field where the raster needs one for it, then :func:`plan_run`."""
    r = horizon_radius(scene.relief, scene.steepest, radius, tolerance, min_radius)
    far = plan_far(shape, geometry, scene.relief, scene.steepest, r, tolerance)
    return plan_run(shape, geometry, r, tile_size, bytes_per_cell, far, automatic=radius <= 0)


def plan_shadow_run(shape, geometry, scene, radius, tile_size, bytes_per_cell, shadows,
                    automatic=False):
    """The run of a shadow search of ``radius`` metres (skyshade:pointshade and
    multihillshade, method §8; ``automatic``: the exact reach, not RADIUS): the far field
    (default tolerance) where ``shadows`` are cast and the raster needs one, then
    :func:`plan_run`."""
    far = plan_far(shape, geometry, scene.relief, scene.steepest, radius) if shadows else None
    return plan_run(shape, geometry, radius, tile_size, bytes_per_cell, far, "shadow search",
                    automatic)


def lowest_shadowed_inclination(samples, shadows, shadow_altitude, shadow_weight):
    """The lowest source inclination (radians) whose shadows skyshade:multihillshade
    computes (the lowest ring where ``shadows``, the point shadow where its weight > 0), or
    None: it sets the shadow search radius (method §7, §8)."""
    lows = []
    if shadows:
        lows.append(float(samples.ring_inclinations[0]))
    if shadow_weight > 0:
        lows.append(shadow_altitude)
    return min(lows) if lows else None
