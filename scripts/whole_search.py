"""The whole search on a run of one tile (method.html section 5): what an automatic radius
costs against the unlimited sweep, and how far V moves, in one run.

A run of one tile has no halo to cut, so the unlimited sweep can stand in for an automatic
radius (the tolerance's, or a shadow's exact reach): it sees everything the radius sees and
more.  Two measurements, each the least of 3 wall-clock runs of the core
(``core.horizon.horizons.sky_radiance``, V and SVF, 48 sectors, this process, after
compilation, runs interleaved):

* the crossover: the direct march (method §4.9) at radii of 100 to 256 cells against the
  unlimited sweep, on a spectral fractal (tests/synthetic.py, 1,000 x 1,000, 30 m cells,
  1,500 m relief) and on Big Tujunga (data/, SRTM 30 m), which sets
  core.horizon.direction.WHOLE_SEARCH_COLUMNS;
* at the automatic radius, where it is shorter than the raster: its search (the windowed
  sweep) against the unlimited one, and max / mean |dV| between them, on Colorado (data/,
  GTOPO30) and fractals of 300 and 400 m relief.

Writes the table between ``<!--whole-search-->`` markers in help/method.html (and prints it).

    NUMBA_CACHE_DIR=build/numba-cache .venv/bin/python scripts/whole_search.py [--no-page]
"""
import math
import os
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, "tests"))
sys.path.insert(0, HERE)
import _pkg  # noqa: E402,F401  (the checkout as package skyshade)
from ab_core import read_dem  # noqa: E402
from profile_core import automatic_setting, raster_diagonal  # noqa: E402
import page_table  # noqa: E402
from synthetic import spectral_fractal  # noqa: E402

from skyshade.core.geometry import GridGeometry, curvature_matters  # noqa: E402
from skyshade.core.horizon import direction  # noqa: E402
from skyshade.core.horizon.horizons import DEFAULT_SECTORS, sky_radiance  # noqa: E402

PAGE = os.path.join(ROOT, "help", "method.html")
MARKERS = ("<!--whole-search-->", "<!--/whole-search-->")
CROSSOVER_CELLS = (100, 130, 160, 200, 256)
REPEATS = 3


def fractal(relief):
    return spectral_fractal(1000, 1000, seed=1, relief=relief), GridGeometry.projected(1000, 30.0,
                                                                                       30.0)


def timed(runs):
    """{key: (least wall seconds, V)} of ``runs`` ({key: callable}), interleaved, the order
    alternating."""
    best = {k: (math.inf, None) for k in runs}
    keys = list(runs)
    for repeat in range(REPEATS):
        for k in keys if repeat % 2 == 0 else keys[::-1]:
            t0 = time.perf_counter()
            v = runs[k]()
            best[k] = (min(best[k][0], time.perf_counter() - t0), v)
    return best


def v_of(z, g, radius, curvature=False):
    return lambda: sky_radiance(z, g, DEFAULT_SECTORS, radius=radius, curvature=curvature)[0]


def crossover(name, z, g, log):
    cell = min(g.dx_ref, g.dy)
    runs = {0: v_of(z, g, 0.0)}
    runs.update({c: v_of(z, g, c * cell) for c in CROSSOVER_CELLS})
    best = timed(runs)
    rows = [(name, f"{c} cells", direction.search_method(c * cell, g),
             best[c][0], best[0][0], None, None) for c in CROSSOVER_CELLS]
    for r in rows:
        log(r)
    return rows


def automatic(name, z, g, log):
    radius, curvature = automatic_setting(z, g)
    if not radius > 0:
        return []
    whole_curvature = curvature_matters(raster_diagonal(z, g))
    best = timed({"auto": v_of(z, g, radius, curvature),
                  "whole": v_of(z, g, 0.0, whole_curvature)})
    dv = np.abs(best["auto"][1] - best["whole"][1])
    row = (name, f"automatic, {radius:,.0f} m", direction.search_method(radius, g),
           best["auto"][0], best["whole"][0], float(np.nanmax(dv)), float(np.nanmean(dv)))
    log(row)
    return [row]


def measure(log=print):
    data = os.path.join(ROOT, "data")
    rows = []
    z, g = fractal(1500.0)
    sky_radiance(z[:64, :64], g.rows(0, 64), 4, radius=3000.0)   # compile
    sky_radiance(z[:64, :64], g.rows(0, 64), 4, radius=0.0)
    sky_radiance(z[:64, :64], g.rows(0, 64), 4, radius=30 * 300.0)
    rows += crossover("fractal 1,000^2, 1,500 m relief", z, g, log)
    z, g = read_dem(os.path.join(data, "bigtujunga_srtm1_utm11n_30m.tif"))
    rows += crossover("Big Tujunga 643 x 1,197", z, g, log)
    z, g = read_dem(os.path.join(data, "colorado_gtopo30_wgs84.tif"))
    rows += automatic("Colorado 600 x 600", z, g, log)
    for relief in (300.0, 400.0):
        z, g = fractal(relief)
        rows += automatic(f"fractal 1,000^2, {relief:,.0f} m relief", z, g, log)
    return rows


def table(rows, load):
    out = [f"<!-- scripts/whole_search.py, {time.strftime('%Y-%m-%d %H:%M')}, "
           f"{os.cpu_count()} cores, load average {load:.1f} at the start -->",
           '<table class="data">',
           "<tr><th>raster</th><th>radius</th><th>its search</th><th>time</th>"
           "<th>unlimited sweep</th><th>unlimited / its search</th><th>max |dV|</th>"
           "<th>mean |dV|</th></tr>"]
    for name, radius, method, t, t_whole, dmax, dmean in rows:
        dv = ("<td>-</td><td>-</td>" if dmax is None else
              f"<td>{dmax:.1e}</td><td>{dmean:.1e}</td>")
        out.append(f"<tr><td>{name}</td><td>{radius}</td><td>{method}</td><td>{t:.3f} s</td>"
                   f"<td>{t_whole:.3f} s</td><td>{t_whole / t:.2f}</td>{dv}</tr>")
    out.append("</table>")
    return "\n".join(out)


def main(argv=None):
    return page_table.main(argv, __doc__, measure, table, PAGE, MARKERS)


if __name__ == "__main__":
    sys.exit(main())
