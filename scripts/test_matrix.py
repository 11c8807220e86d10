"""The test suite on every QGIS release of the matrix, and a table of what ran where.

    python3 scripts/test_matrix.py [--host-python .venv/bin/python] [--suites trixie forky]
                                   [--readme] [--pytest-args "-m 'not slow'"]

Runs pytest on the host (Debian 12: QGIS 3.22) with ``--host-python`` (skipped with
``--no-host``), then in a Debian root filesystem per ``--suites`` code name (built by
``scripts/matrix.sh root`` inside the clone on first use: trixie is Debian 13 with QGIS 3.40
LTR, forky is testing with QGIS 3.44). Prints a Markdown table (QGIS, Python, NumPy, GDAL,
Numba; passed / failed / skipped from each run's JUnit XML; how long the root took to build
and the suite to run) to stdout and build/matrix/table.md, and with ``--readme`` into the
README between the ``<!-- matrix -->`` markers. Exits 1 when any run failed (a failing or
erroring test, a suite that did not run, a root that could not be built).
"""
import argparse
import datetime
import os
import re
import shlex
import subprocess
import sys
import time
import xml.etree.ElementTree as ET

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
OUT = os.path.join(ROOT, "build", "matrix")
MATRIX_SH = os.path.join(ROOT, "scripts", "matrix.sh")
README = os.path.join(ROOT, "README.md")
BEGIN, END = "<!-- matrix -->", "<!-- /matrix -->"
LABELS = {"host": "Debian 12 (host)", "bookworm": "Debian 12", "trixie": "Debian 13",
          "forky": "Debian testing (forky)"}

VERSIONS = (
    "import sys, numpy\n"
    "from osgeo import gdal\n"
    "from qgis.core import Qgis\n"
    "try:\n"
    "    import numba; nb = numba.__version__\n"
    "except Exception:\n"
    "    nb = 'missing'\n"
    "print('|'.join([Qgis.QGIS_VERSION.split('-')[0], sys.version.split()[0],\n"
    "                numpy.__version__, gdal.__version__, nb]))\n"
)


def sudo():
    return [] if os.geteuid() == 0 else ["sudo", "--preserve-env=CI,PIP_INDEX_URL,PIP_CERT"]


def versions(cmd):
    proc = subprocess.run(cmd + ["-c", VERSIONS], capture_output=True, text=True,
                          env={**os.environ, "QT_QPA_PLATFORM": "offscreen"})
    line = proc.stdout.strip().splitlines()[-1:] if proc.returncode == 0 else []
    fields = line[0].split("|") if line else []
    return fields if len(fields) == 5 else ["?"] * 5


def junit_counts(path):
    """(passed, failed, skipped) from pytest's JUnit XML; xfailed counts as skipped."""
    if not os.path.exists(path):
        return None
    root = ET.parse(path).getroot()
    suites = [root] if root.tag == "testsuite" else list(root.iter("testsuite"))
    tests = failed = skipped = 0
    for s in suites:
        tests += int(s.get("tests", 0))
        failed += int(s.get("failures", 0)) + int(s.get("errors", 0))
        skipped += int(s.get("skipped", 0))
    return tests - failed - skipped, failed, skipped


def junit_failures(path):
    """["test id: first line of its message", ...] of the failing and erroring tests."""
    if not os.path.exists(path):
        return []
    lines = []
    for case in ET.parse(path).getroot().iter("testcase"):
        for problem in list(case.findall("failure")) + list(case.findall("error")):
            message = (problem.get("message") or "").strip().splitlines()
            lines.append(f"{case.get('classname')}::{case.get('name')}: "
                         f"{message[0][:300] if message else problem.tag}")
            # pytest's "E   " lines: the assertion and the values it compared
            lines += [f"    {e[:300]}" for e in (problem.text or "").splitlines()
                      if e.startswith("E ")][:12]
    return lines


def log_tail(path, n=40):
    with open(path, errors="replace") as f:
        return f.readlines()[-n:]


def report_failure(name):
    """What a failed run's log holds, printed, since CI shows stdout and not build/matrix/."""
    log = os.path.join(OUT, f"{name}.log")
    failures = junit_failures(os.path.join(OUT, f"{name}.xml"))
    print(f"   {name}: " + (f"{len(failures)} failing:" if failures else
                            f"no failing test in the XML; the last lines of {log}:"), flush=True)
    for line in failures or [line.rstrip() for line in log_tail(log)]:
        print(f"   | {line}", flush=True)


def run_suite(name, pytest_args, host_python):
    """One row of the table: dict with versions, counts, times and ok."""
    row = {"name": name, "build_s": None}
    xml = os.path.join(OUT, f"{name}.xml")
    if os.path.exists(xml):
        os.remove(xml)
    log = open(os.path.join(OUT, f"{name}.log"), "w")
    if name == "host":
        row["versions"] = versions([host_python])
        cmd = [host_python, "-m", "pytest", "-p", "no:cacheprovider", f"--junitxml={xml}",
               *pytest_args]
        env = {**os.environ, "QT_QPA_PLATFORM": "offscreen",
               "NUMBA_CACHE_DIR": os.path.join(ROOT, "build", "numba-cache")}
    else:
        stamp = os.path.join(ROOT, "build", "roots", name, ".skyshade-root-stamp")
        t0 = time.monotonic()
        built = os.path.exists(stamp)
        proc = subprocess.run(sudo() + ["bash", MATRIX_SH, "root", name], stdout=log,
                              stderr=subprocess.STDOUT)
        if not built and proc.returncode == 0:
            row["build_s"] = time.monotonic() - t0
        elif proc.returncode == 0:
            with open(stamp) as f:  # the build time recorded when the root was made
                row["build_s"] = float(f.read().strip() or 0) or None
        if proc.returncode != 0:
            row.update(versions=["?"] * 5, counts=None, test_s=0.0, ok=False,
                       note=f"root not built (build/matrix/{name}.log)")
            return row
        row["versions"] = versions(sudo() + ["bash", MATRIX_SH, "shell", name, "python3"])
        cmd = sudo() + ["bash", MATRIX_SH, "test", name, *pytest_args]
        env = dict(os.environ)
    t0 = time.monotonic()
    rc = subprocess.run(cmd, cwd=ROOT, stdout=log, stderr=subprocess.STDOUT, env=env).returncode
    row["test_s"] = time.monotonic() - t0
    row["counts"] = junit_counts(xml)
    row["ok"] = rc == 0 and row["counts"] is not None and row["counts"][1] == 0
    row["note"] = "" if row["ok"] else f"pytest exit {rc} (build/matrix/{name}.log)"
    return row


def minutes(seconds):
    return "" if seconds is None else f"{seconds / 60:.1f} min"


def table(rows, pytest_args):
    lines = ["| Debian | QGIS | Python | NumPy | GDAL | Numba | passed | failed | skipped "
             "| root built in | suite ran in |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        counts = r["counts"] or ("-", "-", "-")
        lines.append("| " + " | ".join([LABELS.get(r["name"], r["name"]), *r["versions"],
                                        *map(str, counts), minutes(r["build_s"]) or "-",
                                        minutes(r["test_s"])]) + " |"
                     + (f" {r['note']}" if r["note"] else ""))
    args = " ".join(shlex.quote(a) for a in pytest_args) or "(whole suite)"
    lines.append("")
    lines.append(f"`make test-matrix` on {datetime.date.today().isoformat()}, pytest {args}; "
                 "skipped includes expected failures (xfail). Times on this 2-core machine "
                 "shared with other work.")
    return "\n".join(lines) + "\n"


def update_readme(text):
    with open(README, encoding="utf-8") as f:
        readme = f.read()
    pattern = re.compile(re.escape(BEGIN) + r".*?" + re.escape(END), re.S)
    if not pattern.search(readme):
        sys.exit(f"README.md has no {BEGIN} ... {END} block")
    readme = pattern.sub(lambda m: f"{BEGIN}\n{text}{END}", readme)
    with open(README, "w", encoding="utf-8") as f:
        f.write(readme)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--host-python", default=os.path.join(ROOT, ".venv", "bin", "python"))
    parser.add_argument("--no-host", action="store_true", help="skip the host's QGIS")
    parser.add_argument("--suites", nargs="*", default=["trixie", "forky"])
    parser.add_argument("--pytest-args", default=os.environ.get("PYTEST_ARGS", ""),
                        help="e.g. \"-m 'not slow'\" (default: $PYTEST_ARGS)")
    parser.add_argument("--readme", action="store_true", help="write the table into README.md")
    args = parser.parse_args(argv)
    os.makedirs(OUT, exist_ok=True)
    pytest_args = shlex.split(args.pytest_args)
    names = ([] if args.no_host else ["host"]) + list(args.suites)
    rows = []
    for name in names:
        print(f"== {name}: running the suite", flush=True)
        row = run_suite(name, pytest_args, args.host_python)
        print(f"   {row['versions']} {row['counts']} {minutes(row['test_s'])}"
              f" {'ok' if row['ok'] else 'FAILED: ' + row['note']}", flush=True)
        if not row["ok"]:
            report_failure(name)
        rows.append(row)
    text = table(rows, pytest_args)
    with open(os.path.join(OUT, "table.md"), "w") as f:
        f.write(text)
    print(text)
    if args.readme:
        update_readme(text)
    return 0 if all(r["ok"] for r in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
