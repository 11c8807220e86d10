"""`make bench`, the cluster row (issue 16): an N x N synthetic DEM (1 m cells, 300 m of
relief) at the defaults in one process vs on a two-worker Dask LocalCluster on this machine,
the bytes a run moves, and on paper, from those measurements, a 100,000 x 100,000 run on 16
and on 64 workers.  `python3 scripts/bench_cluster.py [--size N]` (default 10,000; the
machine's load belongs beside the numbers: it is printed).  Writes help/cluster_bench.md;
`make bench` also puts the rows into help/benchmarks.md."""
import argparse
import math
import os
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TABLE_MD = os.path.join(ROOT, "help", "cluster_bench.md")
sys.path.insert(0, os.path.join(ROOT, "tests"))
import _pkg  # noqa: E402,F401  (the checkout as package "skyshade")


def _dem(path, n):
    import numpy as np
    from osgeo import gdal
    gdal.UseExceptions()  # a program: it sets GDAL's error mode itself
    from synthetic import spectral_fractal
    z = spectral_fractal(n, n, seed=4, relief=300.0).astype(np.float32)
    ds = gdal.GetDriverByName("GTiff").Create(path, n, n, 1, gdal.GDT_Float32,
                                              ["TILED=YES", "COMPRESS=DEFLATE"])
    ds.SetGeoTransform((500000.0, 1.0, 0.0, 5600000.0, 0.0, -1.0))
    ds.GetRasterBand(1).WriteArray(z)
    ds = None


def _timed(fn):
    t = time.perf_counter()
    out = fn()
    return time.perf_counter() - t, out


def task_bytes(job, tile):
    """Bytes one task moves, from the plan alone (no arrays): the worker reads its window
    (float32 file cells) and the first level's region (core/horizon/pyramid.py Pyramid.for_core,
    its 2 x 2 blocks made there), the client sends the windows of the coarser levels
    (float32 blocks) and gets the core back (float32)."""
    from skyshade.core.horizon.pyramid import Pyramid
    read = 4 * tile.read_shape[0] * tile.read_shape[1]
    core = (tile.wr0, tile.wr1, tile.wc0, tile.wc1)
    first = sent = 0
    far = job.plan.far
    if far is not None:
        shape_only = Pyramid(far, [None] * len(far.levels), job.shape, job.geometry)
        for li in range(len(far.factors)):
            region = shape_only.tile_region(li, core)
            if li == 0 and len(far.factors) > 1:
                r0, r1, c0, c1 = shape_only.fine_cells(li, region)
                first = 4 * (r1 - r0) * (c1 - c0)
            else:
                R0, R1, C0, C1 = region
                sent += 4 * (R1 - R0) * (C1 - C0)
    return dict(read=read, first_level_read=first, sent=sent,
                result=4 * (tile.wr1 - tile.wr0) * (tile.wc1 - tile.wc0))


def estimate(job, worker_s_per_cell, n_workers, size=100_000):
    """Tasks, bytes moved and hours of a size x size run of the same scene (relief, slopes,
    1 m cells), planned as QGIS plans it, from the measured worker seconds per read cell of
    the cluster run (its first-level reads included).  The moved bytes are summed over the
    tasks (edge tiles read less)."""
    from skyshade.core.run import jobs, planning
    from skyshade.core.geometry import GridGeometry
    g = GridGeometry.projected(size, 1.0, 1.0)
    s = job.settings
    plan = planning.plan_horizon_run((size, size), g, job.scene, s["radius"], s["tile_size"],
                                     s["tolerance"], jobs.BYTES_PER_CELL["horizon"])
    big = jobs.Job("horizon", s, (size, size), g, job.scene, plan)
    tot = dict(read=0, first_level_read=0, sent=0, result=0)
    cells = 0
    for t in plan.tiles:
        for k, v in task_bytes(big, t).items():
            tot[k] += v
        cells += t.read_shape[0] * t.read_shape[1]
    biggest = max(plan.tiles, key=lambda t: t.read_shape[0] * t.read_shape[1])
    most = task_bytes(big, biggest)
    return dict(workers=n_workers, tasks=len(plan.tiles), far=plan.far, **{
        f"{k}_gb": v / 1e9 for k, v in tot.items()}, sent_mb_task=most["sent"] / 1e6,
        first_mb_task=most["first_level_read"] / 1e6,
        hours=cells * worker_s_per_cell / n_workers / 3600.0)


def bench_cluster(n=10_000, workers=2):
    from skyshade.cluster import DaskExecutor
    from skyshade.core.run import api, jobs
    from skyshade.core.run.rasters import GdalSource
    tmp = tempfile.mkdtemp(prefix="skyshade-bench-cluster-")
    dem = os.path.join(tmp, "dem.tif")
    _dem(dem, n)
    src = GdalSource(dem)
    job = jobs.plan_job("horizon", src, jobs.horizon_settings())
    load = os.getloadavg()[0]
    single_s, _ = _timed(lambda: api.horizon_file(dem, os.path.join(tmp, "one.tif")))
    # the workers import the checkout as skyshade: set in dask's config, which read the
    # environment when dask was first imported (make bench imports it before this row)
    import dask
    dask.config.set({"distributed.worker.preload": ["_pkg"]})
    os.environ["PYTHONPATH"] = os.path.join(ROOT, "tests")
    ex = DaskExecutor(workers=workers)
    try:
        cluster_s, _ = _timed(lambda: api.horizon_file(dem, os.path.join(tmp, "two.tif"),
                                                       executor=ex))
        peak = ex.client.run(_peak_rss)
    finally:
        ex.close()
    load = max(load, os.getloadavg()[0])
    m = ex.moved
    per_task = [task_bytes(job, t) for t in job.plan.tiles]
    mib = 2 ** 20
    read_cells = sum(t.read_shape[0] * t.read_shape[1] for t in job.plan.tiles)
    rows = [(f"{n:,} x {n:,} synthetic at defaults, one process vs {workers}-worker "
             f"LocalCluster (load up to {load:.1f})",
             f"{single_s:.1f} s vs {cluster_s:.1f} s (ratio {cluster_s / single_s:.2f}); "
             f"{m['tiles']} tiles; per tile moved: the coarse levels' windows "
             f"{m.get('window_bytes', 0) / m['tiles'] / mib:.1f} MiB from the client, the "
             f"result {m.get('result_bytes', 0) / m['tiles'] / mib:.1f} MiB back (float32 "
             f"cores); read by the worker from the file: its window "
             f"{max(b['read'] for b in per_task) / mib:.0f} MiB and the first level's region "
             f"{max(b['first_level_read'] for b in per_task) / mib:.0f} MiB (at most); peak "
             f"RSS per worker {max(peak.values()) / 2 ** 30:.2f} GiB")]
    worker_s_per_cell = cluster_s * workers / read_cells
    for w in (16, 64):
        e = estimate(job, worker_s_per_cell, w)
        rows.append((f"paper: 100,000 x 100,000 on {w} workers",
                     f"{e['tasks']:,} tasks; read by the workers {e['read_gb']:,.0f} GB of "
                     f"windows and {e['first_level_read_gb']:,.0f} GB for the first level "
                     f"({e['first_mb_task']:.0f} MB a task); sent by the client "
                     f"{e['sent_gb']:,.0f} GB of coarse windows ({e['sent_mb_task']:.0f} MB a "
                     f"task); results {e['result_gb']:,.0f} GB to the client; memory per "
                     f"worker one tile and its windows (as at {n:,}^2); ~{e['hours']:.1f} h"))
    write_table(rows)
    return rows


def _peak_rss():
    """This process's peak resident bytes (on each worker, through Client.run): VmHWM, not
    ru_maxrss, which Linux carries over an exec from the parent (a spawned worker would
    report the client's own peak)."""
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) * 1024
    return 0


def write_table(rows, path=TABLE_MD):
    import platform
    lines = ["# SkyShade on Dask (scripts/bench_cluster.py)", "",
             f"Written on {time.strftime('%Y-%m-%d')}, {os.cpu_count()} cores "
             f"({platform.processor() or platform.machine()}).  The paper rows scale the "
             "measured worker seconds per read cell to the tiles QGIS would plan for a "
             "100,000^2 raster of the same scene.", "", "| what | measured |", "|---|---|"]
    lines += [f"| {name} | {value} |" for name, value in rows]
    with open(path, "w", encoding="utf-8") as f:
        f.write("\n".join(lines) + "\n")
    print(f"wrote {path}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--size", type=int, default=10_000)
    ap.add_argument("--workers", type=int, default=2)
    a = ap.parse_args()
    for label, value in bench_cluster(a.size, a.workers):
        print(f"{label}: {value}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
