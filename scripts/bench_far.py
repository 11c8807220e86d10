"""`make bench`, issue 13: skyshade:horizon at its defaults from 1,000^2 to 20,000^2 cells.

Synthetic DEMs of 1 m cells with hundreds of metres of relief (``bench_horizon.big_dem``,
tiled DEFLATE GeoTIFFs in build/bench, written block by block) run through qgis_process at
the defaults (48 sectors, automatic radius, TILE_SIZE 1024).  Per size: wall time, peak RSS
of the qgis_process process tree (sampled from /proc every 0.2 s), and the path taken (exact
sweep, or the far field's levels from the run's log).  The error rows come from
scripts/far_field_accuracy.py (the far field against the exact unlimited sweep, in the core).
Writes help/far_field_bench.md, the table between the markers in help/horizon.html and the
rows of the sizes run in help/benchmarks.md (replaced by name).

    python scripts/bench_far.py [--sizes 1000,2000,4000,5000,10000,20000] [--no-accuracy] [--keep]

--keep: the rows of sizes not run this time stay in the table from the page as it was, marked
with the date of their run.

Also SKYSHADE_BENCH_SIZES.
"""
import argparse
import json
import os
import re
import subprocess
import sys
import threading
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import bench  # noqa: E402
import qgisenv  # noqa: E402

HELP_HTML = os.path.join(bench.ROOT, "help", "horizon.html")
TABLE_MD = os.path.join(bench.ROOT, "help", "far_field_bench.md")
BENCHMARKS_MD = os.path.join(bench.ROOT, "help", "benchmarks.md")
BEGIN, END = "<!-- far-field table: scripts/bench_far.py -->", "<!-- /far-field table -->"


def tree_rss(pid):
    """Resident bytes of process ``pid`` and all its descendants (0 once gone)."""
    total, todo = 0, [pid]
    while todo:
        p = todo.pop()
        try:
            with open(f"/proc/{p}/status") as f:
                for line in f:
                    if line.startswith("VmRSS:"):
                        total += int(line.split()[1]) * 1024
            for task in os.listdir(f"/proc/{p}/task"):
                with open(f"/proc/{p}/task/{task}/children") as f:
                    todo += [int(c) for c in f.read().split()]
        except (OSError, ValueError):
            continue
    return total


def run_measured(args, env):
    """(returncode, stdout + stderr, seconds, peak tree RSS in bytes) of one command."""
    t0 = time.perf_counter()
    proc = subprocess.Popen(args, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            text=True)
    peak = [0]

    def poll():
        while proc.poll() is None:
            peak[0] = max(peak[0], tree_rss(proc.pid))
            time.sleep(0.2)

    th = threading.Thread(target=poll, daemon=True)
    th.start()
    out = proc.communicate()[0]
    th.join()
    return proc.returncode, out, time.perf_counter() - t0, peak[0]


def dem(n):
    import bench_horizon
    return bench_horizon.big_dem(os.path.join(bench.BUILD, f"fractal_1m_{n}.tif"), n=n, cell=1.0,
                                 block=min(n, 1000))


def run_size(n):
    path = dem(n)
    out = os.path.join(bench.BUILD, f"far_out_{n}.tif")
    args = [qgisenv.qgis_process_executable(), "run", "skyshade:horizon", f"--INPUT={path}",
            "--BAND=1", f"--OUTPUT={out}"]
    rc, log, dt, peak = run_measured(args, bench.bench_env())
    if rc != 0:
        raise RuntimeError(f"{n} x {n}: qgis_process failed\n{log[-3000:]}")
    far = re.search(r"Far field: (.*?); error bound ([0-9.e-]+)", log)
    tiles = re.search(r"(\d+) tile\(s\) of at most ([0-9,]+) cells", log)
    path_taken = (f"far field ({far.group(1).replace('full resolution to', 'full res. to')}; "
                  f"bound {far.group(2)})" if far else "exact sweep")
    return {"n": n, "seconds": dt, "peak": peak, "path": path_taken,
            "tiles": f"{tiles.group(1)} x {tiles.group(2)} cells" if tiles else "?"}


def accuracy_rows():
    """The far field against the exact sweep (scripts/far_field_accuracy.py), its own lines."""
    script = os.path.join(HERE, "far_field_accuracy.py")
    if not os.path.exists(script):
        return ["far_field_accuracy.py not found: no error rows"]
    proc = subprocess.run([sys.executable, script], capture_output=True, text=True)
    return [line for line in proc.stdout.splitlines() if line.strip()] or [proc.stderr[-500:]]


def cancel_rows(n, at="20,120"):
    """scripts/bench_cancel.py on the n x n DEM: how soon a cancel is answered."""
    env = dict(bench.bench_env(), QT_QPA_PLATFORM="offscreen")
    proc = subprocess.run([sys.executable, os.path.join(HERE, "bench_cancel.py"), dem(n),
                           "--at", at, "--warm", dem(1000)], capture_output=True, text=True,
                          env=env)
    rows = [line for line in proc.stdout.splitlines() if line.startswith("cancel at")]
    return [f"{n:,} x {n:,}, " + line for line in rows] or [proc.stderr[-500:]]


def _accuracy(a):
    if a.accuracy_file:
        with open(a.accuracy_file, encoding="utf-8") as f:
            return [line.rstrip() for line in f if line.startswith("|")] + [
                "(rows of an earlier run of far_field_accuracy.py, given with --accuracy-file: "
                "their times are that run's)"]
    return [] if a.no_accuracy else accuracy_rows()


def kept_rows(sizes):
    """The size rows of help/far_field_bench.md as it is for sizes not in ``sizes``, their wall
    time marked with the date of their run: {n: row}."""
    if not os.path.exists(TABLE_MD):
        return {}
    with open(TABLE_MD, encoding="utf-8") as f:
        text = f.read()
    day = re.search(r"on (\d{4}-\d{2}-\d{2})", text)
    rows = {}
    for line in text.splitlines():
        m = re.match(r"\| ([\d,]+) x [\d,]+ \| ([^|]+?) \|", line)
        if m and int(m.group(1).replace(",", "")) not in sizes:
            # a row kept before keeps its own date
            when = ("" if "(run of" in m.group(2) else
                    f" (run of {day.group(1)})" if day else " (an earlier run)")
            rows[int(m.group(1).replace(",", ""))] = line.replace(
                f"| {m.group(2)} |", f"| {m.group(2)}{when} |", 1)
    return rows


def table(results, accuracy, kept=None):
    lines = ["| raster (1 m cells) | wall time | peak RSS | tiles (halo included) | error in V | "
             "path |", "|---|---|---|---|---|---|"]
    rows = {}
    for r in results:
        bound = re.search(r"bound ([0-9.e-]+)", r["path"])
        error = (f"within {bound.group(1)} (bound; measured below)" if bound
                 else "none (the exact sweep)")
        rows[r["n"]] = (f"| {r['n']:,} x {r['n']:,} | {r['seconds']:.0f} s | "
                        f"{r['peak'] / 2 ** 30:.2f} GiB | {r['tiles']} | {error} | {r['path']} |")
    rows.update(kept or {})
    lines += [rows[n] for n in sorted(rows)]
    by = {r["n"]: r for r in results}
    ratios = [(f"{b:,}^2 / {a:,}^2 time", b, a, target)
              for b, a, target in ((10000, 4000, 7.5), (20000, 10000, 4.3))
              if a in by and b in by]
    if ratios:
        lines.append("")
    for label, b, a, target in ratios:
        lines.append(f"{label}: {by[b]['seconds'] / by[a]['seconds']:.2f} (target <= {target}; "
                     "both of this run).")
    cancels = [c for r in results for c in r.get("cancel", [])]
    if cancels:
        lines += ["", "Cancel (scripts/bench_cancel.py, through processing.run):"] + cancels
    lines += ["", "Error against the exact unlimited sweep (scripts/far_field_accuracy.py):", "",
              "```"] + accuracy + ["```"]
    return lines


def help_html(lines):
    """The help page's block: each run of table lines its own <table> (the size table, then the
    accuracy table), then the other lines as preformatted text."""
    tables, current = [], []
    for line in lines + [""]:
        if line.startswith("|"):
            if not line.startswith("|---"):
                current.append([c.strip() for c in line.strip().strip("|").split("|")])
        elif current:
            tables.append(current)
            current = []
    rest = [line.replace("&", "&amp;").replace("<", "&lt;") for line in lines
            if not line.startswith("|") and not line.startswith("```")]
    return "".join("<table>\n" + "\n".join(
        "<tr>" + "".join(f"<{t}>{c}</{t}>" for c in r) + "</tr>"
        for r, t in zip(rows, ["th"] + ["td"] * len(rows))) + "\n</table>\n" for rows in tables
    ) + "<pre>" + "\n".join(rest).strip() + "</pre>"


def benchmark_row(r):
    """help/benchmarks.md's (what, measured) of one size's result."""
    return (f"defaults, {r['n']:,} x {r['n']:,} fractal, 1 m cells",
            f"{r['seconds']:.0f} s, peak RSS {r['peak'] / 2 ** 30:.2f} GiB, {r['path']}")


def update_benchmarks(results, path=BENCHMARKS_MD):
    """The rows of the sizes run in help/benchmarks.md, replaced by name (a size new to it
    goes among the size rows, in order of size); every other row stays as it was."""
    if not os.path.exists(path):
        return
    with open(path, encoding="utf-8") as f:
        lines = f.read().split("\n")
    size_row = re.compile(r"\| defaults, ([\d,]+) x [\d,]+ fractal, 1 m cells \|")
    for r in results:
        what, value = benchmark_row(r)
        new = f"| {what} | {value} |"
        at = [i for i, line in enumerate(lines) if line.startswith(f"| {what} |")]
        if at:
            lines[at[0]] = new
            continue
        sizes = [(int(m.group(1).replace(",", "")), i) for i, line in enumerate(lines)
                 for m in [size_row.match(line)] if m]
        if sizes:
            before = [i for n, i in sizes if n < r["n"]]
            lines.insert(before[-1] + 1 if before else sizes[0][1], new)
    with open(path, "w", encoding="utf-8") as f:
        f.write("\n".join(lines))


def write_help(lines):
    with open(TABLE_MD, "w", encoding="utf-8") as f:
        f.write(f"# Far field: size against time, memory and error\n\nWritten by "
                f"`make bench` (scripts/bench_far.py) on {time.strftime('%Y-%m-%d')}, "
                f"{os.cpu_count()} cores, load {os.getloadavg()[0]:.1f} at the end.\n\n"
                + "\n".join(lines) + "\n")
    html = help_html(lines)
    with open(HELP_HTML, encoding="utf-8") as f:
        text = f.read()
    if BEGIN in text and END in text:
        a, b = text.index(BEGIN) + len(BEGIN), text.index(END)
        text = text[:a] + "\n" + html + "\n" + text[b:]
        with open(HELP_HTML, "w", encoding="utf-8") as f:
            f.write(text)
    print(f"wrote {TABLE_MD}")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default=os.environ.get("SKYSHADE_BENCH_SIZES",
                                                      "1000,2000,4000,5000,10000,20000"))
    ap.add_argument("--no-accuracy", action="store_true")
    ap.add_argument("--accuracy-file", help="far_field_accuracy.py's printed table, run before")
    ap.add_argument("--keep", action="store_true",
                    help="keep the rows of the sizes not run from the page as it is")
    ap.add_argument("--table-only", action="store_true",
                    help="rewrite the help from the last run's results (build/bench/far.json)")
    a = ap.parse_args(argv)
    os.makedirs(bench.BUILD, exist_ok=True)
    saved = os.path.join(bench.BUILD, "far.json")
    if a.table_only:
        with open(saved, encoding="utf-8") as f:
            results = json.load(f)
        write_help(table(results, _accuracy(a),
                         kept_rows({r["n"] for r in results}) if a.keep else None))
        update_benchmarks(results)
        return results
    # warm-up (not timed): compiles, or loads from the cache, the exact and far-field kernels
    env = dict(bench.bench_env(), SKYSHADE_FAR_FIELD_MIN_CELLS="0")
    for far in ("0", str(1 << 40)):
        env["SKYSHADE_FAR_FIELD_MIN_CELLS"] = far
        run_measured([qgisenv.qgis_process_executable(), "run", "skyshade:horizon",
                      f"--INPUT={dem(1000)}", "--BAND=1", "--TILE_SIZE=400",
                      f"--OUTPUT={os.path.join(bench.BUILD, 'far_warm.tif')}"], env)
    results = []
    for n in [int(s) for s in a.sizes.split(",") if s]:
        results.append(run_size(n))
        r = results[-1]
        print(f"{n:,} x {n:,}: {r['seconds']:.0f} s, peak {r['peak'] / 2 ** 30:.2f} GiB, "
              f"{r['tiles']}, {r['path']} (load {os.getloadavg()[0]:.1f})", flush=True)
        with open(saved, "w", encoding="utf-8") as f:
            json.dump(results, f)
    if any(r["n"] == 10000 for r in results):
        cancels = cancel_rows(10000)
        print("\n".join(cancels), flush=True)
        results[-1]["cancel"] = cancels
        with open(saved, "w", encoding="utf-8") as f:
            json.dump(results, f)
    lines = table(results, _accuracy(a), kept_rows({r["n"] for r in results}) if a.keep else None)
    print("\n".join(lines))
    write_help(lines)
    update_benchmarks(results)
    return results


if __name__ == "__main__":
    main()
