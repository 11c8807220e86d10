"""`make bench`: wall time against error, SkyShade and the tools a QGIS user would pick instead.

One run (:func:`run_tradeoff`) times and scores, on the same two rasters:

* ``skyshade:horizon`` through its core (:func:`core.horizons.sky_radiance`, in-process, after
  the Numba kernels are compiled) over SECTORS 4..256, the three SECTOR_VALUE choices and a few
  fixed RADIUS values, with the plugin's default planning (automatic radius, earth curvature
  when the plugin would model it);
* ``skyshade:multihillshade`` through its tile loop (:func:`core.multihillshade.multihillshade_tile`)
  over SAMPLES 25..529, with and without cast shadows;
* the peers: RVT's sky-view factor (PyPI ``rvt-py``, in-process), SAGA's *Sky View Factor*
  (``saga_cmd ta_lighting 3``), GRASS ``r.horizon`` (inside a GRASS session, sky-view factor
  from its horizon angles) and GDAL's multidirectional hillshade (in-process
  ``gdal.DEMProcessing``).  A peer that is not installed is skipped with a message.

Error is measured at a few hundred sampled cells against tests/reference.py's dense reference
(720 azimuths, exact horizons out to the edge of the same raster): V for V-type outputs (ours,
SAGA's "Sky View Factor", which is slope-aware: the same integral as V), the plain sky-view
factor 1 - mean sin(horizon) for RVT, GRASS and our SKY_VIEW output.  Cells are sampled away
from the raster edges (a margin as wide as the largest peer search radius), so that edge rules
(RVT mirrors the raster, the others see open sky) do not enter the comparison.

Writes help/tradeoff.csv, help/images/tradeoff.png and help/tradeoff.md, and the README's
"Accuracy and speed" block between ``<!-- tradeoff:begin -->`` and ``<!-- tradeoff:end -->``.
Run alone: ``NUMBA_CACHE_DIR=build/numba-cache .venv/bin/python scripts/tradeoff.py``.
"""
import argparse
import csv
import importlib
import inspect
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np
from osgeo import gdal

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(ROOT, "tests"))
import _pkg  # noqa: E402,F401  (the checkout as package 'skyshade')
import bench  # noqa: E402
import reference as ref  # noqa: E402

from skyshade.core.multihillshade import multihillshade_tile  # noqa: E402
from skyshade.core.geometry import (  # noqa: E402
    DEFAULT_TOLERANCE, GridGeometry, automatic_radius, curvature_matters)
from skyshade.core.horizons import (  # noqa: E402
    DEFAULT_SECTORS,
    SECTOR_CENTRE, SECTOR_MAX, SECTOR_MEAN, scene_statistics, sky_radiance)
from skyshade.core.shadows import shadow_radius  # noqa: E402
from skyshade.core.sky_weights import sky_samples_for_count  # noqa: E402

gdal.UseExceptions()

HELP = os.path.join(ROOT, "help")
WORK = os.path.join(ROOT, "build", "bench", "tradeoff")
README = os.path.join(ROOT, "README.md")
META_JSON = os.path.join(ROOT, "build", "bench", "tradeoff_meta.json")
DELFT = os.path.join(ROOT, "data", "delft_ahn3_dsm_1m.tif")

N_CELLS = 500
SEED = 20240605
N_AZ_REF = 720
RVT_VERSION = "2.2.3"
APT_PEERS = ("saga", "grass-core", "python3-scipy")
SECTOR_NAMES = {SECTOR_CENTRE: "centre", SECTOR_MEAN: "mean4", SECTOR_MAX: "max4"}

#: The two rasters and what runs on each.  ``margin``: cells kept free of samples along the
#: edges (at least the largest RVT radius in cells).  Peer settings: (directions, radius).
DEMS = [
    dict(key="bigtujunga", title="Big Tujunga, SRTM 30 m, 500 x 500 centre crop",
         path=lambda: bench.crop(bench.BIG_TUJUNGA, 500), margin=100,
         sectors=(4, 8, 16, 32, 48, 64, 128, 256), subray_sectors=(8, 32), radii=(1000.0, 3000.0),
         rvt=((16, 10), (16, 30), (32, 100)),
         saga=((8, 10000.0), (16, 3000.0)),
         grass=((8, 3000.0), (16, None))),
    dict(key="delft", title="Delft, AHN3 lidar DSM 1 m, 265 x 230 (whole)",
         path=lambda: DELFT, margin=40,
         sectors=(4, 8, 16, 32, 48, 64, 128, 256), subray_sectors=(8, 32), radii=(10.0, 30.0, 100.0),
         rvt=((16, 10), (16, 20), (32, 40)),
         saga=((8, 10000.0), (16, 10000.0)),
         grass=((16, None), (32, None))),
]
MH_COUNTS = (25, 49, 81, 121, 225, 529)
MH_DEFAULT = 121

FIELDS = ["dem", "family", "method", "settings", "quantity", "default", "time_s", "time_raw_s",
          "timing", "repeats", "mae", "p99", "max", "bias", "mae_sup", "p99_sup", "cells",
          "pareto_mae", "pareto_p99", "match", "speedup_match", "speedup_default",
          "sectors", "sector_value", "radius", "samples", "note"]
_NUMERIC = {"time_s", "time_raw_s", "mae", "p99", "max", "bias", "mae_sup", "p99_sup",
            "speedup_match", "speedup_default", "radius"}
_INT = {"repeats", "cells", "sectors", "samples"}
_BOOL = {"default", "pareto_mae", "pareto_p99"}


def read_csv(path):
    """Rows back from tradeoff.csv (for --replot)."""
    rows = []
    with open(path) as f:
        for r in csv.DictReader(f):
            out = {}
            for k, v in r.items():
                if v in ("", None):
                    out[k] = None
                elif k in _NUMERIC:
                    out[k] = float(v)
                elif k in _INT:
                    out[k] = int(float(v))
                elif k in _BOOL:
                    out[k] = v == "True"
                else:
                    out[k] = v
            rows.append(out)
    return rows


# ---------------------------------------------------------------------------
# rasters, samples, the reference
# ---------------------------------------------------------------------------
def load(path):
    """Heights (float64, nodata -> NaN), GridGeometry, cell size (projected rasters only)."""
    ds = gdal.Open(path)
    band = ds.GetRasterBand(1)
    z = band.ReadAsArray().astype(np.float64)
    nd = band.GetNoDataValue()
    if nd is not None:
        z[z == nd] = np.nan
    gt = ds.GetGeoTransform()
    return np.ascontiguousarray(z), GridGeometry.projected(z.shape[0], gt[1], gt[5])


def sample_cells(z, n=N_CELLS, margin=3, seed=SEED):
    ok = np.zeros(z.shape, bool)
    ok[margin:-margin, margin:-margin] = True
    ok &= np.isfinite(z)
    rng = np.random.default_rng(seed)
    idx = rng.choice(np.flatnonzero(ok), size=min(n, int(ok.sum())), replace=False)
    return np.unravel_index(np.sort(idx), z.shape)


def _grid_lines_kw():
    """tests/reference.py's surface of model.md 4 when this version has the switch."""
    params = inspect.signature(ref.dense_horizons).parameters
    return {"grid_lines_only": True} if "grid_lines_only" in params else {}


class Reference:
    """Dense reference at the sampled cells: V, SVF and 1 - mean(Theta)/90 deg.

    ``main``: the exact horizons of tests/reference.py along 720 sector-centre azimuths out to
    the raster's edge, on the surface model.md section 4 adopts (heights where a ray crosses grid
    lines, straight between them: ``grid_lines_only``).  ``sup``: the supremum over the full
    bilinear surface (adds each grid square's sub-cell twist); given beside it in the CSV
    because on a rough lidar DSM the two surfaces differ by more than the methods do.
    """

    def __init__(self, z, g, rows, cols, n_az=N_AZ_REF):
        self.rows, self.cols = rows, cols
        phis = ref.sector_centres(n_az)
        kw = _grid_lines_kw()
        self.surface = "grid lines" if kw else "bilinear sup"
        t0 = time.perf_counter()
        H = ref.dense_horizons(z, g, rows, cols, phis=phis, **kw)
        self.V, self.SVF = ref.reference_radiance(z, g, rows, cols, H, phis)
        with np.errstate(invalid="ignore"):
            theta = np.arctan(np.where(np.isfinite(H), H, -np.inf))
        self.LIN = 1.0 - np.maximum(theta, 0.0).mean(axis=1) / (0.5 * math.pi)
        if kw:
            Hs = ref.dense_horizons(z, g, rows, cols, phis=phis)
            self.V_sup, self.SVF_sup = ref.reference_radiance(z, g, rows, cols, Hs, phis)
        else:
            self.V_sup, self.SVF_sup = self.V, self.SVF
        self.seconds = time.perf_counter() - t0

    def score(self, raster, quantity):
        """Error statistics of a full raster (or values at the cells) against the reference."""
        a = np.asarray(raster, dtype=np.float64)
        vals = a[self.rows, self.cols] if a.ndim == 2 else a
        truth = {"V": self.V, "SVF": self.SVF, "VIS_LINEAR": self.LIN}[quantity]
        sup = {"V": self.V_sup, "SVF": self.SVF_sup, "VIS_LINEAR": None}[quantity]
        e = vals - truth
        ok = np.isfinite(e)
        if not ok.any():
            raise ValueError("no finite value at the sampled cells")
        ae = np.abs(e[ok])
        out = dict(mae=float(ae.mean()), p99=float(np.percentile(ae, 99)), max=float(ae.max()),
                   bias=float(e[ok].mean()), cells=int(ok.sum()))
        if sup is not None:
            es = np.abs(vals - sup)[np.isfinite(vals - sup)]
            out.update(mae_sup=float(es.mean()), p99_sup=float(np.percentile(es, 99)))
        if ok.sum() < len(e):
            out["note"] = f"{len(e) - ok.sum()} sampled cells without a value"
        return out


# ---------------------------------------------------------------------------
# timing
# ---------------------------------------------------------------------------
def timed(fn, quick=1.0, medium=4.0):
    """(result of the first call, best wall seconds, calls): 3 calls under ``quick`` s,
    2 under ``medium`` s, else 1."""
    t0 = time.perf_counter()
    out = fn()
    best = time.perf_counter() - t0
    n = 3 if best < quick else 2 if best < medium else 1
    for _ in range(n - 1):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return out, best, n


def _extent(z, g):
    return math.hypot(z.shape[1] * float(g.dx_rows.max()), z.shape[0] * g.dy)


def plan_radius(radius, z, g):
    """The plugin's planning (algorithms.common.plan_run): a radius across the raster means an
    unlimited sweep; earth curvature once it drops terrain by more than 0.1 m."""
    extent = _extent(z, g)
    if not radius > 0:
        radius = g.min_cell
    if radius >= extent:
        radius = 0.0
    return radius, curvature_matters(radius if radius > 0 else extent)


# ---------------------------------------------------------------------------
# ours
# ---------------------------------------------------------------------------
def horizon_rows(dem, z, g, R, log):
    lo, hi, steep = scene_statistics(z, g)
    auto = automatic_radius(hi - lo, steep, DEFAULT_TOLERANCE)
    for sv in (SECTOR_CENTRE, SECTOR_MEAN, SECTOR_MAX):  # compile / load the cache
        sky_radiance(z[:48, :48], g.rows(0, 48), 4, sv, 100.0 * g.min_cell)
        sky_radiance(z[:48, :48], g.rows(0, 48), 4, sv, 0.0, True)
    configs = [(ns, SECTOR_CENTRE, None) for ns in dem["sectors"]]
    configs += [(ns, sv, None) for sv in (SECTOR_MEAN, SECTOR_MAX) for ns in dem["subray_sectors"]]
    configs += [(DEFAULT_SECTORS, SECTOR_CENTRE, r) for r in dem["radii"]]
    rows = []
    for ns, sv, radius in configs:
        rad, curv = plan_radius(auto if radius is None else radius, z, g)
        (V, SVF), t, n = timed(lambda: sky_radiance(z, g, ns, sv, rad, curv))
        is_default = ns == DEFAULT_SECTORS and sv == SECTOR_CENTRE and radius is None
        rtxt = (f"RADIUS auto ({'whole raster' if rad == 0 else f'{rad:.0f} m'})"
                if radius is None else f"RADIUS {radius:g} m")
        settings = f"SECTORS {ns}, {SECTOR_NAMES[sv]}, {rtxt}"
        for q, arr in (("V", V), ("SVF", SVF)):
            rows.append(dict(dem=dem["key"], family="horizon", method="skyshade:horizon",
                             settings=settings, quantity=q, default=is_default, time_s=t,
                             time_raw_s=t, timing="core in-process", repeats=n,
                             sectors=ns, sector_value=SECTOR_NAMES[sv], radius=radius,
                             **R.score(arr, q)))
        log(f"  horizon {settings}: {t:.3f} s, V mae {rows[-2]['mae']:.4f} "
            f"p99 {rows[-2]['p99']:.4f}")
    return rows


def multihillshade_rows(dem, z, g, R, log):
    lo, hi, _ = scene_statistics(z, g)
    multihillshade_tile(z[:40, :40], g.rows(0, 40), sky_samples_for_count(25))
    multihillshade_tile(z[:40, :40], g.rows(0, 40), sky_samples_for_count(25), shadows=False)
    rows = []
    for shadows in (True, False):
        for n in MH_COUNTS:
            s = sky_samples_for_count(n)
            rad, curv = 0.0, False
            if shadows and hi > lo:
                rad, curv = plan_radius(shadow_radius(hi - lo, s.ring_inclinations[0]), z, g)
            V, t, k = timed(lambda: multihillshade_tile(z, g, s, shadows, radius=rad,
                                                        curvature=curv))
            settings = f"SAMPLES {n}, shadows {'on' if shadows else 'off'}"
            rows.append(dict(dem=dem["key"], family="multihillshade" if shadows else
                             "multihillshade-noshadow", method="skyshade:multihillshade",
                             settings=settings, quantity="V",
                             default=(n == MH_DEFAULT and shadows), time_s=t, time_raw_s=t,
                             timing="tile loop in-process", repeats=k, samples=n,
                             **R.score(V, "V")))
            log(f"  multihillshade {settings}: {t:.3f} s, mae {rows[-1]['mae']:.4f} "
                f"p99 {rows[-1]['p99']:.4f}")
    return rows


# ---------------------------------------------------------------------------
# peers
# ---------------------------------------------------------------------------
def _dpkg_installed(pkg):
    try:
        out = subprocess.run(["dpkg-query", "-W", "-f=${db:Status-Status}", pkg],
                             capture_output=True, text=True)
    except FileNotFoundError:
        return False
    return out.stdout.strip() == "installed"


def ensure_peers(log=print):
    """Install the peers when missing (Debian saga, grass-core, python3-scipy; PyPI rvt-py
    with --no-deps so that pip never touches Debian's numpy).  A failure only prints: the
    peer is then skipped.  SKYSHADE_BENCH_INSTALL=0 installs nothing."""
    if os.environ.get("SKYSHADE_BENCH_INSTALL", "1") == "0":
        log("peers: SKYSHADE_BENCH_INSTALL=0, nothing installed")
        return
    missing = [p for p in APT_PEERS if not _dpkg_installed(p)]
    if missing:
        sudo = [] if os.geteuid() == 0 else ["sudo", "-n"]
        env = dict(os.environ, DEBIAN_FRONTEND="noninteractive")
        log(f"peers: installing Debian packages {' '.join(missing)}")
        try:
            subprocess.run(sudo + ["apt-get", "update"], env=env, check=True,
                           capture_output=True, timeout=600)
            subprocess.run(sudo + ["apt-get", "install", "-y", "--no-install-recommends",
                                   *missing], env=env, check=True, capture_output=True,
                           timeout=900)
        except (subprocess.SubprocessError, OSError) as exc:
            err = getattr(exc, "stderr", b"") or b""
            log(f"peers: apt-get install {' '.join(missing)} failed ({exc}); "
                f"{err.decode(errors='replace')[-300:]} -- those peers are skipped")
    try:
        import rvt.vis  # noqa: F401
    except Exception:
        log(f"peers: installing rvt-py=={RVT_VERSION} from PyPI (--no-deps)")
        try:
            subprocess.run([sys.executable, "-m", "pip", "install", "--no-deps",
                            f"rvt-py=={RVT_VERSION}"], check=True, capture_output=True,
                           timeout=300)
            importlib.invalidate_caches()
        except (subprocess.SubprocessError, OSError) as exc:
            log(f"peers: pip install rvt-py failed ({exc}) -- RVT is skipped")
    import numpy
    if not numpy.__file__.startswith("/usr/lib/python3/dist-packages/"):
        log(f"peers: WARNING numpy now comes from {numpy.__file__}, not Debian's")


def rvt_rows(dem, z, g, R, log):
    try:
        import rvt.vis
        from importlib.metadata import version
        ver = version("rvt-py")
    except Exception as exc:  # not installed: skipped, never faked
        log(f"  RVT skipped: rvt-py not importable ({exc})")
        return [], f"RVT: skipped (rvt-py not importable: {exc})"
    z32 = z.astype(np.float32)
    rows = []
    for n_dir, r_max in dem["rvt"]:
        def run():
            return rvt.vis.sky_view_factor(z32, float(g.dy), compute_svf=True, svf_n_dir=n_dir,
                                           svf_r_max=r_max, svf_noise=0)["svf"]
        svf, t, k = timed(run)
        default = (n_dir, r_max) == (16, 10)
        settings = (f"svf_n_dir {n_dir}, svf_r_max {r_max} px ({r_max * g.dy:g} m)"
                    + (" (RVT defaults)" if default else ""))
        rows.append(dict(dem=dem["key"], family="rvt", method=f"RVT sky_view_factor {ver}",
                         settings=settings, quantity="SVF", default=default, time_s=t,
                         time_raw_s=t, timing="in-process (NumPy, 1 thread)", repeats=k,
                         **R.score(svf, "SVF")))
        log(f"  RVT {settings}: {t:.3f} s, SVF mae {rows[-1]['mae']:.4f}")
    return rows, f"RVT rvt-py {ver}: ran"


def _run(cmd, timeout=900, **kw):
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout,
                          stdin=subprocess.DEVNULL, **kw)
    return proc, time.perf_counter() - t0


def saga_version(exe):
    proc, _ = _run([exe, "--version"], timeout=60)
    m = re.search(r"SAGA Version:\s*(\S+)", proc.stdout + proc.stderr)
    return m.group(1) if m else "?"


def saga_rows(dem, path, z, g, R, log, work):
    exe = shutil.which("saga_cmd")
    if exe is None:
        log("  SAGA skipped: saga_cmd not found (Debian package saga)")
        return [], "SAGA: skipped (saga_cmd not found)"
    ver = saga_version(exe)
    os.makedirs(work, exist_ok=True)
    # the fixed cost of one saga_cmd run (start-up, tool library, GeoTIFF in and out), measured
    # with the analytical hillshade of an 8 x 8 raster, is subtracted from each run
    tiny = os.path.join(work, "tiny.tif")
    gdal.Translate(tiny, gdal.Open(path), srcWin=[0, 0, 8, 8])
    base = []
    for _ in range(3):
        proc, dt = _run([exe, "-f=q", "ta_lighting", "0", f"-ELEVATION={tiny}",
                         f"-SHADE={os.path.join(work, 'tiny_shade.tif')}"])
        if proc.returncode == 0:
            base.append(dt)
    startup = float(np.median(base)) if base else 0.0
    rows = []
    for ndirs, radius in dem["saga"]:
        svf_path = os.path.join(work, f"saga_svf_{ndirs}_{radius:g}.tif")
        vis_path = os.path.join(work, f"saga_vis_{ndirs}_{radius:g}.tif")
        cmd = [exe, "-f=q", "ta_lighting", "3", f"-DEM={path}", f"-VISIBLE={vis_path}",
               f"-SVF={svf_path}", f"-NDIRS={ndirs}", f"-RADIUS={radius:g}", "-METHOD=0"]
        proc, dt = _run(cmd)
        if proc.returncode != 0 or not os.path.exists(svf_path):
            log(f"  SAGA NDIRS {ndirs} failed: {proc.stdout[-400:]} {proc.stderr[-400:]}")
            continue
        t = max(dt - startup, 1e-3)
        default = (ndirs, radius) == (8, 10000.0)
        settings = (f"NDIRS {ndirs}, RADIUS {radius:g} m, METHOD cell size"
                    + (" (SAGA defaults)" if default else ""))
        common = dict(dem=dem["key"], family="saga", method=f"SAGA {ver} ta_lighting 3",
                      settings=settings, default=default, time_s=t, time_raw_s=dt,
                      timing=f"saga_cmd run minus its {startup:.2f} s start-up+I/O (OpenMP)",
                      repeats=1)
        svf = _read(svf_path)
        rows.append(dict(common, quantity="V", **R.score(svf, "V"),
                         note="SAGA's 'Sky View Factor' output is slope-aware (the V integral, "
                              "without the tangent-plane clamp, Zevenbergen-Thorne normals)"))
        vis = _read(vis_path) / 100.0
        rows.append(dict(common, quantity="VIS_LINEAR", **R.score(vis, "VIS_LINEAR"),
                         note="SAGA's 'Visible Sky' / 100 = 1 - mean(horizon)/90 deg, scored "
                              "against the same quantity of the reference (not charted)"))
        log(f"  SAGA {settings}: {dt:.2f} s raw, {t:.2f} s net, V mae {rows[-2]['mae']:.4f}")
    return rows, f"SAGA {ver}: ran (start-up+I/O {startup:.2f} s subtracted)"


def _read(path, band=1):
    ds = gdal.Open(path)
    b = ds.GetRasterBand(band)
    a = b.ReadAsArray().astype(np.float64)
    nd = b.GetNoDataValue()
    if nd is not None:
        a[a == nd] = np.nan
    return a


def grass_rows(dem, path, z, g, R, log, work):
    exe = shutil.which("grass")
    if exe is None:
        log("  GRASS skipped: grass not found (Debian package grass-core)")
        return [], "GRASS: skipped (grass not found)"
    os.makedirs(work, exist_ok=True)
    extent = _extent(z, g)
    lines = ["set -e", f"r.in.gdal --quiet --overwrite input={path} output=dem",
             "g.region raster=dem"]
    configs = []
    for n_dir, maxd in dem["grass"]:
        tag = f"h{n_dir}_{'all' if maxd is None else f'{maxd:g}'}"
        out = os.path.join(work, f"grass_{tag}.tif")
        md = extent if maxd is None else maxd
        step = 360.0 / n_dir
        lines += [
            "t0=$(date +%s.%N)",
            f"r.horizon -d --quiet elevation=dem step={step:g} maxdistance={md:.1f} output={tag}",
            "t1=$(date +%s.%N)",
            f'echo "TIME {tag} $t0 $t1"',
            f"maps=$(g.list type=raster pattern='{tag}_*' separator=comma)",
            f"i.group --quiet group=g{tag} input=$maps",
            f"r.out.gdal --quiet --overwrite -c input=g{tag} output={out} format=GTiff "
            "type=Float32",
        ]
        configs.append((n_dir, maxd, md, tag, out))
    script = os.path.join(work, "grass_run.sh")
    with open(script, "w") as f:
        f.write("\n".join(lines) + "\n")
    ver = "?"
    try:
        vp, _ = _run([exe, "--version"], timeout=60)
        m = re.search(r"GRASS GIS (\S+)", vp.stdout + vp.stderr)
        ver = m.group(1) if m else "?"
    except Exception:
        pass
    with tempfile.TemporaryDirectory() as tmp:
        env = dict(os.environ, HOME=tmp)  # GRASS writes its rc files under HOME
        proc, dt = _run([exe, "--tmp-location", path, "--exec", "bash", script], env=env,
                        timeout=1800)
    times = {m.group(1): float(m.group(3)) - float(m.group(2))
             for m in re.finditer(r"TIME (\S+) (\S+) (\S+)", proc.stdout + proc.stderr)}
    if proc.returncode != 0:
        log(f"  GRASS failed ({proc.returncode}): {proc.stderr[-600:]}")
    rows = []
    for n_dir, maxd, md, tag, out in configs:
        if tag not in times or not os.path.exists(out):
            continue
        ds = gdal.Open(out)
        s = np.zeros(z.shape)
        for b in range(1, ds.RasterCount + 1):
            h = _read(out, b)  # degrees
            s += np.sin(np.radians(np.clip(np.nan_to_num(h, nan=0.0), 0.0, 90.0)))
        svf = 1.0 - s / ds.RasterCount
        svf[~np.isfinite(z)] = np.nan
        settings = (f"step {360.0 / n_dir:g} deg ({n_dir} directions), maxdistance "
                    + ("whole raster" if maxd is None else f"{maxd:g} m"))
        rows.append(dict(dem=dem["key"], family="grass", method=f"GRASS {ver} r.horizon",
                         settings=settings, quantity="SVF", default=False, time_s=times[tag],
                         time_raw_s=times[tag], timing="r.horizon command in a GRASS session "
                         "(1 thread; session, import, export not timed)", repeats=1,
                         note="sky-view factor 1 - mean sin(max(h, 0)) from its horizon maps",
                         **R.score(svf, "SVF")))
        log(f"  GRASS {settings}: {times[tag]:.2f} s, SVF mae {rows[-1]['mae']:.4f}")
    status = f"GRASS {ver}: ran" if rows else f"GRASS {ver}: failed ({proc.returncode})"
    return rows, status


def gdal_rows(dem, path, z, g, R, log):
    src = gdal.Open(path)

    def shade(ds):
        return gdal.DEMProcessing("", ds, "hillshade", format="MEM", multiDirectional=True,
                                  computeEdges=True, alg="Horn").ReadAsArray().astype(np.float64)
    # what it gives on an open plain, so that the scale matches V (1 on a plain)
    flat = gdal.GetDriverByName("MEM").Create("", 16, 16, 1, gdal.GDT_Float32)
    flat.SetGeoTransform(src.GetGeoTransform())
    flat.GetRasterBand(1).Fill(100.0)
    plain = shade(flat)[8, 8] - 1.0
    B, t, k = timed(lambda: shade(src))
    est = (B - 1.0) / plain
    est[B == 0] = np.nan
    row = dict(dem=dem["key"], family="gdal", method=f"GDAL {gdal.__version__} hillshade",
               settings="-multidirectional (altitude 45)", quantity="V", default=True,
               time_s=t, time_raw_s=t, timing="gdal.DEMProcessing in-process", repeats=k,
               note=f"local shading, no horizons; scaled so an open plain is 1 "
                    f"(Byte {plain + 1:.0f} -> 1)",
               **R.score(est, "V"))
    log(f"  GDAL multidirectional: {t:.3f} s, V mae {row['mae']:.4f}")
    return [row], f"GDAL {gdal.__version__}: ran"


# ---------------------------------------------------------------------------
# Pareto fronts and ratios
# ---------------------------------------------------------------------------
CHARTED = ("V", "SVF")


def mark_pareto(rows):
    for metric in ("mae", "p99"):
        for dem in {r["dem"] for r in rows}:
            for q in CHARTED:
                pts = [r for r in rows if r["dem"] == dem and r["quantity"] == q]
                for r in pts:
                    r[f"pareto_{metric}"] = not any(
                        o is not r and o["time_s"] <= r["time_s"] and o[metric] <= r[metric]
                        and (o["time_s"] < r["time_s"] or o[metric] < r[metric]) for o in pts)


def default_row(rows, dem, quantity="V"):
    for r in rows:
        if r["dem"] == dem and r["family"] == "horizon" and r["default"] and \
                r["quantity"] == quantity:
            return r
    return None


def add_ratios(rows):
    """For every row that is not the horizon algorithm: the fastest horizon setting with both
    errors at most as large (and the time ratio), and the time ratio to the horizon default."""
    for r in rows:
        if r["family"] == "horizon" or r["quantity"] not in CHARTED:
            continue
        ours = [h for h in rows if h["family"] == "horizon" and h["dem"] == r["dem"]
                and h["quantity"] == r["quantity"]]
        ok = [h for h in ours if h["mae"] <= r["mae"] and h["p99"] <= r["p99"]]
        if ok:
            best = min(ok, key=lambda h: h["time_s"])
            r["match"] = best["settings"]
            r["speedup_match"] = r["time_s"] / best["time_s"]
        else:
            r["match"] = "none of the horizon settings run reaches both its errors"
        d = default_row(rows, r["dem"], r["quantity"])
        if d is not None:
            r["speedup_default"] = r["time_s"] / d["time_s"]


def _times(r):
    """'N.Nx faster' / 'N.Nx slower' for a time ratio peer / ours."""
    return f"{r:.1f}x faster" if r >= 1 else f"{1 / r:.1f}x slower"


def _fmt_ratio(x):
    return f"{x:.1f}" if x >= 1 else f"{x:.2g}"


def peer_comparisons(rows):
    """One dict per peer run (charted quantities): the peer, the horizon default and the
    cheapest horizon setting at equal or lower error (both mean and p99), with time ratios."""
    out = []
    for dem in DEMS:
        for q in CHARTED:
            d = default_row(rows, dem["key"], q)
            if d is None:
                continue
            for r in rows:
                if r["dem"] != dem["key"] or r["quantity"] != q or r["family"] not in (
                        "rvt", "saga", "grass", "gdal"):
                    continue
                c = dict(dem=dem["key"], quantity=q, peer=r, default=d,
                         default_better=d["mae"] <= r["mae"] and d["p99"] <= r["p99"],
                         ratio_default=r["time_s"] / d["time_s"])
                ours = [h for h in rows if h["family"] == "horizon" and h["dem"] == dem["key"]
                        and h["quantity"] == q and h["mae"] <= r["mae"] and h["p99"] <= r["p99"]]
                if ours:
                    m = min(ours, key=lambda h: h["time_s"])
                    c.update(match=m, ratio_match=r["time_s"] / m["time_s"])
                out.append(c)
    return out


def ratio_lines(rows):
    """Sentences: each peer against the horizon default and its cheapest match."""
    out = []
    for c in peer_comparisons(rows):
        r, d = c["peer"], c["default"]
        s = (f"{c['dem']}, {c['quantity']}: {r['method']} ({r['settings']}): {r['time_s']:.3g} s, "
             f"error {r['mae']:.4f} mean / {r['p99']:.4f} p99. Horizon defaults: "
             f"{d['time_s']:.3g} s, {d['mae']:.4f} / {d['p99']:.4f}, "
             + ("more accurate on both" if c["default_better"] else "NOT more accurate on both")
             + f", {_times(c['ratio_default'])}.")
        if "match" in c:
            s += (f" Cheapest horizon setting at equal or lower error ({c['match']['settings']}): "
                  f"{c['match']['time_s']:.3g} s, {_times(c['ratio_match'])}.")
        else:
            s += " No horizon setting run reaches both its errors."
        out.append(s)
    return out


def ratio_table(rows):
    head = ("| DEM | scored on | peer run | peer time (s) | peer mean / p99 | horizon defaults: "
            "mean / p99 | defaults vs peer | cheapest horizon setting with both errors <= the "
            "peer's | its time (s) | peer time / its time |")
    lines = [head, "|" + "---|" * 10]
    for c in peer_comparisons(rows):
        r, d = c["peer"], c["default"]
        verdict = ("more accurate on both" if c["default_better"] else
                   "**not** more accurate on both") + (
            f", {c['ratio_default']:.1f}x faster" if c["ratio_default"] >= 1 else
            f", {1 / c['ratio_default']:.1f}x slower")
        if "match" in c:
            m = f"{c['match']['settings']} | {_fmt_t(c['match']['time_s'])} | " \
                f"{_fmt_ratio(c['ratio_match'])}"
        else:
            m = "none of the settings run | | "
        lines.append(f"| {c['dem']} | {c['quantity']} | {r['method']}, {r['settings']} | "
                     f"{_fmt_t(r['time_s'])} | {r['mae']:.4f} / {r['p99']:.4f} | "
                     f"{d['mae']:.4f} / {d['p99']:.4f} | {verdict} | {m} |")
    return "\n".join(lines)


# ---------------------------------------------------------------------------
# chart, CSV, markdown
# ---------------------------------------------------------------------------
STYLE = {
    "horizon": dict(color="#1f5fbf", marker="o", label="skyshade:horizon, centre ray, SECTORS 4..256"),
    "horizon-sub": dict(color="#5b8fe0", marker="s", label="skyshade:horizon, mean/max of 4 sub-rays"),
    "horizon-radius": dict(color="#8fb3ee", marker="v", label="skyshade:horizon, SECTORS 32, fixed RADIUS"),
    "multihillshade": dict(color="#2a9d3f", marker="^", label="skyshade:multihillshade, shadows on, SAMPLES 25..529"),
    "multihillshade-noshadow": dict(color="#8fd19e", marker="^", label="skyshade:multihillshade, shadows off"),
    "rvt": dict(color="#e07b00", marker="P", label="RVT sky_view_factor (SVF)"),
    "saga": dict(color="#c0392b", marker="D", label="SAGA Sky View Factor (slope-aware: V)"),
    "grass": dict(color="#7d3c98", marker="X", label="GRASS r.horizon -> SVF"),
    "gdal": dict(color="#555555", marker="*", label="GDAL multidirectional hillshade (no horizons)"),
}


def _style_key(r):
    if r["family"] == "horizon":
        if r.get("radius") is not None:
            return "horizon-radius"
        return "horizon" if r.get("sector_value") == "centre" else "horizon-sub"
    return r["family"]


def _short(r):
    f = r["family"]
    if f == "horizon":
        if r.get("radius") is not None:
            return f"R{r['radius']:g}m"
        return (str(r["sectors"]) if r.get("sector_value") == "centre"
                else f"{r['sectors']}{'mean' if r['sector_value'] == 'mean4' else 'max'}")
    if f.startswith("multihillshade"):
        return str(r["samples"])
    if f == "rvt":
        m = re.search(r"n_dir (\d+), svf_r_max (\d+)", r["settings"])
        return f"{m.group(1)}d r{m.group(2)}" if m else ""
    if f == "saga":
        m = re.search(r"NDIRS (\d+), RADIUS (\S+) m", r["settings"])
        return f"{m.group(1)}d r{m.group(2)}" if m else ""
    if f == "grass":
        m = re.search(r"\((\d+) directions\), maxdistance (.*)", r["settings"])
        return f"{m.group(1)}d {'all' if 'whole' in m.group(2) else m.group(2)}" if m else ""
    return ""


def plot(rows, path, notes):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 4, figsize=(22, 11.5))
    panels = [("V", "mae"), ("V", "p99"), ("SVF", "mae"), ("SVF", "p99")]
    qname = {"V": "diffuse sky shade V", "SVF": "sky-view factor (visible-sky fraction)"}
    mname = {"mae": "mean absolute error", "p99": "99th percentile of |error|"}
    for i, dem in enumerate(DEMS):
        for j, (q, metric) in enumerate(panels):
            ax = axes[i, j]
            pts = [r for r in rows if r["dem"] == dem["key"] and r["quantity"] == q]
            if not pts:
                ax.set_visible(False)
                continue
            for key, st in STYLE.items():
                sel = [r for r in pts if _style_key(r) == key]
                if not sel:
                    continue
                if key in ("horizon", "multihillshade", "multihillshade-noshadow"):
                    sel = sorted(sel, key=lambda r: r.get("sectors") or r.get("samples"))
                    ax.plot([max(r[metric], 1e-6) for r in sel], [r["time_s"] for r in sel],
                            "-" if key != "multihillshade-noshadow" else "--",
                            color=st["color"], lw=1, alpha=0.7)
                ax.scatter([max(r[metric], 1e-6) for r in sel], [r["time_s"] for r in sel],
                           color=st["color"], marker=st["marker"], s=46, zorder=3,
                           edgecolor="none")
                for r in sel:
                    ax.annotate(_short(r), (max(r[metric], 1e-6), r["time_s"]), fontsize=6.5,
                                xytext=(3, 3), textcoords="offset points", color=st["color"])
            front = sorted([r for r in pts if r.get(f"pareto_{metric}")],
                           key=lambda r: r["time_s"])
            if front:
                xs, ys = [], []
                for r in front:
                    if xs:
                        xs.append(xs[-1])
                        ys.append(r["time_s"])
                    xs.append(max(r[metric], 1e-6))
                    ys.append(r["time_s"])
                ax.plot(xs, ys, color="black", lw=0.8, ls=":", zorder=2)
                ax.scatter([max(r[metric], 1e-6) for r in front], [r["time_s"] for r in front],
                           s=130, facecolor="none", edgecolor="black", lw=0.8, zorder=4)
            d = default_row(rows, dem["key"], q)
            if d is not None:
                ax.scatter([max(d[metric], 1e-6)], [d["time_s"]], s=320, marker="*",
                           facecolor="gold", edgecolor="black", zorder=5)
            ax.set_xscale("log")
            ax.set_yscale("log")
            ax.grid(True, which="both", alpha=0.25)
            ax.set_xlabel(f"{mname[metric]} of {q}")
            if j == 0 or j == 2:
                ax.set_ylabel("wall time (s)")
            ax.set_title(f"{dem['title']}\n{qname[q]}: {mname[metric]}", fontsize=9.5)
    from matplotlib.lines import Line2D
    present = {_style_key(r) for r in rows if r["quantity"] in CHARTED}
    handles = [Line2D([], [], color=st["color"], marker=st["marker"], ls="none", markersize=7,
                      label=st["label"]) for key, st in STYLE.items() if key in present]
    handles += [Line2D([], [], marker="o", ls=":", color="black", markerfacecolor="none",
                       markersize=10, label="Pareto front (per panel)"),
                Line2D([], [], marker="*", ls="none", markersize=15, markerfacecolor="gold",
                       markeredgecolor="black", label="skyshade:horizon defaults (SECTORS 32)")]
    fig.legend(handles=handles, loc="lower center", ncol=4, fontsize=8.5, frameon=False,
               bbox_to_anchor=(0.5, 0.065))
    import textwrap
    wrapped = [w for n in notes for w in textwrap.wrap(n, 200, subsequent_indent="  ")]
    fig.text(0.01, 0.005, "\n".join(wrapped), fontsize=7.6, va="bottom", family="monospace")
    fig.suptitle("SkyShade: wall time against error on real DEMs (lower left is better; "
                 "dotted: Pareto front; star: skyshade:horizon defaults)", fontsize=12)
    fig.tight_layout(rect=(0, 0.17, 1, 0.96))
    save_compact(fig, path, 90)
    plt.close(fig)


def save_compact(fig, path, dpi):
    """savefig, then (when Pillow is there: matplotlib depends on it) a 256-colour palette PNG,
    a third of the size of matplotlib's RGBA one."""
    import io
    buf = io.BytesIO()
    fig.savefig(buf, dpi=dpi, format="png")
    os.makedirs(os.path.dirname(path), exist_ok=True)
    try:
        from PIL import Image
    except ImportError:
        with open(path, "wb") as f:
            f.write(buf.getvalue())
        return
    buf.seek(0)
    Image.open(buf).convert("RGB").quantize(colors=256).save(path, optimize=True)


def write_csv(rows, path):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=FIELDS, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})


def _fmt_t(t):
    return f"{t:.3f}" if t < 10 else f"{t:.1f}"


def table_md(rows, compact=False):
    head = ("| DEM | method | settings | scored on | time (s) | mean abs. error | p99 | "
            "Pareto (mae/p99) | x horizon default's time |")
    lines = [head, "|" + "---|" * 9]
    for r in rows:
        if compact and not (r["default"] or r["family"] in ("rvt", "saga", "grass", "gdal")):
            continue
        if compact and r["quantity"] == "VIS_LINEAR":
            continue
        par = "/".join("yes" if r.get(f"pareto_{m}") else "-" for m in ("mae", "p99")) \
            if r["quantity"] in CHARTED else "n/a"
        sp = f"{r['speedup_default']:.1f}" if r.get("speedup_default") else ""
        star = " **(default)**" if r["default"] and r["family"] == "horizon" else ""
        lines.append(f"| {r['dem']} | {r['method']}{star} | {r['settings']} | {r['quantity']} | "
                     f"{_fmt_t(r['time_s'])} | {r['mae']:.4f} | {r['p99']:.4f} | {par} | {sp} |")
    return "\n".join(lines)


HOW_TO_READ = (
    "How to read the chart: each point is one run on the same raster, wall time up, error "
    "right, both logarithmic, so lower left is better. The error is measured at sampled "
    "cells ({cells}) against a dense reference (tests/reference.py: exact horizons "
    "along {naz} azimuths out to the raster's edge, the same raster every method saw). The two "
    "left columns score V, the diffuse sky shade (1 on an open plain); the two right columns "
    "the plain sky-view factor 1 - mean sin(horizon), which is what RVT and GRASS compute (our "
    "SKY_VIEW output is scored there, at the same run time). SAGA's *Sky View Factor* output "
    "is slope-aware (the same integral as V) and is scored on V; GDAL's multidirectional "
    "hillshade sees no horizons and is scored on V after scaling an open plain to 1. Points "
    "ringed and joined by the dotted line are on the Pareto front: nothing else in that panel "
    "is both faster and more accurate. The gold star is skyshade:horizon with its defaults.")


def notes_for_chart(status, meta, saga_note):
    return [
        f"Timing: {meta['machine']}. Ours: core calls in-process after the Numba compile, best of up to 3; "
        f"RVT and GDAL in-process; SAGA: saga_cmd wall time minus its start-up/I-O ({saga_note}).",
        "GRASS: only the r.horizon command is timed inside a GRASS session (session start, import "
        "and export excluded). Ours and SAGA use both cores; RVT, GRASS and GDAL one.",
        f"Reference: {meta['surface']} surface, {N_AZ_REF} azimuths, sampled cells "
        f"{meta['cells']}; "
        "cells sampled away from the edges (margin >= the largest RVT radius).",
        "V = diffuse sky shade (ours; SAGA 'Sky View Factor' is this slope-aware quantity); SVF = plain "
        "visible-sky fraction 1 - mean sin(horizon) (RVT, GRASS, our SKY_VIEW output).",
        "GDAL multidirectional hillshade has no horizons (a local shading), scaled so a plain = 1. "
        "Peers: " + _status_summary(status),
    ]


def _para(text, width=100):
    import textwrap
    return textwrap.fill(text, width, break_on_hyphens=False, break_long_words=False)


def _bullets(items, width=100):
    import textwrap
    return [textwrap.fill(t, width, initial_indent="- ", subsequent_indent="  ",
                          break_on_hyphens=False, break_long_words=False) for t in items]


def verdict_lines(rows):
    """What the chart shows about the horizon defaults, per raster and quantity (generated)."""
    out = []
    comps = peer_comparisons(rows)
    for dem in DEMS:
        for q in CHARTED:
            d = default_row(rows, dem["key"], q)
            if d is None:
                continue
            front = [m for m in ("mae", "p99") if d.get(f"pareto_{m}")]
            where = ("on the Pareto front of both errors" if len(front) == 2 else
                     f"on the Pareto front of the {'mean' if front == ['mae'] else 'p99'} error "
                     "only" if front else "not on the Pareto front")
            cs = [c for c in comps if c["dem"] == dem["key"] and c["quantity"] == q]
            beaten = [c for c in cs if c["default_better"] and c["ratio_default"] >= 1]
            worse_fast = [c for c in cs if c["default_better"] and c["ratio_default"] < 1]
            lost = [c for c in cs if not c["default_better"]]
            s = (f"{dem['key']}, {q}: the horizon defaults ({d['time_s']:.3g} s, mean "
                 f"{d['mae']:.4f}, p99 {d['p99']:.4f}) are {where}")
            if beaten:
                s += ("; more accurate (both errors) and faster than "
                      + ", ".join(f"{_peer_name(c)} ({c['ratio_default']:.1f}x)" for c in beaten))
            if worse_fast:
                s += ("; more accurate than, but slower than, "
                      + ", ".join(f"{_peer_name(c)} (which runs {1 / c['ratio_default']:.1f}x "
                                  f"faster at {c['peer']['mae'] / max(d['mae'], 1e-12):.0f}x our "
                                  "mean error)" for c in worse_fast))
            if lost:
                s += ("; NOT more accurate on both errors than "
                      + ", ".join(f"{_peer_name(c)} ({c['peer']['mae']:.4f} / "
                                  f"{c['peer']['p99']:.4f})" for c in lost))
            if not cs:
                s += "; no peer scored on this quantity ran"
            out.append(s + ".")
    return out


def _peer_name(c):
    r = c["peer"]
    return f"{r['method'].split(' ')[0]} {_short(r)}".strip()


def series_table(rows):
    """Our settings side by side on both rasters: time, mean and p99 of V."""
    keys = []
    for r in rows:
        if r["quantity"] == "V" and r["family"] in ("horizon", "multihillshade",
                                                    "multihillshade-noshadow"):
            k = (r["method"], r["settings"])
            if k not in keys:
                keys.append(k)
    dems = [d["key"] for d in DEMS]
    head = "| method | settings | " + " | ".join(
        f"{d}: time (s) | {d}: mean | {d}: p99" for d in dems) + " |"
    lines = [head, "|" + "---|" * (2 + 3 * len(dems))]
    for method, settings in keys:
        cells = []
        for d in dems:
            r = next((x for x in rows if x["dem"] == d and x["quantity"] == "V"
                      and x["method"] == method and x["settings"] == settings), None)
            cells.append(f"{_fmt_t(r['time_s'])} | {r['mae']:.4f} | {r['p99']:.4f}" if r
                         else " | | ")
        star = " **(default)**" if any(x["default"] for x in rows if x["method"] == method
                                       and x["settings"] == settings) else ""
        lines.append(f"| {method}{star} | {settings} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def write_markdown(rows, path, chart_rel, status, meta, figures=None):
    lines = [
        "# Accuracy and speed: skyshade:horizon, skyshade:multihillshade and the peers",
        "",
        _para("Written by `make bench` (scripts/tradeoff.py and scripts/paper_figures.py) in "
              f"one run on {meta['when']}: {meta['machine']}. Every number below is from that "
              "run; [tradeoff.csv](tradeoff.csv) has every row (and the errors against the "
              "bilinear supremum surface, `mae_sup`, `p99_sup`)."),
        "",
        f"![wall time against error]({chart_rel})",
        "",
        _para(HOW_TO_READ.format(cells=meta["cells"], naz=N_AZ_REF)),
        "",
        "## What it shows",
        "",
    ]
    lines += _bullets(verdict_lines(rows))
    lines += ["", "## Peers against the horizon defaults (same run)", "", ratio_table(rows), ""]
    lines += ["## Our settings", "", series_table(rows), ""]
    lines += ["## Peers", ""] + _bullets(status)
    lines += ["", "## Fairness notes", ""] + _bullets(meta["fairness"])
    lines += ["", "## Every run", "", table_md(rows), ""]
    if figures:
        lines += figures
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


FIG_BEGIN = "<!-- figures:begin -->"
FIG_END = "<!-- figures:end -->"


def existing_figures_section(md_path):
    """The paper-figures section of an earlier tradeoff.md (kept when only the chart is redone)."""
    try:
        text = open(md_path).read()
    except OSError:
        return None
    i, j = text.find(FIG_BEGIN), text.find(FIG_END)
    if i < 0 or j < i:
        return None
    return text[i:j + len(FIG_END)].splitlines()


def readme_block(rows, meta):
    lines = [
        "<!-- tradeoff:begin (written by `make bench`: scripts/tradeoff.py; do not edit by hand) -->",
        "![Wall time against error on Big Tujunga and Delft](help/images/tradeoff.png)",
        "",
        _para(HOW_TO_READ.format(cells=meta["cells"], naz=N_AZ_REF)),
        "",
        _para(f"Measured by `make bench` on {meta['when']} ({meta['machine']}). Every run, the "
              "fairness notes and the paper's Figures 7, 8 and 10 made by the plugin (with their "
              "measured errors) are in [help/tradeoff.md](help/tradeoff.md); every number in "
              "[help/tradeoff.csv](help/tradeoff.csv)."),
        "",
    ]
    lines += _bullets(verdict_lines(rows))
    lines += ["", _para("Each peer against the horizon defaults, and against the cheapest "
                        "horizon setting whose mean and p99 errors are both at most the peer's "
                        "(time ratios from the same run):"), "", ratio_table(rows), "",
              "Our settings on both rasters (error of V):", "", series_table(rows),
              "<!-- tradeoff:end -->"]
    return "\n".join(lines)


def update_readme(block, path=README):
    """Replace the block between the tradeoff markers (or the section's TODO line)."""
    with open(path) as f:
        text = f.read()
    pat = re.compile(r"<!-- tradeoff:begin.*?<!-- tradeoff:end -->", re.S)
    if pat.search(text):
        text = pat.sub(lambda m: block, text)
    else:
        todo = re.compile(r"^TODO \(accuracy against the dense reference.*$", re.M)
        if todo.search(text):
            text = todo.sub(lambda m: block, text, count=1)
        else:
            head = re.compile(r"^## Accuracy and speed\s*$", re.M)
            m = head.search(text)
            if not m:
                print("README: no '## Accuracy and speed' section; not updated")
                return False
            text = text[:m.end()] + "\n\n" + block + "\n" + text[m.end():]
    with open(path, "w") as f:
        f.write(text)
    return True


# ---------------------------------------------------------------------------
# the help pages: generated blocks inside the <!-- tradeoff --> marker of each page
# ---------------------------------------------------------------------------
def _inline_html(text):
    import html as _html
    t = _html.escape(text, quote=False)
    t = re.sub(r"\*\*(.+?)\*\*", r"<b>\1</b>", t)
    t = re.sub(r"`(.+?)`", r"<code>\1</code>", t)
    t = re.sub(r"(?<![\w*])\*([^*\s][^*]*?)\*(?![\w*])", r"<i>\1</i>", t)
    t = re.sub(r"\[(.+?)\]\((.+?)\)", r'<a href="\2">\1</a>', t)
    return t


def md_table_html(md):
    """A pipe table (as written above) as an HTML table."""
    rows = [ln.strip().strip("|").split(" | ") for ln in md.splitlines() if ln.startswith("|")]
    if len(rows) < 2:
        return ""
    head, body = rows[0], rows[2:]
    out = ['<table class="tradeoff">',
           "<tr>" + "".join(f"<th>{_inline_html(c.strip())}</th>" for c in head) + "</tr>"]
    for r in body:
        out.append("<tr>" + "".join(f"<td>{_inline_html(c.strip())}</td>" for c in r) + "</tr>")
    out.append("</table>")
    return "\n".join(out)


HTML_MARK = "<!-- tradeoff -->"
HTML_END = "<!-- /tradeoff -->"


def set_html_block(path, name, html):
    """Put ``html`` in the named block inside the page's tradeoff marker (made by the help
    pages' author for this).  Returns False when the page or its marker is missing."""
    if not os.path.exists(path):
        return False
    text = open(path).read()
    i = text.find(HTML_MARK)
    if i < 0:
        return False
    j = text.find(HTML_END, i)
    if j < 0:  # first time: the bare marker becomes a region
        text = text[:i + len(HTML_MARK)] + "\n" + HTML_END + text[i + len(HTML_MARK):]
        j = text.find(HTML_END, i)
    begin, end = f"<!-- tradeoff:{name} (written by make bench) -->", f"<!-- /tradeoff:{name} -->"
    region = text[i + len(HTML_MARK):j]
    block = f"{begin}\n{html}\n{end}"
    pat = re.compile(re.escape(begin.split(" (")[0]) + r".*?" + re.escape(end), re.S)
    if pat.search(region):
        region = pat.sub(lambda m: block, region)
    else:
        region = region.rstrip("\n") + "\n" + block + "\n"
    text = text[:i + len(HTML_MARK)] + region + text[j:]
    with open(path, "w") as f:
        f.write(text)
    return True


def _chart_html(meta):
    return ("<figure>\n  <img src=\"images/tradeoff.png\" alt=\"Wall time against error on Big "
            "Tujunga and Delft, SkyShade and its peers\" style=\"max-width:100%\">\n"
            f"  <figcaption>{_inline_html(HOW_TO_READ.format(cells=meta['cells'], naz=N_AZ_REF))}"
            f" Measured by <code>make bench</code> on {meta['when']} ({meta['machine']}); every "
            "run in <a href=\"tradeoff.md\">tradeoff.md</a> and "
            "<a href=\"tradeoff.csv\">tradeoff.csv</a>.</figcaption>\n</figure>")


def update_help_html(rows, meta, help_dir=HELP):
    horizon = [r for r in rows if r["family"] == "horizon"]
    mh = [r for r in rows if r["family"].startswith("multihillshade")]
    done = []
    html = (_chart_html(meta) + "\n<ul>\n" + "\n".join(
        f"<li>{_inline_html(v)}</li>" for v in verdict_lines(rows)) + "\n</ul>\n"
        "<p>Each peer against the defaults, and against the cheapest setting whose mean and "
        "p99 errors are both at most the peer's (time ratios from the same run):</p>\n"
        + md_table_html(ratio_table(rows)) + "\n<p>SECTORS, SECTOR_VALUE and RADIUS on both "
        "rasters (error of V):</p>\n" + md_table_html(series_table(horizon)))
    if set_html_block(os.path.join(help_dir, "horizon.html"), "chart", html):
        done.append("horizon.html")
    html = (_chart_html(meta) + "\n<p>SAMPLES with and without cast shadows on both rasters "
            "(error of V), beside the horizon technique's defaults:</p>\n"
            + md_table_html(series_table(mh + [r for r in horizon if r["default"]])))
    if set_html_block(os.path.join(help_dir, "multihillshade.html"), "chart", html):
        done.append("multihillshade.html")
    return done


def machine_description():
    try:
        cpu = next((ln.split(":", 1)[1].strip() for ln in open("/proc/cpuinfo")
                    if ln.startswith("model name")), "?")
    except OSError:
        cpu = "?"
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    import numba
    return (f"{os.cpu_count()} cores ({cpu}), Numba {numba.__version__} with "
            f"{numba.get_num_threads()} threads, load average {load:.1f} at the start")


# ---------------------------------------------------------------------------
# the run
# ---------------------------------------------------------------------------
def run_tradeoff(out_dir=HELP, peers=True, install=True, log=print, update_readme_block=True,
                 figures_md=None, update_html=True):
    """Time and score every method on both rasters; write the CSV, chart and markdown under
    ``out_dir`` (help/) and the README block.  Returns the rows (dicts, FIELDS and more)."""
    t_start = time.perf_counter()
    meta = dict(when=time.strftime("%Y-%m-%d %H:%M"), machine=machine_description())
    # from scratch: no earlier output survives a failed run
    for old in (os.path.join(out_dir, "tradeoff.csv"),
                os.path.join(out_dir, "images", "tradeoff.png")):
        if os.path.exists(old):
            os.remove(old)
    shutil.rmtree(WORK, ignore_errors=True)
    if peers and install:
        ensure_peers(log)
    rows, status = [], []
    surfaces = set()
    cells = []
    for dem in DEMS:
        path = dem["path"]()
        z, g = load(path)
        rr, cc = sample_cells(z, margin=dem["margin"])
        R = Reference(z, g, rr, cc)
        surfaces.add(R.surface)
        cells.append(f"{dem['key']} {len(rr)}")
        log(f"{dem['title']}: {z.shape[1]} x {z.shape[0]} cells, {len(rr)} sampled, "
            f"reference {R.seconds:.1f} s")
        rows += horizon_rows(dem, z, g, R, log)
        rows += multihillshade_rows(dem, z, g, R, log)
        if peers:
            work = os.path.join(WORK, dem["key"])
            for fn in (lambda: rvt_rows(dem, z, g, R, log),
                       lambda: saga_rows(dem, path, z, g, R, log, work),
                       lambda: grass_rows(dem, path, z, g, R, log, work),
                       lambda: gdal_rows(dem, path, z, g, R, log)):
                try:
                    got, st = fn()
                except Exception as exc:  # a broken peer is skipped, never faked
                    got, st = [], f"failed: {type(exc).__name__}: {exc}"
                    log(f"  peer {st}")
                rows += got
                status.append(f"{dem['key']}: {st}")
    meta["surface"] = " and ".join(sorted(surfaces))
    meta["cells"] = ", ".join(cells)
    mark_pareto(rows)
    add_ratios(rows)
    ratios = ratio_lines(rows)
    saga_st = [s for s in status if "SAGA" in s and "subtracted" in s]
    saga_note = ", ".join(f"{s.split(':')[0]} {s.split('(')[-1].rstrip(')')}" for s in saga_st)
    notes = notes_for_chart(_dedupe_status(status), meta, saga_note or "SAGA not run")
    meta["fairness"] = notes[:4]
    chart = os.path.join(out_dir, "images", "tradeoff.png")
    plot(rows, chart, notes)
    write_csv(rows, os.path.join(out_dir, "tradeoff.csv"))
    md = os.path.join(out_dir, "tradeoff.md")
    if figures_md is None:
        figures_md = existing_figures_section(md)
    write_markdown(rows, md, "images/tradeoff.png", _dedupe_status(status), meta, figures_md)
    if update_readme_block:
        update_readme(readme_block(rows, meta))
    if update_html:
        pages = update_help_html(rows, meta, out_dir)
        log(f"help pages updated (inside their <!-- tradeoff --> marker): {', '.join(pages)}")
    import json
    with open(META_JSON, "w") as f:
        json.dump(dict(meta, status=status), f, indent=1)
    log(f"tradeoff: {len(rows)} rows in {time.perf_counter() - t_start:.0f} s -> "
        f"{os.path.relpath(chart, ROOT)}, help/tradeoff.csv, help/tradeoff.md")
    for s in verdict_lines(rows) + ratios:
        log("  " + s)
    run_tradeoff.meta = meta
    run_tradeoff.status = status
    return rows


def _status_summary(status):
    """'ran: RVT rvt-py 2.2.3, ...; skipped: ...' over both rasters."""
    ran, other = [], []
    for st in status:
        what = st.split(": ", 1)[1] if ": " in st else st
        name, _, verdict = what.partition(": ")
        item = name if verdict.startswith("ran") else f"{name} ({verdict})"
        target = ran if verdict.startswith("ran") else other
        if item not in target:
            target.append(item)
    return "ran: " + (", ".join(ran) or "none") + ("; not run: " + "; ".join(other)
                                                   if other else "")


def _dedupe_status(status):
    seen, out = set(), []
    for s in status:
        if s not in seen:
            seen.add(s)
            out.append(s)
    return out


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--no-peers", action="store_true", help="only SkyShade's algorithms")
    parser.add_argument("--no-install", action="store_true", help="install no missing peer")
    parser.add_argument("--no-readme", action="store_true", help="leave README.md alone")
    parser.add_argument("--no-html", action="store_true",
                        help="leave the help pages' <!-- tradeoff --> blocks alone")
    parser.add_argument("--replot", action="store_true",
                        help="redo the chart, markdown, README and help blocks from the last "
                             "run's help/tradeoff.csv (no timing)")
    args = parser.parse_args(argv)
    if args.replot:
        import json
        rows = read_csv(os.path.join(HELP, "tradeoff.csv"))
        meta = json.load(open(META_JSON))
        status = _dedupe_status(meta.pop("status"))
        saga_st = [s for s in status if "SAGA" in s and "subtracted" in s]
        saga_note = ", ".join(f"{s.split(':')[0]} {s.split('(')[-1].rstrip(')')}" for s in saga_st)
        notes = notes_for_chart(status, meta, saga_note or "SAGA not run")
        meta["fairness"] = notes[:4]
        plot(rows, os.path.join(HELP, "images", "tradeoff.png"), notes)
        md = os.path.join(HELP, "tradeoff.md")
        write_markdown(rows, md, "images/tradeoff.png", status, meta,
                       existing_figures_section(md))
        if not args.no_readme:
            update_readme(readme_block(rows, meta))
        if not args.no_html:
            update_help_html(rows, meta)
        return 0
    rows = run_tradeoff(HELP, peers=not args.no_peers, install=not args.no_install,
                        update_readme_block=not args.no_readme, update_html=not args.no_html)
    print(table_md(rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())
