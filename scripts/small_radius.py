"""Small search radii (method.html section 4.9): the direct march against the line sweep
and against RVT's sky-view factor, the time and the error of each, in one run.

A spectral fractal of 1,000 x 1,000 cells (tests/synthetic.py, 30 m cells, 1,500 m relief,
the issue's scene), 16 directions, the sky-view factor only (SKY_VIEW; V not summed), at
radii of 10 to 400 cells.  SkyShade runs its core (``core.horizon.horizons.sky_radiance``) in this
process after compilation, once as planned (the direct march up to DIRECT_MARCH_COLUMNS
columns) and once with the direct march turned off (the line sweep at every radius); RVT
(PyPI rvt-py, when installed) runs ``rvt.vis.sky_view_factor`` at the same radius and
directions.  Time: the least of 3 wall-clock runs.  Error: |SVF - reference| at 400 cells
sampled away from the edges, the reference tests/reference.py's exact march over the
grid-line crossings (method §3) at the same 16 azimuths and radius (so the quadrature is
the same for all three and only the horizon search differs).  Writes the table between
``<!--small-radius-->`` markers in help/method.html (and prints it).

    NUMBA_CACHE_DIR=build/numba-cache .venv/bin/python scripts/small_radius.py [--no-page]
"""
import os
import sys
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tests"))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import _pkg  # noqa: E402,F401  (the checkout as package skyshade)
import page_table  # noqa: E402
from reference import dense_horizons, sector_centres, svf_from_horizons  # noqa: E402
from synthetic import spectral_fractal  # noqa: E402

from skyshade.core.horizon import direction  # noqa: E402
from skyshade.core.geometry import GridGeometry  # noqa: E402
from skyshade.core.horizon.horizons import sky_radiance  # noqa: E402

PAGE = os.path.join(ROOT, "help", "method.html")
START, END = "<!--small-radius-->", "<!--/small-radius-->"
N, CELL, RELIEF, DIRECTIONS = 1000, 30.0, 1500.0, 16
RADII = (10, 30, 100, 256, 400)
SAMPLED, REPEATS = 400, 3


def best_of(fn, repeats=REPEATS):
    times, out = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return min(times), out


def skyshade_svf(z, g, radius, direct=True):
    kept = direction.DIRECT_MARCH_COLUMNS
    direction.DIRECT_MARCH_COLUMNS = kept if direct else 0
    try:
        return sky_radiance(z, g, DIRECTIONS, radius=radius, radiance=False)[1]
    finally:
        direction.DIRECT_MARCH_COLUMNS = kept


def rvt_svf(z, cells):
    import rvt.vis
    return rvt.vis.sky_view_factor(z.astype(np.float32), CELL, compute_svf=True,
                                   svf_n_dir=DIRECTIONS, svf_r_max=cells,
                                   svf_noise=0)["svf"].astype(np.float64)


def measure(log=print):
    z = spectral_fractal(N, N, seed=1, relief=RELIEF)
    g = GridGeometry.projected(N, CELL, CELL)
    rng = np.random.default_rng(5)
    margin = max(RADII) + 1
    rr = rng.integers(margin, N - margin, SAMPLED)
    cc = rng.integers(margin, N - margin, SAMPLED)
    try:
        import rvt.vis  # noqa: F401
        have_rvt = True
    except Exception as exc:  # not installed: its column stays empty, never faked
        log(f"RVT skipped: {exc}")
        have_rvt = False
    skyshade_svf(z[:64, :64], GridGeometry.projected(64, CELL, CELL), 300.0)  # compile
    skyshade_svf(z[:64, :64], GridGeometry.projected(64, CELL, CELL), 3000.0, direct=False)
    rows = []
    for cells in RADII:
        radius = cells * CELL
        truth = svf_from_horizons(dense_horizons(z, g, rr, cc, phis=sector_centres(DIRECTIONS),
                                                 radius=radius, grid_lines_only=True))
        row = dict(cells=cells, method=direction.search_method(radius, g))
        for key, fn in (("direct", lambda: skyshade_svf(z, g, radius)),
                        ("sweep", lambda: skyshade_svf(z, g, radius, direct=False)),
                        ("rvt", (lambda: rvt_svf(z, cells)) if have_rvt else None)):
            if fn is None:
                continue
            t, svf = best_of(fn)
            row[key] = (t, float(np.mean(np.abs(svf[rr, cc] - truth))))
        log(row)
        rows.append(row)
    return rows


def table(rows, load):
    def cell(row, key):
        if key not in row:
            return "<td>-</td><td>-</td>"
        t, e = row[key]
        return f"<td>{t:.3f} s</td><td>{e:.1e}</td>"
    out = [f"<!-- scripts/small_radius.py, {time.strftime('%Y-%m-%d %H:%M')}, "
           f"{os.cpu_count()} cores, load average {load:.1f} at the start -->",
           "<table>",
           "<tr><th>radius (cells)</th><th>as planned</th><th>time</th><th>mean |dSVF|</th>"
           "<th>line sweep: time</th><th>mean |dSVF|</th><th>RVT: time</th>"
           "<th>mean |dSVF|</th><th>RVT / as planned</th></tr>"]
    for r in rows:
        ratio = f"{r['rvt'][0] / r['direct'][0]:.2f}" if "rvt" in r else "-"
        out.append(f"<tr><td>{r['cells']}</td><td>{r['method']}</td>{cell(r, 'direct')}"
                   f"{cell(r, 'sweep')}{cell(r, 'rvt')}<td>{ratio}</td></tr>")
    out.append("</table>")
    return "\n".join(out)


def main(argv=None):
    return page_table.main(argv, __doc__, measure, table, PAGE, (START, END))


if __name__ == "__main__":
    sys.exit(main())
