"""Accuracy of the horizon core on real and fractal DEMs against a dense reference.

For a few hundred cells (fixed seed, a margin from the edges), V from
``sky_radiance`` at default settings (48 sectors, centre rays, whole raster)
is compared with the reference of tests/reference.py, computed for each
sampled cell along 720 azimuths out to the edge of the same raster, with
method.html §2 and the same Horn normals.  Targets: mean |dV| <= 0.002
and 99th percentile <= 0.01.  Beside it, the same statistics for a
SAGA-style march (nearest cell, one-cell steps, the same sectors), which the core
must beat.  ``pytest -s`` prints the table.

The reference's surface.  The targets are asserted against "ref720": the
exact horizon, along the true ray from the cell's own centre, of the surface
method.html §3 adopts -- heights where the ray crosses grid lines (where
the bilinear surface is linear), straight between them.  The table also
gives "bilinear sup": the supremum over the full bilinear surface (the limit
of a fine-step bilinear march), which adds the sub-cell twist of each grid
square, including the first square's slope right at the cell.  On rough
terrain the two surfaces differ by more than the targets (lidar DSM: mean
0.017, p99 0.21), so the targets only make sense against one of them.
"refNs" (the reference at the core's own azimuths) separates the azimuth
sampling error from the horizon error.

A DEM on which the present core misses a target is kept, marked
``xfail(strict=True)`` with the numbers measured when the test was written;
SKYSHADE_MEASURE=1 runs without the marks.
"""
import functools
import os
import pathlib
import sys
import time

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
import _pkg  # noqa: E402,F401  (registers the repository root as package "skyshade")
import reference as ref  # noqa: E402
import synthetic as S  # noqa: E402

from skyshade.core.geometry import GridGeometry  # noqa: E402
from skyshade.core.horizon.horizons import DEFAULT_SECTORS, sky_radiance  # noqa: E402

DATA = ROOT / "data"
N_CELLS = 300
MARGIN = 3
SEED = 20240601
MEAN_TARGET = 0.002
P99_TARGET = 0.01

DEMS = {
    "bigtujunga": "bigtujunga_srtm1_utm11n_30m.tif",   # SRTM 30 m, projected
    "delft": "delft_ahn3_dsm_1m.tif",                  # lidar DSM 1 m, buildings, nodata
    "colorado": "colorado_gtopo30_wgs84.tif",          # GTOPO30, geographic degrees
}
FRACTALS = {
    # 128 x 128 at 30 m; median Horn slope 17 deg and 24 deg
    "fractal-smooth": dict(beta=4.4, relief=600.0),
    "fractal-rough": dict(beta=3.6, relief=600.0),
}

# measured when written: mean / p99 of |dV| against ref720 (none at present; before the
# near field of each cell's own ray, the Delft lidar gave 0.0108 / 0.096 at 32 sectors)
KNOWN_FAILURES = {}


def load_dem(path):
    """Heights (float64, nodata -> NaN) and the GridGeometry from the geotransform
    (geographic when the CRS is geographic: metric dx per row)."""
    from osgeo import gdal
    gdal.UseExceptions()
    ds = gdal.Open(str(path))
    band = ds.GetRasterBand(1)
    z = band.ReadAsArray().astype(np.float64)
    nodata = band.GetNoDataValue()
    if nodata is not None:
        z[z == nodata] = np.nan
    z[z == -9999.0] = np.nan
    gt = ds.GetGeoTransform()
    assert gt[2] == 0 and gt[4] == 0, "north-up rasters only"
    srs = ds.GetSpatialRef()
    if srs is not None and srs.IsGeographic():
        g = GridGeometry.geographic(z.shape[0], gt[3], gt[1], gt[5])
    else:
        g = GridGeometry.projected(z.shape[0], gt[1], gt[5])
    return np.ascontiguousarray(z), g


def sample_cells(z, n=N_CELLS, margin=MARGIN, seed=SEED):
    ok = np.zeros(z.shape, bool)
    ok[margin:-margin, margin:-margin] = True
    ok &= ~np.isnan(z)
    rng = np.random.default_rng(seed)
    idx = rng.choice(np.flatnonzero(ok), size=min(n, int(ok.sum())), replace=False)
    return np.unravel_index(np.sort(idx), z.shape)


def stats(a, b):
    e = np.abs(np.asarray(a) - np.asarray(b))
    e = e[np.isfinite(e)]
    return dict(mean=float(e.mean()), p99=float(np.percentile(e, 99)), max=float(e.max()),
                bias=float(np.mean(np.asarray(a) - np.asarray(b))))


@functools.lru_cache(maxsize=None)
def evaluate(name):
    """All numbers for one DEM (cached across the tests of this module)."""
    if name in FRACTALS:
        z, g = S.fractal_dem(128, 128, cell=30.0, seed=5, **FRACTALS[name])
    else:
        path = DATA / DEMS[name]
        if not path.exists():
            pytest.skip(f"{path} missing")
        z, g = load_dem(path)
    rows, cols = sample_cells(z)
    t0 = time.perf_counter()
    V, SVF = sky_radiance(z, g)
    t1 = time.perf_counter()
    Vr, Sr = ref.dense_radiance(z, g, rows, cols, n_az=720, grid_lines_only=True)
    t2 = time.perf_counter()
    Vb, Sb = ref.dense_radiance(z, g, rows, cols, n_az=720)
    Vrn, Srn = ref.dense_radiance(z, g, rows, cols, n_az=DEFAULT_SECTORS,
                                    grid_lines_only=True)
    Vs, Ss = ref.saga_radiance(z, g, rows, cols, n_az=DEFAULT_SECTORS)
    t3 = time.perf_counter()
    Vo, So = V[rows, cols], SVF[rows, cols]
    return dict(
        shape=z.shape, cells=len(rows),
        ours=stats(Vo, Vr), saga=stats(Vs, Vr), ours_vs_refns=stats(Vo, Vrn),
        refns=stats(Vrn, Vr), ours_bilinear=stats(Vo, Vb), saga_bilinear=stats(Vs, Vb),
        surfaces=stats(Vb, Vr), ours_svf=stats(So, Sr), saga_svf=stats(Ss, Sr),
        times=(t1 - t0, t2 - t1, t3 - t2),
    )


def table(name, r):
    lines = [f"\n{name} {r['shape'][0]}x{r['shape'][1]}, {r['cells']} cells "
             f"(ours {r['times'][0]:.1f} s whole raster, ref720 {r['times'][1]:.1f} s, "
             f"the rest {r['times'][2]:.1f} s)",
             f"  {'|dV| against ref720':<34}{'mean':>8}{'p99':>8}{'max':>8}{'bias':>9}"]
    ns = DEFAULT_SECTORS
    for label, key in ((f"ours ({ns} sectors)", "ours"),
                       (f"SAGA-style ({ns}, nearest cell)", "saga"),
                       (f"ours against ref{ns}", "ours_vs_refns"),
                       (f"ref{ns} (azimuth sampling only)", "refns"),
                       ("ours against bilinear sup", "ours_bilinear"),
                       ("SAGA-style against bilinear sup", "saga_bilinear"),
                       ("bilinear sup (surface model)", "surfaces"),
                       ("SVF ours", "ours_svf"),
                       ("SVF SAGA-style", "saga_svf")):
        s = r[key]
        lines.append(f"  {label:<34}{s['mean']:8.4f}{s['p99']:8.4f}{s['max']:8.4f}"
                     f"{s['bias']:+9.4f}")
    return "\n".join(lines)


def _params(test):
    out = []
    for name in list(FRACTALS) + list(DEMS):
        marks = [] if name in FRACTALS else [pytest.mark.slow]
        known = KNOWN_FAILURES.get(name, {}).get(test)
        if known and not os.environ.get("SKYSHADE_MEASURE"):
            marks.append(pytest.mark.xfail(strict=True, reason=known))
        out.append(pytest.param(name, id=name, marks=marks))
    return out


@pytest.mark.parametrize("name", _params("targets"))
def test_accuracy_targets(name):
    r = evaluate(name)
    print(table(name, r))
    s = r["ours"]
    assert s["mean"] <= MEAN_TARGET and s["p99"] <= P99_TARGET, (
        f"{name}: mean |dV| {s['mean']:.4f} (target {MEAN_TARGET}), p99 {s['p99']:.4f} "
        f"(target {P99_TARGET}), max {s['max']:.4f}; SAGA-style mean {r['saga']['mean']:.4f} "
        f"p99 {r['saga']['p99']:.4f}")


@pytest.mark.parametrize("name", _params("saga"))
def test_beats_saga_style(name):
    r = evaluate(name)
    o, s = r["ours"], r["saga"]
    assert o["mean"] < s["mean"] and o["p99"] < s["p99"], (
        f"{name}: ours mean {o['mean']:.4f} p99 {o['p99']:.4f}, SAGA-style mean "
        f"{s['mean']:.4f} p99 {s['p99']:.4f}")


def test_reference_is_exact_on_a_plane():
    """The reference machinery itself: a tilted plane at 720 azimuths gives the closed
    form to quadrature accuracy, and the SAGA-style march is exact along the axes."""
    z, g, pts = S.tilted_plane(35, 70, n=41, dx=10.0)
    rows = [p[0] for p in pts]
    cols = [p[1] for p in pts]
    V, _ = ref.dense_radiance(z, g, rows, cols, n_az=720)
    assert np.abs(V - pts[0][2]).max() < 1e-6
    H = ref.saga_horizons(z, g, [20], [20], phis=np.radians([0.0, 90.0, 180.0, 270.0]))
    p, q = ref.horn_gradient(z, g.dx_rows, g.dy)
    expect = p[20, 20] * np.sin(np.radians([0, 90, 180, 270])) + \
        q[20, 20] * np.cos(np.radians([0, 90, 180, 270]))
    assert np.allclose(H[0], expect, atol=1e-12)
