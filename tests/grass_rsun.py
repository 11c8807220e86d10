"""GRASS's r.sun fed twice on one DEM: with r.horizon's horizon maps and with SkyShade's
HORIZONS_GRASS (core/horizon/grass_horizons.py), same step, same day; and once with r.sun's own
shadowing (no horizon maps) for scale.  Used by tests/test_grass_horizons.py and
scripts/rsun_compare.py.

GRASS runs as scripts/tradeoff_peers.py runs it (``run_grass``: a temporary location made
from the DEM's CRS, HOME a temporary folder).  r.horizon runs with its defaults
(``maxdistance``: the whole map; ``distance`` 1: a step of one cell along each ray, the
height of the nearest cell taken) and SkyShade with RADIUS larger than the raster (the whole
raster, exact on its grid-line surface); both model the earth's curvature on rasters where
it matters.
"""
import os
import shutil
import sys

import numpy as np
from osgeo import gdal

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "scripts"))
import _pkg  # noqa: E402,F401  (the checkout as package 'skyshade')

from skyshade.core.run import api
from skyshade.core.horizon import grass_horizons  # noqa: E402

gdal.UseExceptions()

#: the r.sun run both horizon sets go through: the June solstice, beam irradiation of the
#: whole day (Wh/m2), r.sun's time step in hours
DAY = 172
TIME_STEP = 0.25
BASENAMES = {"grass": "rz", "skyshade": "ss", "grass_raw": "rh"}


def grass_available():
    return shutil.which("grass") is not None


def _read(path):
    ds = gdal.Open(path)
    b = ds.GetRasterBand(1)
    a = b.ReadAsArray().astype(np.float64)
    nd = b.GetNoDataValue()
    if nd is not None:
        a[a == nd] = np.nan
    return a


def skyshade_horizons(dem, folder, step, radius=None):
    """SkyShade's HORIZONS_GRASS of ``dem`` in ``folder`` (basename ``ss``); ``radius``
    None: larger than the raster (the whole raster, as r.horizon's default); returns the
    run's log."""
    if radius is None:
        ds = gdal.Open(dem)
        gt = ds.GetGeoTransform()
        radius = 2.0 * np.hypot(ds.RasterXSize * gt[1], ds.RasterYSize * gt[5])
    return api.horizon_file(dem, None, horizons_grass=folder, horizon_step=step,
                            horizon_basename=BASENAMES["skyshade"], radius=radius)


def run_rsun(dem, work, step, day=DAY, time_step=TIME_STEP, timeout=1800):
    """r.horizon + r.sun with its maps, r.sun with SkyShade's maps (written here first), and
    r.sun with its own shadowing, on ``dem``; returns a dict: ``beam_grass``,
    ``beam_skyshade``, ``beam_own``, ``beam_grass_raw`` (Wh/m2 of the day, arrays; ``grass``
    from r.horizon's maps clamped at 0, ``grass_raw`` from them as written),
    ``horizons_grass`` (r.horizon's, as written) and ``horizons_skyshade`` ((directions,
    rows, cols) radians, r.horizon's order),
    ``names`` (the maps' names), ``times`` (seconds of r.horizon, SkyShade), ``log``."""
    import time

    import tradeoff_peers
    os.makedirs(work, exist_ok=True)
    folder = os.path.join(work, "skyshade_horizons")
    t0 = time.perf_counter()
    skyshade_log = skyshade_horizons(dem, folder, step)
    t_skyshade = time.perf_counter() - t0
    text = grass_horizons.step_text(step)
    names = {k: grass_horizons.map_names(b, step) for k, b in BASENAMES.items()}
    out = {k: os.path.join(work, f"beam_{k}.tif")
           for k in ("grass", "skyshade", "own", "grass_raw")}
    rh_dir = os.path.join(work, "grass_horizons")
    os.makedirs(rh_dir, exist_ok=True)
    lines = ["set -e", f"r.in.gdal --quiet --overwrite input={dem} output=dem",
             "g.region raster=dem",
             "r.slope.aspect --quiet --overwrite elevation=dem slope=slope aspect=aspect"]
    lines += [f"r.in.gdal --quiet --overwrite input={os.path.join(folder, n)}.tif output={n}"
              for n in names["skyshade"]]
    lines += ["t0=$(date +%s.%N)",
              f"r.horizon --quiet --overwrite elevation=dem step={text} "
              f"output={BASENAMES['grass_raw']}",
              "t1=$(date +%s.%N)", 'echo "TIME rhorizon $t0 $t1"']
    # r.horizon 8.2 writes negative heights where the terrain falls away; r.sun stores
    # heights in unsigned bytes and takes a negative one for a near-vertical horizon, so
    # r.horizon's maps are also given to r.sun clamped at 0 (what SkyShade writes)
    lines += [f"r.mapcalc --quiet --overwrite expression='{z} = max({r}, 0.0)'"
              for z, r in zip(names["grass"], names["grass_raw"])]
    common = (f"r.sun --quiet --overwrite elevation=dem slope=slope aspect=aspect day={day} "
              f"step={time_step:g}")
    for key in ("grass", "skyshade", "grass_raw"):
        lines.append(f"{common} horizon_basename={BASENAMES[key]} horizon_step={text} "
                     f"beam_rad=beam_{key}")
    lines.append(f"{common} beam_rad=beam_own")
    for key, path in out.items():
        lines.append(f"r.out.gdal --quiet --overwrite -c input=beam_{key} output={path} "
                     "format=GTiff type=Float64")
    for n in names["grass_raw"]:
        lines.append(f"r.out.gdal --quiet --overwrite -c input={n} "
                     f"output={os.path.join(rh_dir, n)}.tif format=GTiff type=Float32")
    proc, _ = tradeoff_peers.run_grass(dem, lines, work, timeout=timeout)
    if proc.returncode != 0:
        raise RuntimeError(f"GRASS failed ({proc.returncode}): {proc.stderr[-1500:]}")
    import re
    m = re.search(r"TIME rhorizon (\S+) (\S+)", proc.stdout + proc.stderr)
    t_grass = float(m.group(2)) - float(m.group(1)) if m else float("nan")
    return dict(
        beam_grass=_read(out["grass"]), beam_skyshade=_read(out["skyshade"]),
        beam_own=_read(out["own"]), beam_grass_raw=_read(out["grass_raw"]),
        horizons_grass=np.stack([_read(os.path.join(rh_dir, n) + ".tif")
                                 for n in names["grass_raw"]]),
        horizons_skyshade=np.stack([_read(os.path.join(folder, n) + ".tif")
                                    for n in names["skyshade"]]),
        names=names, times=dict(rhorizon=t_grass, skyshade=t_skyshade),
        version=tradeoff_peers.grass_version(), log=skyshade_log)


def compare(result, margin=0):
    """The numbers of one comparison: relative difference of the mean beam irradiation,
    per-cell relative differences (mean, p99, max, share within 1 %), and the horizons'
    mean and p99 difference (degrees), over the cells ``margin`` or more from the edges
    where both beams are known."""
    a, b = result["beam_grass"], result["beam_skyshade"]
    sl = (slice(margin, a.shape[0] - margin or None), slice(margin, a.shape[1] - margin or None))
    a, b = a[sl], b[sl]
    ok = np.isfinite(a) & np.isfinite(b) & (a > 0)
    rel = np.abs(b[ok] - a[ok]) / a[ok]
    hg = np.maximum(result["horizons_grass"][(slice(None),) + sl], 0.0)
    hs = result["horizons_skyshade"][(slice(None),) + sl]
    dh = np.degrees(hs - hg)[:, ok]
    own = result["beam_own"][sl][ok]
    rel_own = np.abs(own - a[ok]) / a[ok]
    raw = result["beam_grass_raw"][sl][ok]
    return dict(cells=int(ok.sum()), mean_grass=float(a[ok].mean()),
                mean_skyshade=float(b[ok].mean()),
                mean_rel=float(b[ok].mean() / a[ok].mean() - 1.0),
                cell_mean_rel=float(rel.mean()), cell_p99_rel=float(np.percentile(rel, 99)),
                cell_max_rel=float(rel.max()), within_1pct=float((rel <= 0.01).mean()),
                dh_mean=float(dh.mean()), dh_abs_mean=float(np.abs(dh).mean()),
                dh_p99=float(np.percentile(np.abs(dh), 99)),
                own_cell_mean_rel=float(rel_own.mean()),
                own_mean_rel=float(own.mean() / a[ok].mean() - 1.0),
                raw_mean_rel=float(raw.mean() / a[ok].mean() - 1.0),
                raw_cell_mean_rel=float((np.abs(raw - a[ok]) / a[ok]).mean()),
                negative_share=float((result["horizons_grass"][(slice(None),) + sl][:, ok]
                                      < 0).mean()))
