"""The measuring stick of `make bench`'s tradeoff: the rasters, the sampled cells, the dense
reference, the timing rule and the row schema (tradeoff.csv).

Every runner (:mod:`tradeoff_skyshade`, :mod:`tradeoff_peers`) times a call with :func:`timed`
and scores its raster with :meth:`Reference.score`; each result is one row (a dict of
:data:`FIELDS`).
"""
import csv
import inspect
import math
import os
import sys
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

from skyshade.core.geometry import GridGeometry, curvature_matters  # noqa: E402

gdal.UseExceptions()


HELP = os.path.join(ROOT, "help")
WORK = os.path.join(ROOT, "build", "bench", "tradeoff")
README = os.path.join(ROOT, "README.md")
META_JSON = os.path.join(ROOT, "build", "bench", "tradeoff_meta.json")
DELFT = os.path.join(ROOT, "data", "delft_ahn3_dsm_1m.tif")

N_CELLS = 500
SEED = 20240605
N_AZ_REF = 720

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


def write_csv(rows, path):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=FIELDS, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})


def read_band(path, band=1):
    """A raster band as float64, nodata -> NaN."""
    ds = gdal.Open(path)
    b = ds.GetRasterBand(band)
    a = b.ReadAsArray().astype(np.float64)
    nd = b.GetNoDataValue()
    if nd is not None:
        a[a == nd] = np.nan
    return a


def load(path):
    """Heights (float64, nodata -> NaN) and the GridGeometry (projected rasters only)."""
    z = read_band(path)
    gt = gdal.Open(path).GetGeoTransform()
    return np.ascontiguousarray(z), GridGeometry.projected(z.shape[0], gt[1], gt[5])


def sample_cells(z, n=N_CELLS, margin=3, seed=SEED):
    ok = np.zeros(z.shape, bool)
    ok[margin:-margin, margin:-margin] = True
    ok &= np.isfinite(z)
    rng = np.random.default_rng(seed)
    idx = rng.choice(np.flatnonzero(ok), size=min(n, int(ok.sum())), replace=False)
    return np.unravel_index(np.sort(idx), z.shape)


def grid_lines_kw():
    """tests/reference.py's grid-line surface (help/method.html section 3) when this version
    has the switch."""
    params = inspect.signature(ref.dense_horizons).parameters
    return {"grid_lines_only": True} if "grid_lines_only" in params else {}


class Reference:
    """Dense reference at the sampled cells: V, SVF and 1 - mean(Theta)/90 deg.

    ``main``: the exact horizons of tests/reference.py along 720 sector-centre azimuths out to
    the raster's edge, on the grid-line surface of help/method.html section 3 (heights where a
    ray crosses grid lines, straight between them: ``grid_lines_only``).  ``sup``: the supremum over the full
    bilinear surface (adds each grid square's sub-cell twist); given beside it in the CSV
    because on a rough lidar DSM the two surfaces differ by more than the methods do.
    """

    def __init__(self, z, g, rows, cols, n_az=N_AZ_REF):
        self.rows, self.cols = rows, cols
        phis = ref.sector_centres(n_az)
        kw = grid_lines_kw()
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


def timed(fn, quick=1.0, medium=4.0):
    """(result of the first call, best wall seconds, calls): 3 calls under ``quick`` s,
    2 under ``medium`` s, else 1 (:func:`timed_rounds` of one function)."""
    return timed_rounds([fn], quick, medium)[0]


def timed_rounds(fns, quick=1.0, medium=4.0):
    """:func:`timed` of each of ``fns``, its repeats taken in rounds over all of them (the
    first calls, then a second call of each, ...), so that a drift of the machine's speed
    within the run reaches every setting alike: [(result, best wall seconds, calls)]."""
    outs, best = [], []
    for fn in fns:
        t0 = time.perf_counter()
        outs.append(fn())
        best.append(time.perf_counter() - t0)
    calls = [3 if b < quick else 2 if b < medium else 1 for b in best]
    for r in range(1, max(calls, default=1)):
        for i, fn in enumerate(fns):
            if calls[i] > r:
                t0 = time.perf_counter()
                fn()
                best[i] = min(best[i], time.perf_counter() - t0)
    return list(zip(outs, best, calls))


def raster_extent(z, g):
    return math.hypot(z.shape[1] * float(g.dx_rows.max()), z.shape[0] * g.dy)


def plan_radius(radius, z, g):
    """The plugin's planning (core.run.planning.plan_run): a radius across the raster means an
    unlimited sweep; earth curvature once it drops terrain by more than 0.1 m."""
    extent = raster_extent(z, g)
    if not radius > 0:
        radius = g.min_cell
    if radius >= extent:
        radius = 0.0
    return radius, curvature_matters(radius if radius > 0 else extent)
