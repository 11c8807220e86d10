"""`make bench`: end-to-end timings of SkyShade through qgis_process.

Also writes the help's measured claims (scripts/help_numbers.py) and the settings report's
predicted-against-measured table (scripts/settings_report_check.py). The base case times
``skyshade:horizon`` on a 500 x 500 crop of Big Tujunga (SRTM 30 m),
start-up of qgis_process included, after one warm-up run that compiles (or loads from the
cache) the Numba kernels. Others extend this file: call :func:`qgis_process_time` for any
algorithm and parameters.
"""
import argparse
import os
import re
import statistics
import sys
import time

from osgeo import gdal

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import qgisenv  # noqa: E402

ROOT = qgisenv.ROOT
BUILD = os.path.join(ROOT, "build", "bench")
BIG_TUJUNGA = os.path.join(ROOT, "data", "bigtujunga_srtm1_utm11n_30m.tif")

gdal.UseExceptions()

_ENV = None


def bench_env():
    """The qgis_process environment of the checkout (plugin enabled once per process)."""
    global _ENV
    if _ENV is None:
        _ENV = qgisenv.project_env()
    return _ENV


def crop(src=BIG_TUJUNGA, size=500, x0=None, y0=None, out_dir=BUILD):
    """A size x size GeoTIFF crop of ``src`` (centred unless x0/y0 given); returns its path."""
    os.makedirs(out_dir, exist_ok=True)
    ds = gdal.Open(src)
    w, h = min(size, ds.RasterXSize), min(size, ds.RasterYSize)
    x0 = (ds.RasterXSize - w) // 2 if x0 is None else x0
    y0 = (ds.RasterYSize - h) // 2 if y0 is None else y0
    stem = os.path.splitext(os.path.basename(src))[0]
    out = os.path.join(out_dir, f"{stem}_{w}x{h}_{x0}_{y0}.tif")
    if not os.path.exists(out):
        gdal.Translate(out, ds, srcWin=[x0, y0, w, h])
    return out


def qgis_process_time(alg="skyshade:horizon", input_path=None, params=None, repeats=3,
                      warmup=1, env=None, band=1, output_name="OUTPUT"):
    """Wall-clock seconds of ``qgis_process run ALG`` (median of ``repeats`` runs).

    Start-up of qgis_process is included (about 2 s on this machine). ``params`` is a dict of
    extra ``--NAME=value`` arguments. ``warmup`` runs come first and are not timed (the first
    one compiles the Numba kernels when the cache is cold). Returns a dict:
    ``{"median": s, "min": s, "runs": [s, ...], "algorithm_s": [s, ...]}`` where
    ``algorithm_s`` is the algorithm's own "Done in X s" time when it logs one.
    Raises RuntimeError when a run fails.
    """
    env = env or bench_env()
    input_path = input_path or crop()
    out = os.path.join(BUILD, f"{alg.replace(':', '_')}_out.tif")
    args = ["run", alg, f"--INPUT={input_path}", f"--{output_name}={out}"]
    if band is not None:
        args.append(f"--BAND={band}")
    for k, v in (params or {}).items():
        args.append(f"--{k}={v}")
    runs, inner = [], []
    for i in range(warmup + repeats):
        t0 = time.perf_counter()
        proc = qgisenv.run_qgis_process(args, env)
        dt = time.perf_counter() - t0
        if proc.returncode != 0:
            raise RuntimeError(f"{' '.join(args)} exited {proc.returncode}:\n"
                               f"{proc.stdout[-3000:]}\n{proc.stderr[-3000:]}")
        if i >= warmup:
            runs.append(dt)
            m = re.search(r"Done in ([0-9.]+) s", proc.stdout)
            if m:
                inner.append(float(m.group(1)))
    return {"median": statistics.median(runs), "min": min(runs), "runs": runs,
            "algorithm_s": inner}


def startup_time(env=None, repeats=3):
    """Seconds qgis_process needs to start and list algorithms (the fixed cost per run)."""
    env = env or bench_env()
    runs = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        qgisenv.run_qgis_process(["list"], env, check=True)
        runs.append(time.perf_counter() - t0)
    return statistics.median(runs)


def write_benchmarks(rows, path=os.path.join(ROOT, "help", "benchmarks.md")):
    """The figures of this run as a Markdown table (README and help quote it)."""
    import platform
    lines = ["# SkyShade benchmarks", "",
             f"Written by `make bench` on {time.strftime('%Y-%m-%d')}, {os.cpu_count()} cores "
             f"({platform.processor() or platform.machine()}), GDAL {gdal.__version__}.", "",
             "| what | measured |", "|---|---|"]
    lines += [f"| {name} | {value} |" for name, value in rows]
    with open(path, "w", encoding="utf-8") as f:
        f.write("\n".join(lines) + "\n")
    print(f"wrote {path}")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--no-tradeoff", action="store_true",
                        help="skip the time-against-error chart (scripts/tradeoff.py); "
                             "also SKYSHADE_BENCH_TRADEOFF=0")
    parser.add_argument("--no-figures", action="store_true",
                        help="skip the paper's Figures 7 to 11 (scripts/paper_figures.py); "
                             "also SKYSHADE_BENCH_FIGURES=0")
    parser.add_argument("--no-cluster", action="store_true",
                        help="skip the Dask row (scripts/bench_cluster.py: 10,000^2 in one "
                             "process vs two workers); also SKYSHADE_BENCH_CLUSTER=0")
    parser.add_argument("--no-far", action="store_true",
                        help="skip the far field's size table (scripts/bench_far.py: 1,000^2 to "
                             "20,000^2 at the defaults, about an hour on 2 cores, and its error "
                             "against the exact sweep); also SKYSHADE_BENCH_FAR=0")
    parser.add_argument("--no-peers", action="store_true",
                        help="chart SkyShade only: no RVT, SAGA, GRASS, GDAL (and no installs)")
    opts = parser.parse_args(argv)
    print(f"qgis_process start-up (list): {startup_time():.2f} s")
    src = crop()
    r = qgis_process_time("skyshade:horizon", src, repeats=opts.repeats)
    inner = (f", algorithm {statistics.median(r['algorithm_s']):.2f} s"
             if r["algorithm_s"] else "")
    print(f"skyshade:horizon 500x500 Big Tujunga (defaults): "
          f"median {r['median']:.2f} s, min {r['min']:.2f} s{inner}")
    # the horizon issue's figures (core ns per cell and direction, the paper's case, RVT,
    # peak memory of 10k x 10k) and the multi-hillshade stage shares -> help/benchmarks.md
    import bench_horizon
    import bench_multihillshade
    rows = bench_horizon.main()
    mh = bench_multihillshade.bench_multihillshade()
    for n, run in mh["runs"].items():
        rows.append((f"multi-hillshade, {n} sources, 500 x 500 Big Tujunga",
                     f"{run['seconds']:.2f} s: GDAL {100 * run['share_gdal']:.0f} %, shadow "
                     f"sweeps {100 * run['share_shadows']:.0f} %, accumulation "
                     f"{100 * run['share_accumulate']:.0f} %"))
        print(f"{rows[-1][0]}  {rows[-1][1]}")
    # openness: its cost and the sky-view-factor-only run (rows), ours against RVT (a table
    # after the rows, and in help/horizon.html)
    import openness_vs_rvt
    openness_rows, load, openness_costs = openness_vs_rvt.main(rows)
    # the cost of each sky relative to the uniform V (scripts/bench_skies.py)
    import bench_skies
    rows += bench_skies.sky_costs()
    if not opts.no_cluster and os.environ.get("SKYSHADE_BENCH_CLUSTER", "1") != "0":
        try:
            import distributed  # noqa: F401
        except ImportError:
            print("cluster row skipped: Dask is not installed (make venv installs it)")
        else:
            import bench_cluster
            for row in bench_cluster.bench_cluster():
                rows.append(row)
                print(f"{row[0]}  {row[1]}")
    # raster size against time, peak memory and error (the far field) -> help/far_field_bench.md
    # and help/horizon.html, and its rows here; the cancel latency on 10,000^2.  Sizes left
    # out by SKYSHADE_BENCH_SIZES keep their rows of an earlier run, dated (--keep)
    if not opts.no_far and os.environ.get("SKYSHADE_BENCH_FAR", "1") != "0":
        import bench_far
        for r in bench_far.main(["--keep"]):
            rows.append(bench_far.benchmark_row(r))
    write_benchmarks(rows)
    if openness_rows:
        openness_vs_rvt.update_pages(openness_rows, load, openness_costs)
    # small radii: the direct march against the line sweep and RVT -> help/method.html §4.9
    import small_radius
    small_radius.main([])
    # an automatic radius on one tile against the whole search -> help/method.html §5
    import whole_search
    whole_search.main([])
    # the numbers the help quotes about the techniques' limits (canyon, pit, SECTOR_VALUE max,
    # open plane) -> their <!--hn:KEY--> markers in help/*.html and README.md
    import help_numbers
    help_numbers.main([])
    # the settings report's predicted time against the run, every shipped DEM ->
    # help/settings_report_check.csv and help/settingsreport.html (its own QGIS process)
    import subprocess
    subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "settings_report_check.py")],
                   check=False)
    # wall time against error, ours and the peers -> help/tradeoff.csv, help/images/tradeoff.png,
    # help/tradeoff.md, README "Accuracy and speed"; then the paper's figures -> help/images/
    if not opts.no_tradeoff and os.environ.get("SKYSHADE_BENCH_TRADEOFF", "1") != "0":
        import tradeoff
        tradeoff.run_tradeoff(tradeoff.HELP, peers=not opts.no_peers)
        # the CSV's errors that sentences quote (<!--tn:KEY--> markers) -> README, help/
        import tradeoff_quotes
        tradeoff_quotes.main([])
    if not opts.no_figures and os.environ.get("SKYSHADE_BENCH_FIGURES", "1") != "0":
        import paper_figures
        fig_rows = paper_figures.make_figures(env=bench_env())
        paper_figures.update_markdown(fig_rows)
        paper_figures.update_help_html(fig_rows)
        # the skies' figure (the paper's Figure 3 idea, a coloured sky) -> help/images/sky_*.png
        import sky_figures
        sky_figures.main()
    return 0


if __name__ == "__main__":
    sys.exit(main())
