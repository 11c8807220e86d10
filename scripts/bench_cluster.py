"""`make bench`, the cluster row (issue 16): an N x N synthetic DEM (1 m cells, 300 m of
relief) at the defaults in one process vs on a two-worker Dask LocalCluster on this machine,
the bytes a run moves, and on paper, from those measurements, a 100,000 x 100,000 run on 16
and on 64 workers.  `python3 scripts/bench_cluster.py [--size N]` (default 10,000; the
machine's load belongs beside the numbers: it is printed)."""
import argparse
import json
import math
import os
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tests"))
import _pkg  # noqa: E402,F401  (the checkout as package "skyshade")


def _dem(path, n):
    import numpy as np
    from osgeo import gdal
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


def estimate(job, single_s, n_workers, size=100_000, cluster_bytes=None):
    """Tasks, bytes moved and hours of a size x size run with this job's tile plan, from the
    measured seconds per read cell of the run in one process (the far field scales with the
    window; the pyramid is sent to every worker once)."""
    tiles = job.plan.tiles
    read = sum(t.read_shape[0] * t.read_shape[1] for t in tiles)
    per_cell = single_s / read
    core = max(t.wr1 - t.wr0 for t in tiles)
    hr, hc = job.plan.halo
    n_tasks = math.ceil(size / core) ** 2
    window = (core + 2 * hr) * (core + 2 * hc)
    # float32 block maxima: 1/f^2 of the cells at the first level, 16/15 of that in all
    from skyshade.core.far_field import FIRST_FACTOR
    pyramid_per_cell = 4.0 / FIRST_FACTOR ** 2 * 16.0 / 15.0
    pyramid = size * size * pyramid_per_cell if job.plan.far is not None else 0.0
    return dict(workers=n_workers, tasks=n_tasks, read_gb=n_tasks * window * 4 / 1e9,
                result_gb=size * size * 4 / 1e9, pyramid_gb_each=pyramid / 1e9,
                pyramid_gb_total=pyramid * n_workers / 1e9,
                hours=n_tasks * window * per_cell / n_workers / 3600.0)


def bench_cluster(n=10_000, workers=2):
    from skyshade.cluster import DaskExecutor
    from skyshade.core import api, jobs
    from skyshade.core.rasters import GdalSource
    tmp = tempfile.mkdtemp(prefix="skyshade-bench-cluster-")
    dem = os.path.join(tmp, "dem.tif")
    _dem(dem, n)
    src = GdalSource(dem)
    job = jobs.plan_job("horizon", src, jobs.horizon_settings())
    load = os.getloadavg()[0]
    single_s, _ = _timed(lambda: api.horizon_file(dem, os.path.join(tmp, "one.tif")))
    os.environ["DASK_DISTRIBUTED__WORKER__PRELOAD"] = json.dumps(["_pkg"])
    os.environ["PYTHONPATH"] = os.path.join(ROOT, "tests")
    ex = DaskExecutor(workers=workers)
    try:
        cluster_s, _ = _timed(lambda: api.horizon_file(dem, os.path.join(tmp, "two.tif"),
                                                       executor=ex))
    finally:
        ex.close()
    m = ex.moved
    rows = [(f"{n:,} x {n:,} synthetic at defaults, one process vs {workers}-worker "
             f"LocalCluster (load {load:.1f})",
             f"{single_s:.1f} s vs {cluster_s:.1f} s (ratio {cluster_s / single_s:.2f}); "
             f"{m['tiles']} tiles; moved: pyramid {m['pyramid_bytes'] / 2**20:.1f} MiB to "
             f"each worker once, results {m.get('result_bytes', 0) / m['tiles'] / 2**20:.1f} "
             "MiB per tile (float32 cores), windows read by the workers from the file")]
    for w in (16, 64):
        e = estimate(job, single_s, w)
        rows.append((f"paper: 100,000 x 100,000 on {w} workers",
                     f"{e['tasks']:,} tasks, windows read {e['read_gb']:,.0f} GB, results "
                     f"{e['result_gb']:,.0f} GB to the client, pyramid {e['pyramid_gb_each']:.1f} "
                     f"GB per worker ({e['pyramid_gb_total']:,.0f} GB in all); "
                     f"~{e['hours']:.1f} h"))
    return rows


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
