"""One run of an algorithm as a list of independent tiles (method §4.6, §5.1): what a tile
needs (a :class:`Job`: settings, the raster's shape and geometry, the sweep's radius and
curvature) and what it gives (its core cells of every output).  The same tile function
serves the Python API, the command line and the Dask workers, which is why a run gives the
same numbers however it is spread; the QGIS algorithms run it too (algorithms/tiled.py:
their tiles are this module's, written by QGIS's outputs).

A job is planned from the raster's statistics by :func:`plan_job` (core/run/planning.py's
rules, every face's); the coarse pyramid of the far field, where the plan has
one, is made once per run and handed to every tile (each tile reads its windows of it, and
makes those of a level not held from the raster: core/horizon/pyramid.py).
"""
import math
from dataclasses import dataclass, field

import numpy as np

from ..horizon import grass_horizons
from . import parameters
from ..numba_runtime import compile_note, compile_seconds
from ..horizon.horizons import (DEFAULT_SECTORS, HorizonSweep, horizon_degrees, sky_radiance)  # noqa: F401
from ..hillshade.multihillshade import multihillshade_tile, pointshade_tile
from ..horizon.direction import search_method
from ..geometry import DEFAULT_TOLERANCE  # noqa: F401
from ..sky.openness import OpennessSums, negative_openness_tile
from .parameters import MAX_SECTORS  # noqa: F401  (the API's and the command line's name)
from .planning import (DEFAULT_TILE, InputProblem, lowest_shadowed_inclination,
                       multihillshade_radius, plan_horizon_run, plan_shadow_run,
                       pointshade_radius, read_scene)  # noqa: F401
from ..sky.radiance import apply_albedo
from ..sky.sky_tables import equal_centres, equal_sectors
from ..sky.sky_view import CosineSkyViewSums
from ..sky.sky_weights import DEFAULT_SAMPLES  # noqa: F401
from ..hillshade.shadows import (PAPER_SHADOW_WEIGHT, apply_point_shadow, point_lit_mask,
                                 shadow_radius)  # noqa: F401

# working bytes per tile cell, the memory guard of every face (the QGIS algorithms import
# them).  horizon: float64 heights, the gradient, V's sum and the sector's tangents (no
# oriented copy, no sky-view sum at the defaults, method §4.7); measured through
# qgis_process at the defaults (scripts/bench_far.py, 2026-12-25), one tile of 5,000^2 (1 m
# fractal) peaked at 1.41 GiB and one of 1,000^2 at 0.38 GiB: 46 bytes a cell, 56 with a
# margin.  pointshade: the same sweep and its shadow masks (120, not measured
# since the sweep's copies went).  multihillshade: the sweep, GDAL's float32 copy and Byte
# output, the float64 result, and its uint16 sums per ring of sources
BYTES_PER_CELL = {"horizon": 56, "pointshade": 120, "multihillshade": 160}
BYTES_PER_RING_CELL = 2
# the two sums of an openness output (the sweep of -z comes after the first sweep is gone)
OPENNESS_BYTES_PER_CELL = 16
# each band of a coloured sky after the first: its float64 sum of V (HorizonSweep's
# accumulators are (bands, rows, cols)); a SKY_VIEW output: its float64 sum of sines, which
# a run without it does not hold (HorizonSweep.start_sums)
SKY_BAND_BYTES_PER_CELL = 8
SKY_VIEW_BYTES_PER_CELL = 8
#: the horizon outputs a run can write (the API's names; QGIS's OUTPUT is "v")
HORIZON_OUTPUTS = ("v", "sky_view", "horizons", "positive_openness", "negative_openness",
                   "sky_view_cosine", "horizons_grass")
#: the outputs made from the SECTORS sectors' sweep (HORIZONS_GRASS alone needs none of it)
SECTOR_OUTPUTS = ("v", "sky_view", "horizons", "positive_openness", "sky_view_cosine")
BAND_COLOURS = ("red", "green", "blue")


def band_descriptions(description, bands):
    """One description per band: ``description`` alone, or with red, green and blue."""
    if bands == 1:
        return [description]
    return [f"{description} ({c})" for c in BAND_COLOURS[:bands]]


def sky_bands(V, bands):
    """V as ``(bands, rows, cols)``: a uniform sky's one plane repeated for a coloured sky."""
    V = np.asarray(V)
    if V.ndim == 2:
        V = np.broadcast_to(V, (bands,) + V.shape)
    return V


@dataclass
class Job:
    """A planned run: ``algorithm`` (horizon, multihillshade, pointshade), its checked
    ``settings`` (dict), the raster's ``shape`` and ``geometry``, the scene, and the plan."""
    algorithm: str
    settings: dict
    shape: tuple
    geometry: object
    scene: object
    plan: object
    outputs: list = field(default_factory=list)   # [(name, [band descriptions])]
    # Numba's compile seconds in this process when the job was planned (its log says what
    # the run compiled since: a first run's)
    compiled_from: float = None

    @property
    def steps(self):
        s = self.settings
        if self.algorithm == "horizon":
            # the equal sectors a sky's refinement cut are swept again (one step each)
            resweep = 0 if s.get("terrain") is None else int((s["terrain"] < 0).sum())
            return ((s["sweeps"] + resweep) * any(s.get(n) for n in SECTOR_OUTPUTS)
                    + (s["sectors"] if s.get("negative_openness") else 0)
                    + (len(s["grass_azimuths"]) if s.get("horizons_grass") else 0))
        return {"multihillshade": s.get("count", 1)}.get(self.algorithm, 1)

    def log(self):
        """What the run does, in the words of the QGIS log."""
        p = self.plan
        radius = f"{p.radius:.0f} m" if p.radius else "whole raster"
        searched = p.far.near_radius if p.far is not None else p.radius
        method = (f" ({search_method(searched, self.geometry)})"
                  if self.algorithm == "horizon" else "")
        lines = list(p.notes) + [f"{len(p.tiles)} tile(s), halo {p.halo[0]} x {p.halo[1]} cells; "
                                 f"sweep radius {radius}{method}; earth curvature "
                                 f"{'on' if p.curvature else 'off'}."]
        if self.compiled_from is not None and compile_seconds() > self.compiled_from:
            lines.append(compile_note(compile_seconds() - self.compiled_from))
        return "\n".join(lines)


def plan_job(algorithm, src, settings, cancelled=None, scene=None):
    """The :class:`Job` of ``algorithm`` on a source (``rows``, ``cols``, ``geometry``,
    ``read``) with checked settings: scene statistics read in bands (unless ``scene``, a
    :class:`core.run.planning.Scene` already read, is given), then the plan."""
    compiled_from = compile_seconds()
    shape = (src.rows, src.cols)
    if scene is None:
        scene = read_scene(src.read, shape, src.geometry, cancelled=cancelled)
    s = dict(settings)
    if algorithm == "horizon":
        plan, outputs = _plan_horizon(shape, src.geometry, scene, s)
    else:
        plan, outputs = _plan_shadows(algorithm, shape, src.geometry, scene, s)
    return Job(algorithm, s, shape, src.geometry, scene, plan, outputs, compiled_from)


def _plan_horizon(shape, geometry, scene, s):
    """The plan and outputs of skyshade:horizon, by the QGIS algorithm's rules: the point
    shadow's exact reach only where V is asked for, the openness sums and a coloured sky's
    bands in the memory guard (horizon_bytes_per_cell), a sky's refined sectors
    (core.run.parameters.sky_tables)."""
    sh_az, sh_alt, sh_w = s["shadow"]
    min_r = shadow_radius(scene.relief, sh_alt) if sh_w > 0 and s["v"] else 0.0
    plan = plan_horizon_run(shape, geometry, scene, s["radius"], s["tile_size"],
                            s["tolerance"], horizon_bytes_per_cell(s), min_r)
    n = s["sectors"]
    tables = parameters.sky_tables(s["sky"], n)
    s["tables"] = tables
    # HORIZONS, POSITIVE_OPENNESS and SKY_VIEW_COSINE are the terrain's own SECTORS equal
    # sectors under every sky (method §2.1): those a sky's refinement cut are swept again
    terrain_wanted = s["horizons"] or s["positive_openness"] or s["sky_view_cosine"]
    s["terrain"] = (equal_sectors(tables, n) if tables is not None and terrain_wanted
                    else None)
    s["sweeps"] = tables.n_sectors if tables is not None else n
    s["grass_azimuths"] = grass_horizons.azimuths(s["horizon_step"])
    az = [(i + 0.5) * 360.0 / n for i in range(n)]
    described = {"v": band_descriptions("diffuse sky shade V", s["sky"].bands),
                 "sky_view": ["sky-view factor"],
                 "horizons": [f"horizon at azimuth {a:.2f} deg" for a in az],
                 "positive_openness": ["positive openness, degrees"],
                 "negative_openness": ["negative openness, degrees"],
                 "sky_view_cosine": ["cosine-weighted sky-view factor"],
                 "horizons_grass": grass_horizons.descriptions(s["horizon_step"])}
    return plan, [(name, described[name]) for name in HORIZON_OUTPUTS if s[name]]


def horizon_bytes_per_cell(s):
    """Working bytes per tile cell of skyshade:horizon at settings ``s``: the sweep's, an
    openness output's sums, a coloured sky's further bands of V, a sky-view factor's sum."""
    openness = s["positive_openness"] or s["negative_openness"]
    return (BYTES_PER_CELL["horizon"] + OPENNESS_BYTES_PER_CELL * bool(openness)
            + SKY_BAND_BYTES_PER_CELL * (s["sky"].bands - 1)
            + SKY_VIEW_BYTES_PER_CELL * bool(s["sky_view"]))


def _plan_shadows(algorithm, shape, geometry, scene, s):
    relief = scene.relief
    if algorithm == "pointshade":
        radius, shadows = pointshade_radius(relief, s["darkening"], s["altitude"], s["radius"])
        plan = plan_shadow_run(shape, geometry, scene, radius, s["tile_size"],
                               BYTES_PER_CELL["pointshade"], shadows, s["radius"] <= 0)
        s["shadows_on"] = shadows
        return plan, [("v", [f"hillshade az {math.degrees(s['azimuth']):g} alt "
                             f"{math.degrees(s['altitude']):g}, shadows x{1 - s['darkening']:g}"])]
    samples = s["samples"]
    sh_az, sh_alt, sh_w = s["shadow"]
    radius, lowest = multihillshade_radius(
        relief, lowest_shadowed_inclination(samples, s["shadows"], sh_alt, sh_w), s["radius"])
    plan = plan_shadow_run(shape, geometry, scene, radius, s["tile_size"],
                           BYTES_PER_CELL["multihillshade"] + BYTES_PER_RING_CELL
                           * samples.n_rings, lowest is not None, s["radius"] <= 0)
    s["shadows_on"] = lowest is not None
    return plan, [("v", band_descriptions(f"diffuse sky shade V (multi-hillshade, "
                                          f"{samples.count} sources)", s["sky"].bands))]


def compute_tile(job, tile, z, pyramid=None, progress=None, albedo=None, timing=None,
                 band_sink=None):
    """{output name: [(band, core cells)]} of one tile; ``z`` its window (core + halo),
    ``pyramid`` the far field's (:func:`make_pyramid`), ``albedo`` the tile's reflectance
    window (or None: the constant setting); ``timing``: a core.hillshade.multihillshade.Timing that
    the shadow algorithms add their seconds, counts and cells in cast shadow to;
    ``band_sink(name, band, cells)``: where HORIZONS' bands go as each sector is swept
    (then not held for the result: SECTORS float64 planes of the core)."""
    g = job.geometry.rows(tile.r0, tile.r1)
    s, p = job.settings, job.plan
    pyramid = pyramid if p.far is not None else None
    where = dict(origin=(tile.r0, tile.c0), shape=job.shape, far_field=pyramid,
                 core=tile.core_box)
    if job.algorithm == "horizon":
        return _horizon_tile(job, tile, z, g, where, progress, albedo, band_sink)
    curvature = p.curvature and s["shadows_on"]
    if job.algorithm == "pointshade":
        G, lit = pointshade_tile(z, g, s["azimuth"], s["altitude"],
                                 s["darkening"] if s["shadows_on"] else 0.0, radius=p.radius,
                                 curvature=curvature, timing=timing,
                                 height_offset=job.scene.lowest, **where)
        if timing is not None and lit is not None:
            timing.shaded += int(np.count_nonzero(~lit[tile.core] & np.isfinite(z[tile.core])))
        return {"v": [(1, G[tile.core])]}
    sh_az, sh_alt, sh_w = s["shadow"]
    V = multihillshade_tile(z, g, s["samples"], s["shadows"], radius=p.radius,
                            curvature=curvature, point_shadow=(sh_az, sh_alt, sh_w) if sh_w > 0
                            else None, progress=progress, timing=timing,
                            height_offset=job.scene.lowest, sky=s["sky"], **where)
    V = sky_bands(V, s["sky"].bands)[(slice(None),) + tile.core]
    return {"v": [(b + 1, V[b]) for b in range(V.shape[0])]}


def _horizon_tile(job, tile, z, g, where, progress, albedo, band_sink=None):
    """The outputs of one horizon tile: the sweep of z (V, the sky-view factor, the
    horizons and positive openness as asked, method §2, §2.1), then, for negative openness,
    the sweep of -z with the first one gone, without the pyramid (method §2.1, §5.1)."""
    s, p, core = job.settings, job.plan, tile.core
    tables = s["tables"]
    terrain = s["terrain"]
    # the sky's sector of each equal sector it kept (the others are swept again below)
    kept = {} if terrain is None else {int(j): i for i, j in enumerate(terrain) if j >= 0}
    out = {}
    positive = (OpennessSums(z.shape, valid=np.isfinite(z), box=where["core"])
                if s["positive_openness"] else None)
    bands = out.setdefault("horizons", []) if s["horizons"] else None
    cosine = CosineSkyViewSums(z.shape, box=where["core"]) if s["sky_view_cosine"] else None

    def terrain_sink(i, H):
        if bands is not None and band_sink is not None:
            band_sink("horizons", i + 1, horizon_degrees(H[core]))
        elif bands is not None:
            bands.append((i + 1, horizon_degrees(H[core])))
        if positive is not None:
            positive.add(H)
        if cosine is not None:
            cosine.add(H)

    def sink(j, H):
        if tables is None:
            terrain_sink(j, H)
        elif j in kept:
            terrain_sink(kept[j], H)
    sweep = HorizonSweep(z, g, where["origin"], job.shape, p.radius, p.curvature,
                         far_field=where["far_field"], core=where["core"])
    V = SVF = None
    if any(s[name] for name in SECTOR_OUTPUTS):
        V, SVF = sky_radiance(z, g, s["sectors"], s["sector_value"], horizon_sink=sink,
                              progress=progress, sweep=sweep, sky=tables, radiance=s["v"],
                              sky_view=s["sky_view"])
    if s["horizons_grass"]:
        out["horizons_grass"] = grass_tile(sweep, s["grass_azimuths"], core, progress)
    if terrain is not None and (bands is not None or positive is not None
                                or cosine is not None):
        _terrain_sectors_left(sweep, s, terrain_sink, progress)
    if s["v"]:
        out["v"] = _v_bands(V, s, z, g, sweep, core, albedo)
    if s["sky_view"]:
        out["sky_view"] = [(1, SVF[core])]
    if cosine is not None:
        out["sky_view_cosine"] = [(1, cosine.value()[core])]
    if positive is not None:
        out["positive_openness"] = [(1, positive.degrees()[core])]
    del sweep, V, SVF, positive, cosine
    if s["negative_openness"]:
        negative = negative_openness_tile(z, g, s["sectors"], s["sector_value"], p.radius,
                                          p.curvature, origin=where["origin"],
                                          shape=job.shape, progress=progress,
                                          core=where["core"])
        out["negative_openness"] = [(1, negative[core])]
    return out


def _terrain_sectors_left(sweep, s, terrain_sink, progress):
    """The equal sectors that a sky's tables did not keep (``s["terrain"]`` < 0), swept at
    their centres for the terrain's outputs (horizons, openness, the cosine sky view)."""
    centres = equal_centres(s["sectors"])
    for i in np.flatnonzero(s["terrain"] < 0):
        terrain_sink(int(i), sweep.sector_tan(centres[i], s["sector_value"], s["sectors"]))
        if progress is not None and progress(0, 0):
            raise InterruptedError("cancelled")


def _v_bands(V, s, z, g, sweep, core, albedo):
    """V's output bands [(band, cells of the core)]: the sky's bands, the albedo's
    interreflection and the point source's shadow applied (method §2, §8)."""
    V = sky_bands(V, s["sky"].bands)
    rho = s["albedo"] if albedo is None else albedo
    V = apply_albedo(V[(slice(None),) + core], rho, s["interreflection"])
    sh_az, sh_alt, sh_w = s["shadow"]
    if sh_w > 0:
        lit = point_lit_mask(z, g, sh_az, sh_alt, sweep=sweep)
        V = apply_point_shadow(V, lit[core], sh_w)
    V = np.asarray(V)
    return [(1, V)] if V.ndim == 2 else [(b + 1, V[b]) for b in range(V.shape[0])]


def grass_tile(sweep, azimuths, core, progress=None):
    """[(band, core cells)] of HORIZONS_GRASS: the horizon height in radians (r.horizon's,
    core/horizon/grass_horizons.py) of each of r.horizon's directions, one exact ray each."""
    bands = []
    for k, phi in enumerate(azimuths):
        bands.append((k + 1, grass_horizons.grass_radians(sweep.horizon_tan(phi)[core])))
        if progress is not None and progress(k + 1, len(azimuths)):
            raise InterruptedError("cancelled")
    return bands


def make_pyramid(job, read, progress=None, hold_first=False):
    """The far field's coarse levels of the whole raster, once per run (None without one);
    ``hold_first``: whether its first level is held whole (core.horizon.pyramid.Pyramid.from_blocks),
    else each tile makes its window of it from ``read``."""
    if job.plan.far is None:
        return None
    from ..horizon.pyramid import Pyramid
    return Pyramid.from_blocks(read, job.shape, job.geometry, job.plan.far, progress=progress,
                               hold_first=hold_first)


def _checked(algorithm, given):
    """{name: value} of the API's keywords, each checked by its parameter's one rule
    (core.run.parameters.check, ranges included: the QGIS definitions' ranges)."""
    out = {}
    for p in parameters.parameters(algorithm):
        if p.api in given:
            out[p.api] = parameters.check(algorithm, p.name, given[p.api], ranges=True)
    return out


def horizon_settings(*, sectors=DEFAULT_SECTORS, sector_value=0, radius=0.0, albedo=1.0,
                     interreflection=False, tolerance=DEFAULT_TOLERANCE, shadow_weight=0.0,
                     shadow_azimuth=315.0, shadow_altitude=45.0, tile_size=DEFAULT_TILE,
                     sky="uniform", sky_view=False, horizons=False, positive_openness=False,
                     negative_openness=False, sky_view_cosine=False, v=True,
                     horizons_grass=False, horizon_step=grass_horizons.DEFAULT_STEP,
                     horizon_basename=grass_horizons.DEFAULT_BASENAME):
    """The checked settings of skyshade:horizon (each parameter's one rule, as in QGIS);
    ``sky_view`` ... ``negative_openness``, ``v``: which outputs the run makes."""
    shadow = parameters.point_shadow("horizon", shadow_weight, shadow_azimuth, shadow_altitude)
    c = _checked("horizon", dict(sectors=sectors, radius=radius, albedo=albedo,
                                 sector_value=sector_value, tolerance=tolerance,
                                 tile_size=tile_size, interreflection=interreflection,
                                 horizon_step=horizon_step,
                                 horizon_basename=horizon_basename))
    wanted = dict(v=bool(v), sky_view=bool(sky_view), horizons=bool(horizons),
                  positive_openness=bool(positive_openness),
                  negative_openness=bool(negative_openness),
                  sky_view_cosine=bool(sky_view_cosine),
                  horizons_grass=bool(horizons_grass))
    if not any(wanted.values()):
        raise InputProblem("OUTPUT", "no output is asked for", "Give a file for OUTPUT, or "
                           "for one of SKY_VIEW, HORIZONS, POSITIVE_OPENNESS, NEGATIVE_OPENNESS, "
                           "SKY_VIEW_COSINE, HORIZONS_GRASS")
    sky_ = parameters.sky(sky)
    parameters.sky_cost(sky_, n_sectors=c["sectors"])
    return dict(c, shadow=shadow, sky=sky_, **wanted)


def pointshade_settings(*, azimuth=315.0, altitude=45.0, shadow_darkening=PAPER_SHADOW_WEIGHT,
                        radius=0.0, tile_size=DEFAULT_TILE):
    """The checked settings of skyshade:pointshade."""
    c = _checked("pointshade", dict(azimuth=azimuth, altitude=altitude,
                                    shadow_darkening=shadow_darkening, radius=radius,
                                    tile_size=tile_size))
    return dict(azimuth=math.radians(c["azimuth"] % 360.0), altitude=math.radians(c["altitude"]),
                darkening=c["shadow_darkening"], radius=c["radius"], tile_size=c["tile_size"])


def multihillshade_settings(*, samples=DEFAULT_SAMPLES, shadows=True, radius=0.0,
                            shadow_weight=0.0, shadow_azimuth=315.0, shadow_altitude=45.0,
                            tile_size=DEFAULT_TILE, sky="uniform"):
    """The checked settings of skyshade:multihillshade."""
    sources = parameters.samples(samples)
    shadow = parameters.point_shadow("multihillshade", shadow_weight, shadow_azimuth,
                                     shadow_altitude)
    c = _checked("multihillshade", dict(shadows=shadows, radius=radius, tile_size=tile_size))
    sky_ = parameters.sky(sky)
    parameters.sky_cost(sky_, samples=sources)
    return dict(c, samples=sources, count=sources.count, shadow=shadow, sky=sky_)


def empty_outputs(job):
    """{name: float32 array (bands, rows, cols) of NaN} for an in-memory run."""
    return {n: np.full((len(d),) + tuple(job.shape), np.nan, dtype=np.float32)
            for n, d in job.outputs}


def _progress_steps(job, progress):
    """A core progress(k, n) callback over the whole run, and a tile-done one."""
    total = max(1, len(job.plan.tiles) * job.steps)
    done = [0]

    def step(k, n):
        done[0] += 1
        return bool(progress(min(1.0, done[0] / total))) if progress else False

    def tile_done(i):
        done[0] = (i + 1) * job.steps
        if progress and progress(min(1.0, done[0] / total)):
            raise InterruptedError("cancelled")
    return step, tile_done


def run_tiles(job, src, deliver, progress=None, albedo=None):
    """Every tile of ``job`` in this process: read its window, compute, ``deliver(tile,
    outputs)``; the far field's pyramid made once first.  ``albedo``: reflectances on the
    DEM's grid, an array or a source read in windows (core.run.rasters.AlbedoSource)."""
    pyramid = make_pyramid(job, src.read)
    step, tile_done = _progress_steps(job, progress)
    for i, t in enumerate(job.plan.tiles):
        rho = None
        if hasattr(albedo, "read"):
            rho = albedo.read(t.wr0, t.wr1, t.wc0, t.wc1)
        elif albedo is not None:
            rho = np.clip(np.asarray(albedo, dtype=np.float64)[t.wr0:t.wr1, t.wc0:t.wc1], 0, 1)
        deliver(t, compute_tile(job, t, src.read(t.r0, t.r1, t.c0, t.c1), pyramid, step,
                                rho))
        tile_done(i)


def run_in_memory(job, src, progress=None, albedo=None):
    """{name: float32 (bands, rows, cols)} of a run in this process."""
    arrays = empty_outputs(job)

    def deliver(t, outputs):
        for name, bands in outputs.items():
            for band, a in bands:
                arrays[name][band - 1, t.wr0:t.wr1, t.wc0:t.wc1] = a
    run_tiles(job, src, deliver, progress, albedo)
    return arrays
