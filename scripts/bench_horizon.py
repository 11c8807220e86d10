"""Benchmarks of the horizon core and of skyshade:horizon (issue: 'fast and exact').

Prints, in one run on this machine:
* ns per cell and direction of the core, 1000 x 1000 fractal DEM, 32 sectors, unlimited radius;
* wall time of the paper's case (500 x 500 at 64 sectors) in the core, after compile;
* the same case end to end through qgis_process with a warm Numba cache;
* RVT's sky_view_factor (PyPI rvt-py, 32 directions, 100-cell radius) on the same DEM, and the ratio;
* peak memory of a 10,000 x 10,000 run through qgis_process.
"""
import math
import os
import resource
import subprocess
import sys
import time

import numpy as np
from osgeo import gdal

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "tests"))
import _pkg  # noqa: E402,F401
import bench  # noqa: E402
import qgisenv  # noqa: E402
from skyshade.core.geometry import GridGeometry  # noqa: E402
from skyshade.core.horizon.horizons import sky_radiance  # noqa: E402
from synthetic import spectral_fractal as fractal  # noqa: E402

gdal.UseExceptions()


def read(path):
    ds = gdal.Open(path)
    b = ds.GetRasterBand(1)
    z = b.ReadAsArray().astype(np.float64)
    nd = b.GetNoDataValue()
    if nd is not None:
        z[z == nd] = np.nan
    gt = ds.GetGeoTransform()
    return z, GridGeometry.projected(z.shape[0], gt[1], gt[5])


def best_of(fn, repeats=3):
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def core_ns_per_cell_direction(n=1000, sectors=32):
    z = fractal(n, n, seed=1)
    g = GridGeometry.projected(n, 30.0, 30.0)
    sky_radiance(z[:64, :64], g.rows(0, 64), 4)  # compile / load the cache
    t = best_of(lambda: sky_radiance(z, g, sectors), 2)
    return t, t / (n * n * sectors) * 1e9


def paper_case(path, sectors=64):
    z, g = read(path)
    sky_radiance(z[:64, :64], g.rows(0, 64), 4)
    return best_of(lambda: sky_radiance(z, g, sectors), 3)


def rvt_time(path, n_dir=32, r_max=100):
    try:
        import rvt.vis
    except Exception as exc:  # not installed: skipped, never faked
        return None, f"rvt-py not importable ({exc})"
    z, g = read(path)
    z = np.nan_to_num(z, nan=float(np.nanmin(z)))
    t = best_of(lambda: rvt.vis.sky_view_factor(z, g.dy, compute_svf=True, svf_n_dir=n_dir,
                                                svf_r_max=r_max), 1)
    return t, "rvt.vis.sky_view_factor"


def big_dem(path, n=10000, cell=30.0, block=1000):
    """A 10k x 10k fractal-looking DEM written block by block (never whole in memory)."""
    if os.path.exists(path):
        return path
    # written under another name and renamed when whole: a run stopped halfway leaves
    # no DEM of empty (nodata) blocks for the next run to take
    part = path + ".part.tif"
    drv = gdal.GetDriverByName("GTiff")
    ds = drv.Create(part, n, n, 1, gdal.GDT_Float32,
                    ["TILED=YES", "COMPRESS=DEFLATE", "PREDICTOR=3", "BIGTIFF=YES"])
    ds.SetGeoTransform([500000.0, cell, 0, 4000000.0, 0, -cell])
    ds.SetProjection(gdal.Open(bench.BIG_TUJUNGA).GetProjection())
    rng = np.random.default_rng(4)
    waves = [(rng.uniform(0, 2 * np.pi), rng.uniform(0, 2 * np.pi), 2.0 ** -o * 800.0,
              2 * np.pi * 2.0 ** o / 20000.0, rng.uniform(0, 2 * np.pi)) for o in range(9)
             for _ in range(3)]
    band = ds.GetRasterBand(1)
    band.SetNoDataValue(-9999)
    for r0 in range(0, n, block):
        yy, xx = np.mgrid[r0:r0 + block, 0:n] * cell
        z = np.zeros((block, n))
        for ang, ph, amp, k, ph2 in waves:
            u = xx * math.cos(ang) + yy * math.sin(ang)
            z += amp * np.sin(k * u + ph) * np.cos(0.7 * k * (yy * math.cos(ang) - xx * math.sin(ang)) + ph2)
        band.WriteArray(z.astype(np.float32), 0, r0)
    ds = None
    os.replace(part, path)
    return path


def peak_memory_qgis_process(path, radius=3000.0, sectors=8):
    """Peak RSS (bytes) of qgis_process running skyshade:horizon on ``path``."""
    env = bench.bench_env()
    out = os.path.join(bench.BUILD, "big_out.tif")
    args = [qgisenv.qgis_process_executable(), "run", "skyshade:horizon", f"--INPUT={path}",
            "--BAND=1", f"--SECTORS={sectors}", f"--RADIUS={radius}", f"--OUTPUT={out}"]
    t0 = time.perf_counter()
    before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    proc = subprocess.run(args, env=env, capture_output=True, text=True)
    dt = time.perf_counter() - t0
    if proc.returncode != 0:
        raise RuntimeError(proc.stdout[-2000:] + proc.stderr[-2000:])
    peak = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    if peak <= before:
        raise RuntimeError("could not measure: an earlier child had a larger peak")
    return peak * 1024, dt


def main():
    os.makedirs(bench.BUILD, exist_ok=True)
    # rvt-py first, so that a fresh machine's first pass has the RVT row too
    import tradeoff_peers
    tradeoff_peers.ensure_rvt()
    rows = []
    t, ns = core_ns_per_cell_direction()
    rows.append(("core, 1000 x 1000 fractal, 32 sectors, unlimited radius",
                 f"{t:.2f} s = {ns:.1f} ns per cell and direction (target <= 60)"))
    crop = bench.crop(size=500)
    tp = paper_case(crop)
    rows.append(("core, paper's case: 500 x 500 Big Tujunga, 64 sectors",
                 f"{tp:.3f} s (target < 1 s; the paper: 10 min)"))
    q = bench.qgis_process_time("skyshade:horizon", crop, {"SECTORS": 64}, repeats=3)
    inner = f", of which the algorithm {min(q['algorithm_s']):.2f} s" if q["algorithm_s"] else ""
    rows.append(("qgis_process end to end, same case, warm cache",
                 f"{q['median']:.2f} s{inner} (qgis_process start-up {bench.startup_time():.2f} s)"))
    # RVT at its 100-cell radius, ours unlimited, same 500 x 500 DEM and 32 directions
    t32 = best_of(lambda: sky_radiance(*read(crop), 32), 3)
    tr, how = rvt_time(crop)
    if tr is None:
        rows.append(("RVT sky_view_factor, 32 dirs, 100-cell radius", f"skipped: {how}"))
    else:
        rows.append(("RVT sky_view_factor, 32 dirs, 100-cell radius",
                     f"{tr:.2f} s vs ours {t32:.3f} s unlimited: {tr / t32:.1f}x (target >= 10x)"))
    if os.environ.get("SKYSHADE_BENCH_BIG", "1") != "0":
        big = big_dem(os.path.join(bench.BUILD, "fractal_10000.tif"))
        peak, dt = peak_memory_qgis_process(big)
        rows.append(("peak memory, 10,000 x 10,000 through qgis_process (RADIUS 3 km, 8 sectors)",
                     f"{peak / 2**30:.2f} GiB in {dt:.0f} s (target < 1.5 GB; "
                     f"one float32 copy of the raster is 0.37 GiB)"))
    width = max(len(r[0]) for r in rows)
    for name, value in rows:
        print(f"{name:<{width}}  {value}")
    return rows


if __name__ == "__main__":
    main()
