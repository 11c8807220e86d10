"""The peers of `make bench`'s tradeoff, each run as a user would: RVT's sky-view factor
(PyPI rvt-py, in-process), SAGA's Sky View Factor (saga_cmd), GRASS r.horizon (in a GRASS
session) and GDAL's multidirectional hillshade.  A peer that is not installed or fails is
skipped with a status line, never faked."""
import importlib
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np
from osgeo import gdal

from tradeoff_scoring import raster_extent, read_band, timed


RVT_VERSION = "2.2.3"
APT_PEERS = ("saga", "grass-core", "python3-scipy")


def _dpkg_installed(pkg):
    try:
        out = subprocess.run(["dpkg-query", "-W", "-f=${db:Status-Status}", pkg],
                             capture_output=True, text=True)
    except FileNotFoundError:
        return False
    return out.stdout.strip() == "installed"


def ensure_rvt(log=print):
    """Install PyPI rvt-py (--no-deps) when it is missing; a failure only prints.
    SKYSHADE_BENCH_INSTALL=0 installs nothing."""
    if os.environ.get("SKYSHADE_BENCH_INSTALL", "1") == "0":
        return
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
    ensure_rvt(log)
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
        svf = read_band(svf_path)
        rows.append(dict(common, quantity="V", **R.score(svf, "V"),
                         note="SAGA's 'Sky View Factor' output is slope-aware (the V integral, "
                              "without the tangent-plane clamp, Zevenbergen-Thorne normals)"))
        vis = read_band(vis_path) / 100.0
        rows.append(dict(common, quantity="VIS_LINEAR", **R.score(vis, "VIS_LINEAR"),
                         note="SAGA's 'Visible Sky' / 100 = 1 - mean(horizon)/90 deg, scored "
                              "against the same quantity of the reference (not charted)"))
        log(f"  SAGA {settings}: {dt:.2f} s raw, {t:.2f} s net, V mae {rows[-2]['mae']:.4f}")
    return rows, f"SAGA {ver}: ran (start-up+I/O {startup:.2f} s subtracted)"


def grass_version(exe=None):
    """GRASS's version ("8.2.1"), "?" where it cannot be told."""
    exe = exe or shutil.which("grass")
    try:
        vp, _ = _run([exe, "--version"], timeout=60)
        m = re.search(r"GRASS GIS (\S+)", vp.stdout + vp.stderr)
        return m.group(1) if m else "?"
    except Exception:
        return "?"


def run_grass(path, lines, work, timeout=1800):
    """Run the shell ``lines`` (GRASS commands) in a temporary GRASS location made from the
    raster at ``path`` (its CRS), the script written to ``work``; (CompletedProcess, seconds).
    HOME is a temporary folder: GRASS writes its rc files there."""
    exe = shutil.which("grass")
    os.makedirs(work, exist_ok=True)
    script = os.path.join(work, "grass_run.sh")
    with open(script, "w") as f:
        f.write("\n".join(lines) + "\n")
    with tempfile.TemporaryDirectory() as tmp:
        env = dict(os.environ, HOME=tmp)  # GRASS writes its rc files under HOME
        return _run([exe, "--tmp-location", path, "--exec", "bash", script], env=env,
                    timeout=timeout)


def grass_rows(dem, path, z, g, R, log, work):
    exe = shutil.which("grass")
    if exe is None:
        log("  GRASS skipped: grass not found (Debian package grass-core)")
        return [], "GRASS: skipped (grass not found)"
    os.makedirs(work, exist_ok=True)
    extent = raster_extent(z, g)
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
    ver = grass_version(exe)
    proc, dt = run_grass(path, lines, work, timeout=1800)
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
            h = read_band(out, b)  # degrees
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
