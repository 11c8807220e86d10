"""`make bench`: the settings report's predicted time against the measured run, on every
shipped DEM.

For each ``data/*.tif``, in this one process (QGIS started here, the providers registered
as qgis_process does): ``skyshade:settingsreport`` at its defaults (ERROR_TARGET 0.002,
SAMPLE_SIZE 200) through ``processing.run``; then the setting it recommends on the whole
raster, through ``processing.run`` of ``skyshade:horizon`` (SECTORS) or
``skyshade:multihillshade`` (SAMPLES), the other parameters at their defaults, once
untimed (the kernels compiled or loaded from the cache) and REPEATS times timed.  The
measured time is the median of those runs' wall-clock seconds (``processing.run`` in and
out: reading, planning, the tiles, writing the GeoTIFF); the prediction is the report's
RECOMMENDED_SECONDS.  The report's own scores at 32 and 48 sectors are kept beside them.

Writes help/settings_report_check.csv and the table between the ``<!--settings-check-->``
markers of help/settingsreport.html (:func:`render`, from the CSV alone);
tests/test_settings_report.py checks that the page shows what the CSV holds.  The load
average (1 minute) before and after each DEM goes into the table: the times are this
machine's, taken while it does what else it does.

    python scripts/settings_report_check.py            # measure, write the CSV and the page
    python scripts/settings_report_check.py --render   # rewrite the page from the CSV only
"""
import argparse
import csv
import glob
import os
import re
import statistics
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
PAGE = os.path.join(ROOT, "help", "settingsreport.html")
CSV = os.path.join(ROOT, "help", "settings_report_check.csv")
START, END = "<!--settings-check-->", "<!--/settings-check-->"
TARGET = 0.002
REPEATS = 5
#: the prediction must be within this factor of the measured run (issue 26)
WITHIN = 1.5
FIELDS = ["dem", "cols", "rows", "method", "setting", "mean_error", "p99_error", "predicted_s",
          "measured_s", "runs_s", "ratio", "scaled_s", "scaled_ratio", "h32_mean", "h32_p99",
          "h48_mean", "h48_p99", "load_before", "load_after", "threads"]


def shipped_dems():
    return sorted(glob.glob(os.path.join(ROOT, "data", "*.tif")))


def _scores(html_text, sectors):
    """(mean, p99) of the report's row 'horizon N sectors', as it prints them."""
    m = re.search(rf"<tr><td>horizon {sectors} sectors(?: <b>recommended</b>)?</td>"
                  r"<td>[^<]*</td><td>[^<]*</td><td>([0-9.]+)</td><td>([0-9.]+)</td>",
                  html_text)
    return (m.group(1), m.group(2)) if m else ("", "")


def _run(alg, params):
    import processing
    from qgis.core import QgsProcessingFeedback
    t0 = time.perf_counter()
    result = processing.run(alg, params, feedback=QgsProcessingFeedback())
    return time.perf_counter() - t0, result


def check_dem(path, work, repeats=REPEATS, log=print):
    """One CSV row: the report's recommendation and prediction, and the measured run."""
    import numba
    from osgeo import gdal
    gdal.UseExceptions()  # a program: it sets GDAL's error mode itself
    ds = gdal.Open(path)
    cols, rows = ds.RasterXSize, ds.RasterYSize
    ds = None
    load_before = os.getloadavg()[0]
    report = os.path.join(work, "report.html")
    _, r = _run("skyshade:settingsreport", {"INPUT": path, "BAND": 1, "ERROR_TARGET": TARGET,
                                            "OUTPUT_HTML": report})
    method, setting = r["RECOMMENDED_METHOD"], int(r["RECOMMENDED"])
    predicted = float(r["RECOMMENDED_SECONDS"])
    with open(report, encoding="utf-8") as f:
        text = f.read()
    label = f"{method} {setting} {'sectors' if method == 'horizon' else 'sources'}"
    m = re.search(rf"<tr><td>{label} <b>recommended</b></td><td>([0-9.]+)</td><td>[^<]*</td>"
                  r"<td>([0-9.]+)</td><td>([0-9.]+)</td>", text)
    # the old estimate, for comparison: the sample's time scaled by cell count alone
    context = int(re.search(r"with ([0-9,]+) cells of\s+context", text).group(1)
                  .replace(",", ""))
    scaled = float(m.group(1)) * cols * rows / context
    params = {"INPUT": path, "BAND": 1, "OUTPUT": os.path.join(work, "v.tif"),
              ("SECTORS" if method == "horizon" else "SAMPLES"): setting}
    _run(f"skyshade:{method}", params)  # untimed: kernels compiled or loaded
    runs = [_run(f"skyshade:{method}", params)[0] for _ in range(repeats)]
    measured = statistics.median(runs)
    h32, h48 = _scores(text, 32), _scores(text, 48)
    row = dict(dem=os.path.basename(path), cols=cols, rows=rows, method=method,
               setting=setting, mean_error=m.group(2), p99_error=m.group(3),
               predicted_s=f"{predicted:.3f}", measured_s=f"{measured:.3f}",
               runs_s=" ".join(f"{t:.3f}" for t in runs), ratio=f"{predicted / measured:.2f}",
               scaled_s=f"{scaled:.3f}", scaled_ratio=f"{scaled / measured:.2f}",
               h32_mean=h32[0], h32_p99=h32[1], h48_mean=h48[0], h48_p99=h48[1],
               load_before=f"{load_before:.1f}", load_after=f"{os.getloadavg()[0]:.1f}",
               threads=numba.get_num_threads())
    log(f"{row['dem']}: {label}, predicted {predicted:.3f} s, measured {measured:.3f} s "
        f"({row['runs_s']}), ratio {row['ratio']}, load {row['load_before']} -> "
        f"{row['load_after']}", flush=True)
    return row


def measure(repeats=REPEATS, log=print):
    os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
    sys.path.insert(0, HERE)
    from qgis.core import QgsApplication
    app = QgsApplication([], False)
    app.initQgis()
    import make_model
    plugin = make_model.register_providers()
    try:
        with tempfile.TemporaryDirectory() as work:
            return [check_dem(p, work, repeats, log) for p in shipped_dems()]
    finally:
        plugin.unload()


def write_csv(rows, path=CSV):
    with open(path, "w", encoding="utf-8", newline="") as f:
        w = csv.DictWriter(f, FIELDS, lineterminator="\n")
        w.writeheader()
        w.writerows(rows)


def read_csv(path=CSV):
    with open(path, encoding="utf-8", newline="") as f:
        return list(csv.DictReader(f))


def render(rows):
    """The page's block, from the CSV's rows alone."""
    lines = [START, "<table>",
             "  <tr><th>DEM (cells)</th><th>recommended</th><th>mean / p99 error (report)</th>"
             "<th>predicted s</th><th>measured s (median of the runs)</th><th>predicted / "
             "measured</th><th>the sample's time scaled by cells alone (the old estimate, "
             "from the same smallest reading) s, / measured</th><th>load average before, "
             "after</th></tr>"]
    for r in rows:
        unit = "sectors" if r["method"] == "horizon" else "sources"
        lines.append(
            f"  <tr><td>{r['dem']} ({int(r['cols']):,} x {int(r['rows']):,})</td>"
            f"<td>{r['method']} {r['setting']} {unit}</td><td>{r['mean_error']} / "
            f"{r['p99_error']}</td><td>{float(r['predicted_s']):.3f}</td>"
            f"<td>{float(r['measured_s']):.3f} ({r['runs_s']})</td><td>{r['ratio']}</td>"
            f"<td>{float(r['scaled_s']):.3f}, {r['scaled_ratio']}</td>"
            f"<td>{r['load_before']}, {r['load_after']}</td></tr>")
    lines.append("</table>")
    lines.append("<p>The report's own scores of the horizon algorithm at 32 and 48 sectors "
                 "(mean / p99 on its 500 cells): " + "; ".join(
                     f"{r['dem']} {r['h32_mean']} / {r['h32_p99']} and {r['h48_mean']} / "
                     f"{r['h48_p99']}" for r in rows) + ".</p>")
    threads = sorted({r["threads"] for r in rows})
    lines.append(f"<p class=\"note\">Each row: <code>skyshade:settingsreport</code> at its "
                 f"defaults (ERROR_TARGET {TARGET:g}), then the setting it recommends on the "
                 f"whole raster through <code>processing.run</code>, once untimed and "
                 f"{len(rows[0]['runs_s'].split()) if rows else REPEATS} times timed, in one process (Numba with "
                 f"{', '.join(str(t) for t in threads)} threads) on a 2-core machine doing other work (the "
                 f"load averages). Written by <code>scripts/settings_report_check.py</code>."
                 f"</p>")
    lines.append(END)
    return "\n".join(lines)


def current(text):
    m = re.search(re.escape(START) + ".*?" + re.escape(END), text, re.S)
    return m.group(0) if m else None


def write_page(rows, page=PAGE):
    with open(page, encoding="utf-8") as f:
        text = f.read()
    old = current(text)
    if old is None:
        raise SystemExit(f"{page} has no {START} marker")
    text = text.replace(old, render(rows))
    with open(page, "w", encoding="utf-8") as f:
        f.write(text)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--render", action="store_true", help="rewrite the page from the CSV")
    ap.add_argument("--repeats", type=int, default=REPEATS)
    a = ap.parse_args(argv)
    if a.render:
        rows = read_csv()
    else:
        rows = measure(a.repeats)
        write_csv(rows)
    write_page(rows)
    print(render(rows))
    off = [r["dem"] for r in rows if not 1 / WITHIN <= float(r["ratio"]) <= WITHIN]
    if off:
        print(f"predicted / measured beyond {WITHIN}x on: {', '.join(off)}")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
