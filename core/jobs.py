"""One run of an algorithm as a list of independent tiles (method §4.6, §5.1): what a tile
needs (a :class:`Job`: settings, the raster's shape and geometry, the sweep's radius and
curvature) and what it gives (its core cells of every output).  The same tile function
serves the Python API, the command line and the Dask workers, which is why a run gives the
same numbers however it is spread.

A job is planned from the raster's statistics by :func:`plan_job`, the rules the QGIS
algorithms apply (core/planning.py); the coarse pyramid of the far field, where the plan has
one, is made once per run and handed to every tile (each tile reads its windows of it, and
makes those of a level not held from the raster: core/pyramid.py).
"""
import math
from dataclasses import dataclass, field

import numpy as np

from .horizons import DEFAULT_SECTORS, HorizonSweep, horizon_degrees, sky_radiance
from .multihillshade import multihillshade_tile, pointshade_tile
from .geometry import DEFAULT_TOLERANCE
from .planning import (DEFAULT_TILE, MAX_Z_FACTOR, InputProblem, lowest_shadowed_inclination,
                       multihillshade_radius, plan_horizon_run, plan_shadow_run,
                       pointshade_radius, read_scene)
from .radiance import apply_albedo
from .sky_view import CosineSkyViewSums
from .sky_weights import DEFAULT_SAMPLES
from .shadows import PAPER_SHADOW_WEIGHT, apply_point_shadow, point_lit_mask, shadow_radius

MAX_SECTORS = 1024
# working bytes per tile cell, as the QGIS algorithms count them (their memory guard)
BYTES_PER_CELL = {"horizon": 120, "pointshade": 120, "multihillshade": 160}
BYTES_PER_RING_CELL = 2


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

    @property
    def steps(self):
        s = self.settings
        return {"horizon": s.get("sectors", 1), "multihillshade": s.get("count", 1)}.get(
            self.algorithm, 1)

    def log(self):
        """What the run does, in the words of the QGIS log."""
        p = self.plan
        radius = f"{p.radius:.0f} m" if p.radius else "whole raster"
        lines = list(p.notes) + [f"{len(p.tiles)} tile(s), halo {p.halo[0]} x {p.halo[1]} cells; "
                                 f"sweep radius {radius}; earth curvature "
                                 f"{'on' if p.curvature else 'off'}."]
        return "\n".join(lines)


def plan_job(algorithm, src, settings, cancelled=None):
    """The :class:`Job` of ``algorithm`` on a source (``rows``, ``cols``, ``geometry``,
    ``read``) with checked settings: scene statistics read in bands, then the plan."""
    shape = (src.rows, src.cols)
    scene = read_scene(src.read, shape, src.geometry, cancelled=cancelled)
    s = dict(settings)
    if algorithm == "horizon":
        sh_az, sh_alt, sh_w = s["shadow"]
        min_r = shadow_radius(scene.relief, sh_alt) if sh_w > 0 else 0.0
        plan = plan_horizon_run(shape, src.geometry, scene, s["radius"], s["tile_size"],
                                s["tolerance"], BYTES_PER_CELL["horizon"], min_r)
        az = [(i + 0.5) * 360.0 / s["sectors"] for i in range(s["sectors"])]
        outputs = [("v", ["diffuse sky shade V"])]
        if s.get("sky_view"):
            outputs.append(("sky_view", ["sky-view factor"]))
        if s.get("horizons"):
            outputs.append(("horizons", [f"horizon at azimuth {a:.2f} deg" for a in az]))
        if s.get("sky_view_cosine"):
            outputs.append(("sky_view_cosine", ["cosine-weighted sky-view factor"]))
    else:
        plan, outputs = _plan_shadows(algorithm, shape, src.geometry, scene, s)
    return Job(algorithm, s, shape, src.geometry, scene, plan, outputs)


def _plan_shadows(algorithm, shape, geometry, scene, s):
    relief = scene.relief
    if algorithm == "pointshade":
        radius, shadows = pointshade_radius(relief, s["darkening"], s["altitude"], s["radius"])
        plan = plan_shadow_run(shape, geometry, scene, radius, s["tile_size"],
                               BYTES_PER_CELL["pointshade"], shadows)
        s["shadows_on"] = shadows
        return plan, [("v", [f"hillshade az {math.degrees(s['azimuth']):g} alt "
                             f"{math.degrees(s['altitude']):g}, shadows x{1 - s['darkening']:g}"])]
    samples = s["samples"]
    sh_az, sh_alt, sh_w = s["shadow"]
    radius, lowest = multihillshade_radius(
        relief, lowest_shadowed_inclination(samples, s["shadows"], sh_alt, sh_w), s["radius"])
    plan = plan_shadow_run(shape, geometry, scene, radius, s["tile_size"],
                           BYTES_PER_CELL["multihillshade"] + BYTES_PER_RING_CELL
                           * samples.n_rings, lowest is not None)
    s["shadows_on"] = lowest is not None
    return plan, [("v", [f"diffuse sky shade V (multi-hillshade, {samples.count} sources)"])]


def compute_tile(job, tile, z, pyramid=None, progress=None, albedo=None):
    """{output name: [(band, core cells)]} of one tile; ``z`` its window (core + halo),
    ``pyramid`` the far field's (:func:`make_pyramid`), ``albedo`` the tile's reflectance
    window (or None: the constant setting)."""
    g = job.geometry.rows(tile.r0, tile.r1)
    s, p = job.settings, job.plan
    pyramid = pyramid if p.far is not None else None
    where = dict(origin=(tile.r0, tile.c0), shape=job.shape, far_field=pyramid,
                 core=_core_box(tile))
    if job.algorithm == "horizon":
        return _horizon_tile(job, tile, z, g, where, progress, albedo)
    curvature = p.curvature and s["shadows_on"]
    if job.algorithm == "pointshade":
        G, _ = pointshade_tile(z, g, s["azimuth"], s["altitude"],
                               s["darkening"] if s["shadows_on"] else 0.0, radius=p.radius,
                               curvature=curvature, height_offset=job.scene.lowest, **where)
        return {"v": [(1, G[tile.core])]}
    sh_az, sh_alt, sh_w = s["shadow"]
    V = multihillshade_tile(z, g, s["samples"], s["shadows"], radius=p.radius,
                            curvature=curvature, point_shadow=(sh_az, sh_alt, sh_w) if sh_w > 0
                            else None, progress=progress, height_offset=job.scene.lowest,
                            **where)
    return {"v": [(1, V[tile.core])]}


def _core_box(tile):
    """(r0, r1, c0, c1) of a tile's core inside its window (the sweeps' ``core`` crop)."""
    rows, cols = tile.core
    return rows.start, rows.stop, cols.start, cols.stop


def _horizon_tile(job, tile, z, g, where, progress, albedo):
    s, p, core = job.settings, job.plan, tile.core
    out = {}
    bands = out.setdefault("horizons", []) if s.get("horizons") else None
    cosine = CosineSkyViewSums(z.shape) if s.get("sky_view_cosine") else None

    def sink(i, H):
        if bands is not None:
            bands.append((i + 1, horizon_degrees(H[core])))
        if cosine is not None:
            cosine.add(H)
    if bands is None and cosine is None:
        sink = None
    sweep = HorizonSweep(z, g, where["origin"], job.shape, p.radius, p.curvature,
                         far_field=where["far_field"], core=where["core"])
    V, SVF = sky_radiance(z, g, s["sectors"], s["sector_value"], horizon_sink=sink,
                          progress=progress, sweep=sweep)
    rho = s["albedo"] if albedo is None else albedo
    V = apply_albedo(V[core], rho, s["interreflection"])
    sh_az, sh_alt, sh_w = s["shadow"]
    if sh_w > 0:
        lit = point_lit_mask(z, g, sh_az, sh_alt, sweep=sweep)
        V = apply_point_shadow(V, lit[core], sh_w)
    out["v"] = [(1, V)]
    if s.get("sky_view"):
        out["sky_view"] = [(1, SVF[core])]
    if cosine is not None:
        out["sky_view_cosine"] = [(1, cosine.value()[core])]
    return out


def make_pyramid(job, read, progress=None, hold_first=False):
    """The far field's coarse levels of the whole raster, once per run (None without one);
    ``hold_first``: whether its first level is held whole (core.pyramid.Pyramid.from_blocks),
    else each tile makes its window of it from ``read``."""
    if job.plan.far is None:
        return None
    from .pyramid import Pyramid
    return Pyramid.from_blocks(read, job.shape, job.geometry, job.plan.far, progress=progress,
                               hold_first=hold_first)


def check(ok, param, problem, fix):
    if not ok:
        raise InputProblem(param, problem, fix)


def horizon_settings(*, sectors=DEFAULT_SECTORS, sector_value=0, radius=0.0, albedo=1.0,
                     interreflection=False, tolerance=DEFAULT_TOLERANCE, shadow_weight=0.0,
                     shadow_azimuth=315.0, shadow_altitude=45.0, tile_size=DEFAULT_TILE,
                     sky_view=False, horizons=False, sky_view_cosine=False):
    """The checked settings of skyshade:horizon (each parameter's one rule, as in QGIS)."""
    check(4 <= int(sectors) <= MAX_SECTORS, "SECTORS", f"{sectors} sectors is outside "
          f"4..{MAX_SECTORS}", f"Use {DEFAULT_SECTORS} for general work, 32 for natural terrain")
    check(int(sector_value) in (0, 1, 2), "SECTOR_VALUE", f"{sector_value} is not 0, 1 or 2",
          "Give 0 (centre ray), 1 (mean of 4 sub-rays) or 2 (maximum of 4 sub-rays)")
    check(0 <= float(albedo) <= 1, "ALBEDO", f"{albedo} is outside 0..1",
          "Give a reflectance from 0 to 1")
    check(1e-5 <= float(tolerance) <= 0.1, "TOLERANCE", f"{tolerance} is outside 0.00001..0.1",
          "Give the V error the automatic radius may leave (default 0.002)")
    return dict(sectors=int(sectors), sector_value=int(sector_value), radius=_radius(radius),
                albedo=float(albedo), interreflection=bool(interreflection),
                tolerance=float(tolerance), tile_size=_tile(tile_size), sky_view=bool(sky_view),
                horizons=bool(horizons), sky_view_cosine=bool(sky_view_cosine),
                shadow=_shadow(shadow_weight, shadow_azimuth, shadow_altitude))


def pointshade_settings(*, azimuth=315.0, altitude=45.0, shadow_darkening=PAPER_SHADOW_WEIGHT,
                        radius=0.0, tile_size=DEFAULT_TILE):
    check(0.0 <= float(azimuth) <= 360.0, "AZIMUTH", f"{azimuth} is outside 0..360",
          "Give degrees clockwise from north")
    check(0.0 < float(altitude) <= 90.0, "ALTITUDE", f"{altitude} deg is not a light above the "
          "horizon", "Give an altitude above 0 and at most 90 degrees (45 is usual)")
    check(0.0 <= float(shadow_darkening) <= 1.0, "SHADOW_DARKENING", f"{shadow_darkening} is "
          "outside 0..1", "Give the fraction by which shadows are darkened (the paper's 0.2)")
    return dict(azimuth=math.radians(float(azimuth) % 360.0), altitude=math.radians(altitude),
                darkening=float(shadow_darkening), radius=_radius(radius),
                tile_size=_tile(tile_size))


def multihillshade_settings(*, samples=DEFAULT_SAMPLES, shadows=True, radius=0.0,
                            shadow_weight=0.0, shadow_azimuth=315.0, shadow_altitude=45.0,
                            tile_size=DEFAULT_TILE):
    from .sky_weights import samples_to_m, sky_samples
    try:
        sky = sky_samples(samples_to_m(int(samples)))
    except ValueError:
        raise InputProblem("SAMPLES", f"{samples} sources cannot be spread evenly over the sky",
                           "Give (m - 1)^2 sources for an even m >= 4: 9, 25, 49, 81, 121, "
                           "169, ... (121 removes most shadow artifacts)") from None
    return dict(samples=sky, count=sky.count, shadows=bool(shadows), radius=_radius(radius),
                tile_size=_tile(tile_size),
                shadow=_shadow(shadow_weight, shadow_azimuth, shadow_altitude))


def _radius(radius):
    radius = float(radius)
    check(math.isfinite(radius), "RADIUS", f"{radius} m is not a finite distance",
          "Give 0 for the automatic radius or a distance in metres")
    check(radius >= 0, "RADIUS", f"{radius} m is negative",
          "Give 0 for the automatic radius or a distance in metres")
    return radius


def _tile(tile_size):
    check(int(tile_size) >= 0, "TILE_SIZE", f"{tile_size} is negative",
          "Give the rows and columns of a tile (default 1024; 0 = the raster in one piece)")
    return int(tile_size)


def _shadow(w, az, alt):
    w, az, alt = float(w), float(az), float(alt)
    check(0.0 <= w <= 1.0, "SHADOW_WEIGHT", f"{w} is outside 0..1",
          "Give 0 (off), 0.2 (the paper's 4:1) or another fraction")
    check(not w > 0 or 0.0 < alt <= 90.0, "SHADOW_ALTITUDE", f"{alt} deg casts no usable shadow",
          "Give an altitude above 0 and at most 90 degrees (the paper used 45-50)")
    check(0.0 <= az <= 360.0, "SHADOW_AZIMUTH", f"{az} is outside 0..360",
          "Give degrees from north")
    return math.radians(az % 360.0), math.radians(alt), w


def z_factor_problem(zf, max_z=MAX_Z_FACTOR):
    if not math.isfinite(zf) or zf <= 0:
        return InputProblem("Z_FACTOR", f"{zf} is not a usable vertical exaggeration",
                            "Give a positive number (1 = heights as they are)")
    if zf > max_z:
        return InputProblem("Z_FACTOR", f"{zf:g} exaggerates heights beyond what can be "
                            "computed", f"Give at most {max_z:g} (1 = heights as they are)")
    return None


def empty_outputs(job):
    """{name: float32 array (bands, rows, cols) of NaN} for an in-memory run."""
    return {n: np.full((len(d),) + tuple(job.shape), np.nan, dtype=np.float32)
            for n, d in job.outputs}
