"""The far field against the exact unlimited sweep (method.html section 5.1).

Prints a table: per raster, the far field's levels and bound, mean / p99 /
max |dV| and |dSVF| against the unlimited full-resolution sweep at the same
sectors, the max |dV| of the cells at least EDGE cells from the raster's edge, and
the wall time of each (same process, interleaved).  Where the full-resolution
window spans at most DIRECT_MARCH_COLUMNS columns it is the direct march (method §4.9),
exact on the grid-line surface: an edge cell's ray that leaves through the last cell's
outer half has nothing known ahead there, where the reference sweep's lines still see terrain.  Run by
``make bench``; alone: ``python scripts/far_field_accuracy.py [--quick]``.
"""
import argparse
import pathlib
import sys
import time

import numpy as np

#: the cells this close to the raster's edge are left out of the "inner max" column
EDGE = 3

ROOT = pathlib.Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tests"))
import _pkg  # noqa: E402,F401  (registers the repository root as package "skyshade")

from skyshade.core.horizon.far_field import plan_far_field  # noqa: E402
from skyshade.core.geometry import DEFAULT_TOLERANCE, GridGeometry  # noqa: E402
from skyshade.core.horizon.horizons import (HorizonSweep, scene_statistics, sky_radiance)  # noqa: E402
from skyshade.core.horizon.pyramid import Pyramid  # noqa: E402


def fractal(n, relief, seed=7):
    """n x n, 1 m cells: the spectral fractal of the core tests (beta 3), 0..relief m."""
    from synthetic import spectral_fractal
    z = spectral_fractal(n, n, seed=seed, relief=relief, beta=3.0)
    return z, GridGeometry.projected(n, 1.0, 1.0)


def big_tujunga():
    from osgeo import gdal
    gdal.UseExceptions()  # a program: it sets GDAL's error mode itself
    ds = gdal.Open(str(ROOT / "data" / "bigtujunga_srtm1_utm11n_30m.tif"))
    band = ds.GetRasterBand(1)
    z = band.ReadAsArray().astype(np.float64)
    nd = band.GetNoDataValue()
    if nd is not None:
        z[z == nd] = np.nan
    gt = ds.GetGeoTransform()
    return z, GridGeometry.projected(z.shape[0], gt[1], gt[5])


def block_mean(z, factor):
    """float32 mean of each factor x factor block (NaN ignored): the alternative to
    the maximum, for comparison only (method §5.1)."""
    n, m = z.shape
    a, b = -(-n // factor), -(-m // factor)
    pad = np.full((a * factor, b * factor), np.nan)
    pad[:n, :m] = z
    blocks = pad.reshape(a, factor, b, factor)
    ok = np.isfinite(blocks)
    with np.errstate(invalid="ignore"):
        mean = np.where(ok, blocks, 0.0).sum(axis=(1, 3)) / ok.sum(axis=(1, 3))
    return mean.astype(np.float32)


def compare(name, z, g, sectors, tolerance=DEFAULT_TOLERANCE, block="max"):
    lo, hi, steep = scene_statistics(z, g)
    plan = plan_far_field(z.shape, g, hi - lo, steep, tolerance=tolerance, min_cells=0)
    if plan is None:
        print(f"| {name} | plain sweep (no far field) | | | | | | | | |")
        return None
    if plan_far_field(z.shape, g, hi - lo, steep, tolerance=tolerance) is None:
        name += " (far field forced: the default is the plain sweep)"
    t0 = time.perf_counter()
    pyr = Pyramid.from_array(z, g, plan)
    if block == "mean":
        pyr = Pyramid(plan, [block_mean(z, f) for f in plan.factors], z.shape, g)
        name += ", block MEAN"
    t_pyr = time.perf_counter() - t0
    t0 = time.perf_counter()
    V1, S1 = sky_radiance(z, g, sectors, sweep=HorizonSweep(z, g, far_field=pyr))
    t_far = time.perf_counter() - t0
    t0 = time.perf_counter()
    V0, S0 = sky_radiance(z, g, sectors)
    t_exact = time.perf_counter() - t0
    ok = np.isfinite(V0) & np.isfinite(V1)
    dv = np.abs(V1 - V0)[ok]
    ds = np.abs(S1 - S0)[ok]
    inner = (slice(EDGE, -EDGE), slice(EDGE, -EDGE))
    row = dict(name=name, plan=plan.describe(), mean=dv.mean(), p99=np.percentile(dv, 99),
               max=dv.max(), inner_max=float(np.abs(V1 - V0)[inner][ok[inner]].max()),
               svf_mean=ds.mean(), svf_max=ds.max(), t_far=t_far + t_pyr,
               t_exact=t_exact, bound=plan.bound, pyr=pyr.nbytes)
    print(f"| {name} | {plan.k} | {row['mean']:.2e} | {row['p99']:.2e} | {row['max']:.2e} | "
          f"{row['inner_max']:.2e} | {row['svf_mean']:.2e} / {row['svf_max']:.2e} | "
          f"{plan.bound:.2g} | {t_far + t_pyr:.1f} ({t_pyr:.1f}) | {t_exact:.1f} |")
    print(f"|   | {plan.describe()} | | | | | | | | |")
    return row


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--quick", action="store_true", help="a 1,000 x 1,000 fractal only")
    ap.add_argument("--size", type=int, default=4000)
    ap.add_argument("--relief", type=float, default=600.0)
    ap.add_argument("--sectors", type=int, default=48)
    ap.add_argument("--skip-dem", action="store_true")
    ap.add_argument("--mean", action="store_true", help="also block means instead of maxima")
    ap.add_argument("--tolerance", type=float, default=DEFAULT_TOLERANCE,
                    help="the V tolerance the levels are planned for (sets K)")
    a = ap.parse_args(argv)
    print(f"| raster | K | mean dV | p99 dV | max dV | max dV, {EDGE}+ cells from the edge | "
          "dSVF mean / max | bound | far s (pyramid) | exact s |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    rows = []
    n = 1000 if a.quick else a.size
    z, g = fractal(n, a.relief * n / 4000.0 if a.quick else a.relief)
    rows.append(compare(f"fractal {n} x {n}, 1 m", z, g, a.sectors, a.tolerance))
    if a.mean:
        rows.append(compare(f"fractal {n} x {n}, 1 m", z, g, a.sectors, a.tolerance,
                            block="mean"))
    if not (a.quick or a.skip_dem):
        z, g = big_tujunga()
        rows.append(compare("Big Tujunga 30 m", z, g, a.sectors, a.tolerance))
    return rows


if __name__ == "__main__":
    main()
