"""Benchmark of the multi-hillshade technique (skyshade:multihillshade's tile loop).

Times 121 and 529 sources on a 500 x 500 crop of Big Tujunga (30 m SRTM), after the Numba
kernels are compiled, with the share spent in GDAL's hillshade, in the shadow sweeps (horizon
sweeps and shadow masks) and in the accumulation; the horizon technique at 64 sectors on the
same cells for reference.  ``bench_multihillshade()`` returns the figures as a dict; run as a
script to print them:

    NUMBA_CACHE_DIR=build/numba-cache .venv/bin/python scripts/bench_multihillshade.py
"""
import json
import os
import sys
import time

import numpy as np
from osgeo import gdal

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, "tests"))
import _pkg  # noqa: E402,F401  (the checkout as package 'skyshade')
from skyshade.core.hillshade.multihillshade import Timing, multihillshade_tile  # noqa: E402
from skyshade.core.geometry import GridGeometry  # noqa: E402
from skyshade.core.horizon.horizons import sky_radiance  # noqa: E402
from skyshade.core.sky.sky_weights import sky_samples_for_count  # noqa: E402

gdal.UseExceptions()

DEM = os.path.join(ROOT, "data", "bigtujunga_srtm1_utm11n_30m.tif")


def load_crop(size=500, col0=300, row0=70, path=DEM):
    ds = gdal.Open(path)
    b = ds.GetRasterBand(1)
    size_c = min(size, ds.RasterXSize - col0)
    size_r = min(size, ds.RasterYSize - row0)
    z = b.ReadAsArray(col0, row0, size_c, size_r).astype(np.float64)
    nd = b.GetNoDataValue()
    if nd is not None:
        z[z == nd] = np.nan
    gt = ds.GetGeoTransform()
    return z, GridGeometry.projected(z.shape[0], gt[1], gt[5])


def bench_multihillshade(counts=(121, 529), size=500, horizon_sectors=64):
    """Seconds per run and the shares of each stage; returns a JSON-able dict."""
    z, g = load_crop(size)
    cells = z.size
    # compile / load every kernel once, on a small window
    multihillshade_tile(z[:40, :40], g.rows(0, 40), sky_samples_for_count(25))
    sky_radiance(z[:40, :40], g.rows(0, 40), 8)
    result = {"dem": os.path.basename(DEM), "shape": list(z.shape), "cells": cells,
              "cpu_count": os.cpu_count(), "gdal": gdal.__version__, "runs": {}}
    for n in counts:
        s = sky_samples_for_count(n)
        timing = Timing()
        t0 = time.perf_counter()
        multihillshade_tile(z, g, s, timing=timing)
        wall = time.perf_counter() - t0
        total = sum(timing.values()) or 1e-12
        result["runs"][str(n)] = {
            "seconds": round(wall, 3),
            "sources": n,
            "horizon_sweeps": timing.sweeps,
            "gdal_s": round(timing["gdal"], 3),
            "shadows_s": round(timing["shadows"], 3),
            "accumulate_s": round(timing["accumulate"], 3),
            "other_s": round(timing["other"], 3),
            "share_gdal": round(timing["gdal"] / total, 3),
            "share_shadows": round(timing["shadows"] / total, 3),
            "share_accumulate": round(timing["accumulate"] / total, 3),
            "ns_per_cell_per_gdal_hillshade": round(1e9 * timing["gdal"] / (n * cells), 1),
            "ns_per_cell_per_sweep": round(
                1e9 * timing["shadows"] / max(1, timing.sweeps * cells), 1),
        }
    t0 = time.perf_counter()
    sky_radiance(z, g, horizon_sectors)
    result["horizon_seconds"] = {str(horizon_sectors): round(time.perf_counter() - t0, 3)}
    return result


if __name__ == "__main__":
    print(json.dumps(bench_multihillshade(), indent=2))
