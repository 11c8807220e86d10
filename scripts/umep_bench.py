"""SKY_VIEW_COSINE beside UMEP's sky-view factor on the shipped Delft lidar DSM, in one run:
the time of each and its error against the tests' independent reference of the
cosine-weighted quantity, (1/2 pi) int cos^2(max(h, 0)) dphi over the exact horizons of the
grid-line surface at 720 azimuths (tests/reference.py, as tests/test_sky_view_cosine.py
scores it), at the same sampled cells.

UMEP: umepr (PyPI, its Rust core ``rustalgos.skyview``), not a SkyShade dependency.  Its
Python wrapper needs geopandas, rasterio, NumPy 2 and the ``umep`` package; the Rust core
alone imports under Debian's NumPy, so it is installed without dependencies into build/:

    python3 -m pip download --no-deps -d build/wheels umepr==0.0.1b61
    python3 -m pip install --no-deps --target build/umepr build/wheels/umepr-0.0.1b61-*.whl

and called as umepr's ``svf.generate_svf`` calls it: 153 patches (option 2), minimum sun
elevation 5 deg, on the CPU (``shadowing.disable_gpu()``), no vegetation; its
``raster_preprocessing`` (in ``umep``) is replaced by the DSM's nodata filled with its lowest
height and ``amax`` the DSM's whole relief (the reach of its shadow casting: at least
umep's local 99.9th percentile, so no shadow is cut short).  SkyShade: skyshade.horizon(...,
sky_view_cosine=True) at its defaults (48 sectors, automatic radius), compiled first (the
time is a warm run's).  Each time is the median of REPEATS runs in this process.

Writes help/umep_bench.json and the block between help/horizon.html's ``<!--umep-bench-->``
markers (tests/test_sky_view_cosine.py checks the page against the file).

    python3 scripts/umep_bench.py            # measure, rewrite the json and the block
    python3 scripts/umep_bench.py --render   # only rewrite the block from the json
    python3 scripts/umep_bench.py --check    # exit 1 if the block is not the json's
"""
import json
import os
import re
import statistics
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
PAGE = os.path.join(ROOT, "help", "horizon.html")
DATA = os.path.join(ROOT, "help", "umep_bench.json")
UMEPR = os.path.join(ROOT, "build", "umepr")
START, END = "<!--umep-bench-->", "<!--/umep-bench-->"
REPEATS = 3


def _timed(fn):
    times, out = [], None
    for _ in range(REPEATS):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return out, statistics.median(times)


def _score(got, want):
    d = np.asarray(got, dtype=np.float64) - want
    e = np.abs(d)
    return dict(mean=float(e.mean()), p99=float(np.percentile(e, 99)), max=float(e.max()),
                bias=float(d.mean()))


def measure(log=print):
    sys.path.insert(0, os.path.join(ROOT, "tests"))
    sys.path.insert(0, UMEPR)
    import _pkg  # noqa: F401  (the checkout as package skyshade)
    import reference as ref
    from test_reference_accuracy import load_dem, sample_cells
    from test_sky_view_cosine import reference_psi
    try:
        from umepr import rustalgos
    except ImportError as exc:
        raise SystemExit(f"umepr is not installed in {UMEPR} ({exc}); see this script's "
                         "docstring") from None
    import numba

    from skyshade.core.run import api
    path = os.path.join(ROOT, "data", "delft_ahn3_dsm_1m.tif")
    z, g = load_dem(path)
    dx = float(g.dx_ref)
    rows, cols = sample_cells(z)
    want = reference_psi(ref.dense_horizons(z, g, rows, cols, n_az=720, grid_lines_only=True))

    api.horizon(z, cell_size=dx, sky_view_cosine=True)          # compile, not timed
    sky, t_sky = _timed(lambda: api.horizon(z, cell_size=dx, sky_view_cosine=True)
                        .sky_view_cosine)

    rustalgos.shadowing.disable_gpu()
    dsm = np.where(np.isfinite(z), z, np.nanmin(z)).astype(np.float32)
    amax = float(np.nanmax(z) - np.nanmin(z))
    runner = rustalgos.skyview.SkyviewRunner()
    none = np.zeros_like(dsm)   # no vegetation (what umep's preprocessing passes then)
    ret, t_umep = _timed(lambda: runner.calculate_svf(dsm, none, none, 1.0 / dx, False, amax,
                                                      2, 5.0))
    umep = np.asarray(ret.svf, dtype=np.float64)
    try:
        from importlib.metadata import version
        sys.path.insert(0, UMEPR)
        umepr_version = version("umepr")
    except Exception:
        umepr_version = "?"
    m = dict(cells=int(rows.size), shape=list(z.shape), cell_size=dx,
             threads=int(numba.get_num_threads()), cpus=os.cpu_count(), repeats=REPEATS,
             umepr=umepr_version, amax=amax,
             skyshade=dict(seconds=t_sky, **_score(sky[rows, cols], want)),
             umep=dict(seconds=t_umep, **_score(umep[rows, cols], want)))
    log(json.dumps(m, indent=1))
    return m


def render(m):
    s, u = m["skyshade"], m["umep"]

    def row(name, r):
        return (f"  <tr><td>{name}</td><td>{r['seconds']:.3f} s</td><td>{r['mean']:.4f}</td>"
                f"<td>{r['p99']:.4f}</td><td>{r['bias']:+.4f}</td></tr>")
    return "\n".join([
        START,
        "<table>",
        "  <tr><th>Delft lidar DSM, cosine-weighted sky-view factor</th><th>time</th>"
        "<th>mean |&Delta;|</th><th>99th percentile</th><th>bias</th></tr>",
        row("SkyShade <code>SKY_VIEW_COSINE</code>, defaults (48 sectors)", s),
        row(f"UMEP (umepr {m['umepr']}, Rust core, CPU, 153 patches)", u),
        "</table>",
        f"<p class=\"note\">Against the exact horizons of the grid-line surface at 720 azimuths "
        f"(<code>tests/reference.py</code>) at {m['cells']} sampled cells of the "
        f"{m['shape'][1]} &times; {m['shape'][0]} DSM ({m['cell_size']:g} m cells); each time "
        f"the median of {m['repeats']} runs in one process on {m['cpus']} cores (SkyShade "
        "compiled first). UMEP called as its <code>generate_svf</code> calls its Rust core, "
        f"nodata filled with the lowest height, its shadow reach <code>amax</code> the whole "
        f"relief ({m['amax']:.1f} m). Written by <code>scripts/umep_bench.py</code>.</p>",
        END])


def current(text):
    m = re.search(re.escape(START) + ".*?" + re.escape(END), text, re.S)
    return m.group(0) if m else None


def main(argv):
    if "--check" in argv:
        with open(DATA) as f:
            m = json.load(f)
        ok = current(open(PAGE, encoding="utf-8").read()) == render(m)
        print("up to date" if ok else "help/horizon.html's UMEP block is not the json's")
        return 0 if ok else 1
    if "--render" not in argv:
        m = measure()
        with open(DATA, "w") as f:
            json.dump(m, f, indent=1, sort_keys=True)
            f.write("\n")
    with open(DATA) as f:
        m = json.load(f)
    text = open(PAGE, encoding="utf-8").read()
    if current(text) is None:
        raise SystemExit(f"{PAGE} has no {START} ... {END} markers")
    with open(PAGE, "w", encoding="utf-8") as f:
        f.write(text.replace(current(text), render(m)))
    print(f"wrote {DATA} and the block in {PAGE}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
