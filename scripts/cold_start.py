"""What a first run costs: a run with an empty Numba cache against the same run warm.

    python scripts/cold_start.py                     # qgis_process and the CLI, 200 x 200
    python scripts/cold_start.py --front qgis,cli,api --size 200
    python scripts/cold_start.py --kernels           # which kernels compile, and what each costs

Each front end runs twice in a fresh temporary NUMBA_CACHE_DIR: first cold (every kernel it
needs compiled and written to the cache), then warm (read back from it).  Wall time and CPU
time (user + sys of the child, ``resource.getrusage(RUSAGE_CHILDREN)``) are printed for both,
and their difference: what a user's first run costs on top of every later one.

* ``qgis``: ``qgis_process.bin run skyshade:horizon`` at the defaults (a temporary profile
  with the plugin enabled; scripts/qgisenv.py, as the tests run it),
* ``cli``: ``skyshade horizon`` (cli.py, in the venv's interpreter, qgis not importable),
* ``api``: ``skyshade.horizon_file`` in a fresh interpreter.

The DEM is the top-left ``--size`` x ``--size`` window of data/delft_ahn3_dsm_1m.tif (265 x 230;
larger sizes are tiled copies of it).  ``--kernels`` runs the API in-process in a fresh cache
and prints, per Numba dispatcher, the specialisations compiled and the compile time spent in
it (its own, without the dispatchers it called).  Only the standard library, NumPy and GDAL
here; the load (``os.getloadavg``) is printed with the numbers.
"""
import argparse
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DELFT = os.path.join(ROOT, "data", "delft_ahn3_dsm_1m.tif")
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import qgisenv  # noqa: E402

# the checkout as package "skyshade" (tests/_pkg.py), qgis made unimportable (as tests/test_cli.py)
BOOT = ("import sys, importlib.abc\n"
        "class NoQgis(importlib.abc.MetaPathFinder):\n"
        "    def find_spec(self, name, path, target=None):\n"
        "        if name == 'qgis' or name.startswith('qgis.'):\n"
        "            raise ImportError('qgis is not available here')\n"
        "sys.meta_path.insert(0, NoQgis())\n"
        f"sys.path.insert(0, {os.path.join(ROOT, 'tests')!r}); import _pkg\n")
CLI = BOOT + "from skyshade.cli import main\nsys.exit(main(sys.argv[1:]))\n"
API = BOOT + ("import skyshade\n"
              "log = skyshade.horizon_file(sys.argv[1], sys.argv[2])\n")


def make_dem(path, size):
    """The top-left size x size window of the Delft DSM (tiled where size exceeds it)."""
    import numpy as np
    from osgeo import gdal
    gdal.UseExceptions()  # a program: it sets GDAL's error mode itself
    src = gdal.Open(DELFT)
    band = src.GetRasterBand(1)
    a = band.ReadAsArray().astype(np.float32)
    reps = (-(-size // a.shape[0]), -(-size // a.shape[1]))
    a = np.tile(a, reps)[:size, :size]
    dst = gdal.GetDriverByName("GTiff").Create(path, size, size, 1, gdal.GDT_Float32)
    dst.SetGeoTransform(src.GetGeoTransform())
    dst.SetProjection(src.GetProjection())
    out = dst.GetRasterBand(1)
    if band.GetNoDataValue() is not None:
        out.SetNoDataValue(band.GetNoDataValue())
    out.WriteArray(a)
    dst = None
    return path


def timed(cmd, env, cwd=None):
    """(wall s, CPU s of the child, CompletedProcess)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, env=env, cwd=cwd, stdin=subprocess.DEVNULL, capture_output=True,
                          text=True, timeout=3600)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    if proc.returncode != 0:
        raise RuntimeError(f"{cmd[:3]} exited {proc.returncode}:\n{proc.stdout}\n{proc.stderr}")
    return wall, cpu, proc


def front_command(front, dem, out, work, cache):
    """(command, env) of one run of ``front`` writing ``out``."""
    if front == "qgis":
        env = qgisenv.qgis_process_env(
            qgisenv.link_plugin(os.path.join(work, "plugins")), os.path.join(work, "config"),
            qgisenv.venv_site_packages(os.path.join(ROOT, ".venv")) or
            [p for p in sys.path if p.endswith("site-packages") and p.startswith(sys.prefix)],
            cache)
        return ([qgisenv.qgis_process_executable(), "run", "skyshade:horizon", f"--INPUT={dem}",
                 "--BAND=1", f"--OUTPUT={out}"], env)
    env = dict(os.environ, NUMBA_CACHE_DIR=cache)
    if front == "cli":
        return [sys.executable, "-c", CLI, "horizon", dem, out], env
    return [sys.executable, "-c", API, dem, out], env


def compile_lines(text):
    return [line.strip() for line in text.splitlines() if "compiling" in line.lower()]


def measure(front, dem, work, runs):
    cache = os.path.join(work, f"numba-cache-{front}")
    shutil.rmtree(cache, ignore_errors=True)
    os.makedirs(cache)
    if front == "qgis":
        _, env = front_command(front, dem, "", work, cache)
        qgisenv.enable_plugin(env)
    rows = []
    for i, label in enumerate(["cold"] + ["warm"] * runs):
        out = os.path.join(work, f"{front}-{i}.tif")
        cmd, env = front_command(front, dem, out, work, cache)
        wall, cpu, proc = timed(cmd, env)
        rows.append((label, wall, cpu, compile_lines(proc.stdout + proc.stderr)))
    return rows


# -- which kernels compile ---------------------------------------------------------------------
PROFILE = BOOT + r"""
import time
from numba.core import event

class Compiles(event.Listener):
    def __init__(self):
        self.stack, self.own, self.count, self.sigs = [], {}, {}, {}
    def on_start(self, ev):
        d = ev.data["dispatcher"]
        name = f"{d.py_func.__module__.split('.')[-1]}.{d.py_func.__name__}"
        self.stack.append([name, time.process_time(), 0.0])
        self.sigs.setdefault(name, []).append([str(a) for a in ev.data["args"]])
    def on_end(self, ev):
        name, t0, inner = self.stack.pop()
        total = time.process_time() - t0
        self.own[name] = self.own.get(name, 0.0) + total - inner
        self.count[name] = self.count.get(name, 0) + 1
        if self.stack:
            self.stack[-1][2] += total

rec = Compiles()
t0 = time.process_time()
with event.install_listener("numba:compile", rec):
    import skyshade
    skyshade.horizon_file(sys.argv[1], sys.argv[2])
total = time.process_time() - t0
print(f"run: {total:.1f} s CPU, of which compiling {sum(rec.own.values()):.1f} s")
print(f"{'dispatcher':42s} {'specialisations':>15s} {'own compile CPU s':>18s}")
for name, own in sorted(rec.own.items(), key=lambda kv: -kv[1]):
    print(f"{name:42s} {rec.count[name]:15d} {own:18.2f}")
if "-v" in sys.argv:   # the arguments in which a kernel's specialisations differ
    for name, sigs in rec.sigs.items():
        if len(sigs) > 1:
            print(name)
            for s in sigs:
                print("   ", "; ".join(f"arg {i}: {a}" for i, a in enumerate(s)
                                     if len({str(t[i:i + 1]) for t in sigs}) > 1)[:300])
"""


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--front", default="qgis,cli", help="qgis, cli, api (comma-separated)")
    p.add_argument("--size", type=int, default=200, help="rows and columns of the DEM")
    p.add_argument("--warm-runs", type=int, default=1)
    p.add_argument("--kernels", action="store_true", help="per-kernel compile cost instead")
    p.add_argument("-v", "--verbose", action="store_true",
                   help="with --kernels: every signature of a kernel compiled more than once")
    args = p.parse_args(argv)
    work = tempfile.mkdtemp(prefix="skyshade-cold-")
    try:
        dem = make_dem(os.path.join(work, "dem.tif"), args.size)
        print(f"DEM {args.size} x {args.size}; load {os.getloadavg()[0]:.2f} "
              f"{os.getloadavg()[1]:.2f} at the start; {os.cpu_count()} CPUs")
        if args.kernels:
            cache = os.path.join(work, "numba-cache")
            cmd = [sys.executable, "-c", PROFILE, dem, os.path.join(work, "v.tif")]
            wall, cpu, proc = timed(cmd + (["-v"] if args.verbose else []),
                                    dict(os.environ, NUMBA_CACHE_DIR=cache))
            print(proc.stdout, end="")
            print(f"wall {wall:.1f} s, CPU {cpu:.1f} s; load {os.getloadavg()[0]:.2f}")
            return 0
        print(f"{'front':6s} {'run':5s} {'wall s':>8s} {'CPU s':>8s}  first-run message")
        for front in args.front.split(","):
            rows = measure(front, dem, work, args.warm_runs)
            for label, wall, cpu, said in rows:
                print(f"{front:6s} {label:5s} {wall:8.1f} {cpu:8.1f}  {' | '.join(said)[:150]}",
                      flush=True)
            warm_cpu = min(r[2] for r in rows[1:])
            warm_wall = min(r[1] for r in rows[1:])
            print(f"{front:6s} cold - warm: {rows[0][1] - warm_wall:.1f} s wall, "
                  f"{rows[0][2] - warm_cpu:.1f} s CPU; load {os.getloadavg()[0]:.2f}", flush=True)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
