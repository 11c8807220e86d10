"""A/B of the horizon core against a base commit (default fe8f10e, main before issue 12).

Outputs: horizon tangents at several azimuths and sky_radiance's V and SVF, on random tiles
(nodata, geographic rows, curvature, radii 0 and finite, shapes 1 x 1 to 70 x 70, the three
sector values, tiles of a bigger raster) and on every shipped DEM in data/ (48 sectors, radius 0
and a finite one).  Speed: core ns per cell and direction, 1000 x 1000 fractal (30 m cells,
1,500 m relief; or --sizes) at 32 sectors, the unlimited radius, the automatic one (where it
is shorter than the diagonal), a third of the diagonal (the windowed sweep) and 3,000 m (the
direct march), old and new runs interleaved, best of N each by wall and
CPU time.

    python scripts/ab_core.py [--base REV] [--tiles 300] [--dems] [--speed N] [--sizes 500 2000]
                              [--far N] [--memory]

--far N: one far-field tile (``scripts/profile_core.py --far``'s), old and new interleaved,
best of N each, and whether its V is the same bit for bit.  --memory: the traced peak
bytes a cell of both cores' sky_radiance (unlimited and windowed).

The base's core is exported (``git archive``) to a temporary folder and imported as the
package ``oldcore`` beside this checkout's ``skyshade.core``.
"""
import argparse
import gc
import importlib
import math
import os
import pathlib
import subprocess
import sys
import tempfile
import time

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(ROOT / "tests"))
import _pkg  # noqa: E402,F401
from profile_core import AT_DEFAULTS  # noqa: E402  (the speed and memory A/B's sums)
from skyshade.core.horizon import horizons as new  # noqa: E402
from skyshade.core.geometry import GridGeometry  # noqa: E402
from synthetic import spectral_fractal  # noqa: E402


# main before issue 12 cleared a windowed line's tangents from ``last + 1`` on, which counts
# from the end when the line leaves the grid before column 0 (last < -1): the cells between it
# and the previous line then read another line's, or a never written, tangent.  The fixed base
# has only that line changed.
STALE = ("    up[last + 1:] = np.nan\n    dn[last + 1:] = np.nan\n",
         "    up[max(last + 1, 0):] = np.nan\n    dn[max(last + 1, 0):] = np.nan\n")


def load_old(base, name="oldcore", fix_stale=False):
    """The base commit's core as the package ``name``."""
    # one folder per commit and name, kept: git archive gives the files the commit's time, so
    # Numba's cache of the base's kernels (keyed by path and time) serves the next run too
    sha = subprocess.run(["git", "-C", str(ROOT), "rev-parse", base], check=True,
                         capture_output=True, text=True).stdout.strip()
    folder = pathlib.Path(tempfile.gettempdir()) / f"ab_core_{sha[:12]}_{name}"
    if not (folder / name).is_dir():
        work = pathlib.Path(tempfile.mkdtemp(prefix="ab_core_"))
        tar = subprocess.run(["git", "-C", str(ROOT), "archive", base, "core"], check=True,
                             capture_output=True).stdout
        subprocess.run(["tar", "-x", "-C", str(work)], input=tar, check=True)
        (work / "core").rename(work / name)
        folder.mkdir(exist_ok=True)
        (work / name).rename(folder / name)
    if fix_stale and has_stale(folder / name):
        kernels = _kernels_file(folder / name)
        kernels.write_text(kernels.read_text().replace(*STALE))
    sys.path.insert(0, str(folder))
    try:
        return importlib.import_module(f"{name}.horizon.horizons")
    except ModuleNotFoundError:   # a base before core/ had its subfolders
        return importlib.import_module(f"{name}.horizons")


def _kernels_file(package):
    """The module of the sweep's entry points in a base's core (its name before and after
    core/ had its subfolders)."""
    new = package / "kernels" / "horizon_entry.py"
    return new if new.is_file() else package / "_horizon_kernels.py"


def has_stale(package):
    """Whether a base's core still has the stale line that ``load_old(fix_stale=True)`` fixes."""
    kernels = _kernels_file(package)
    return kernels.is_file() and kernels.read_text().count(STALE[0]) == 1


class Diff:
    """Largest |new - old| over finite values; counts of cells whose NaN / inf pattern differs."""

    def __init__(self):
        self.max_abs = 0.0
        self.pattern = 0
        self.changed = 0
        self.compared = 0
        self.worst = ""

    def add(self, a, b, where):
        a = np.asarray(a, dtype=np.float64)
        b = np.asarray(b, dtype=np.float64)
        self.compared += a.size
        same = (a == b) | (np.isnan(a) & np.isnan(b))
        finite = np.isfinite(a) & np.isfinite(b)
        self.pattern += int(np.count_nonzero(~same & ~finite))
        self.changed += int(np.count_nonzero(~same))
        if finite.any():
            d = float(np.max(np.abs(a[finite] - b[finite])))
            if d > self.max_abs:
                self.max_abs, self.worst = d, where

    def line(self, name):
        return (f"{name}: {self.compared} values, {self.changed} not identical, max |diff| "
                f"{self.max_abs:.3g}"
                f"{' at ' + self.worst if self.worst else ''}, NaN/inf pattern differs at "
                f"{self.pattern}")


def random_case(rng):
    """(heights of the tile, tile geometry, origin, raster shape, radius, curvature, sectors, mode)."""
    n, m = int(rng.integers(1, 71)), int(rng.integers(1, 71))
    big = rng.random() < 0.5
    GN = n + (int(rng.integers(0, 40)) if big else 0)
    GM = m + (int(rng.integers(0, 40)) if big else 0)
    r0, c0 = int(rng.integers(0, GN - n + 1)), int(rng.integers(0, GM - m + 1))
    if rng.random() < 0.3:
        full = GridGeometry.geographic(GN, float(rng.uniform(-70, 70)), 1 / 1200, 1 / 1200)
    else:
        full = GridGeometry.projected(GN, float(rng.uniform(0.5, 40)), float(rng.uniform(0.5, 40)))
    z = spectral_fractal(max(GN, 2), max(GM, 2), seed=int(rng.integers(1 << 30)),
                         relief=float(rng.uniform(1, 2000)))[:GN, :GM]
    if rng.random() < 0.3:
        z = np.round(z / 50.0) * 50.0  # flats and exact ties
    if rng.random() < 0.4:
        z = z.copy()
        z[rng.random(z.shape) < rng.uniform(0.01, 0.3)] = np.nan
    tile = z[r0:r0 + n, c0:c0 + m]
    radius = 0.0 if rng.random() < 0.4 else float(rng.uniform(1, 60)) * full.min_cell
    return (tile, full.rows(r0, r0 + n), (r0, c0), (GN, GM), radius, bool(rng.random() < 0.4),
            int(rng.choice([4, 8, 12, 16, 32, 48])), int(rng.integers(0, 3)))


def compare_tiles(bases, count, seed=12):
    """{(base, output): Diff} of the new core against each base over ``count`` random tiles."""
    rng = np.random.default_rng(seed)
    diffs = {(b, o): Diff() for b in bases for o in ("horizon_tan", "V", "SVF")}
    for i in range(count):
        z, g, origin, shape, radius, curv, sectors, mode = random_case(rng)
        where = f"tile {i} {z.shape} r={radius:.1f} curv={curv} mode={mode}"
        phis = list(rng.uniform(0, 2 * math.pi, 4)) + [0.0, math.pi / 4, math.pi / 2, 1.25 * math.pi]
        args = dict(n_sectors=sectors, sector_value=mode, radius=radius, curvature=curv,
                    origin=origin, shape=shape)
        hs_new = new.HorizonSweep(z, g, origin, shape, radius, curv)
        h_new = [hs_new.horizon_tan(phi) for phi in phis]
        v1, s1 = new.sky_radiance(z, g, **args)
        for name, old in bases.items():
            hs_old = old.HorizonSweep(z, g, origin, shape, radius, curv)
            for phi, h in zip(phis, h_new):
                diffs[name, "horizon_tan"].add(h, hs_old.horizon_tan(phi), f"{where} phi={phi:.3f}")
            v0, s0 = old.sky_radiance(z, g, **args)
            diffs[name, "V"].add(v1, v0, where)
            diffs[name, "SVF"].add(s1, s0, where)
    return diffs


def read_dem(path):
    from osgeo import gdal
    gdal.UseExceptions()
    ds = gdal.Open(str(path))
    band = ds.GetRasterBand(1)
    z = band.ReadAsArray().astype(np.float64)
    nd = band.GetNoDataValue()
    if nd is not None:
        z[z == nd] = np.nan
    gt = ds.GetGeoTransform()
    srs = ds.GetSpatialRef()
    if srs is not None and srs.IsGeographic():
        return z, GridGeometry.geographic(z.shape[0], gt[3], gt[1], gt[5])
    return z, GridGeometry.projected(z.shape[0], gt[1], gt[5])


def compare_dems(bases):
    lines = []
    for path in sorted((ROOT / "data").glob("*.tif")):
        z, g = read_dem(path)
        for radius in (0.0, 40.0 * g.min_cell):
            v1, s1 = new.sky_radiance(z, g, new.DEFAULT_SECTORS, radius=radius)
            for name, old in bases.items():
                dv, ds = Diff(), Diff()
                v0, s0 = old.sky_radiance(z, g, new.DEFAULT_SECTORS, radius=radius)
                dv.add(v1, v0, path.name)
                ds.add(s1, s0, path.name)
                lines += [dv.line(f"{path.name} radius {radius:.0f} m V vs {name}"),
                          ds.line(f"{path.name} radius {radius:.0f} m SVF vs {name}")]
    return lines


def speed_radii(z, g):
    """The unlimited radius, the scene's automatic one where it is shorter than the raster's
    diagonal (with the earth's curvature where it matters: ``scripts/profile_core.py``'s
    setting), a third of the diagonal (the windowed sweep) and 3,000 m (the direct
    march): (label, radius, curvature)."""
    from profile_core import automatic_setting, raster_diagonal
    radii = [("unlimited", 0.0, False)]
    auto, curvature = automatic_setting(z, g)
    if auto > 0:
        radii.append(("automatic", auto, curvature))
    return radii + [("a third of the diagonal", raster_diagonal(z, g) / 3, False),
                    ("3,000 m", 3000.0, False)]


def speed(old, repeats, n=1000, sectors=32):
    """Interleaved old / new runs of V at the defaults (AT_DEFAULTS), best of ``repeats``
    each, by wall and by CPU time (all threads: less sensitive to a loaded machine), with
    the load average."""
    z = spectral_fractal(n, n, seed=1, relief=1500.0)
    g = GridGeometry.projected(n, 30.0, 30.0)
    out = []
    for label, radius, curvature in speed_radii(z, g):
        for mod in (old, new):
            # compile / load cache
            mod.sky_radiance(z[:64, :64], g.rows(0, 64), 4, radius=radius, curvature=curvature)
        best = {(k, c): math.inf for k in ("old", "new") for c in ("wall", "cpu")}
        load = os.getloadavg()[0]
        for repeat in range(repeats):
            # the order alternates: the second run of a pair was measured up to 4 % slower
            pair = (("old", old), ("new", new))
            for name, mod in pair if repeat % 2 == 0 else pair[::-1]:
                t0, c0 = time.perf_counter(), time.process_time()
                mod.sky_radiance(z, g, sectors, radius=radius, curvature=curvature,
                                 **AT_DEFAULTS)
                best[name, "wall"] = min(best[name, "wall"], time.perf_counter() - t0)
                best[name, "cpu"] = min(best[name, "cpu"], time.process_time() - c0)
        ns = {k: v / (n * n * sectors) * 1e9 for k, v in best.items()}
        label = label if radius <= 0 or label[0].isdigit() else f"{label}, {radius:,.0f} m"
        out.append(f"{n} x {n}, radius {label}: wall old {ns['old', 'wall']:.2f} ns, new "
                   f"{ns['new', 'wall']:.2f} ns per cell and direction (new/old "
                   f"{ns['new', 'wall'] / ns['old', 'wall']:.3f}); CPU old {ns['old', 'cpu']:.2f} "
                   f"ns, new {ns['new', 'cpu']:.2f} ns (new/old "
                   f"{ns['new', 'cpu'] / ns['old', 'cpu']:.3f}); best of {repeats}, load "
                   f"{load:.1f} to {os.getloadavg()[0]:.1f}")
    return out


def memory(old, n=1500, sectors=32):
    """Traced peak bytes a cell of one ``sky_radiance`` of each core at the defaults
    (AT_DEFAULTS; tracemalloc: NumPy's arrays, the sweep's float64 copy of the heights
    among them, the fractal being in Fortran order, as a run holds its float64 heights),
    1,500^2 fractal, unlimited and 15,000 m (a third of the side: the windowed sweep).  Deterministic, unlike a time: a change of a few
    bytes a cell shows."""
    import tracemalloc
    z = spectral_fractal(n, n, seed=1, relief=1500.0)
    g = GridGeometry.projected(n, 30.0, 30.0)
    out = []
    for radius in (0.0, n * 10.0):
        peaks = {}
        for name, mod in (("old", old), ("new", new)):
            # compile / load what the traced run calls: on a smaller tile the radius would
            # reach across it and take the unlimited sweep, and a changed core's windowed
            # sweep would then compile inside the trace, whose peak counts the compiler's
            # allocations too
            mod.sky_radiance(z, g, 1, radius=radius, **AT_DEFAULTS)
            gc.collect()  # no garbage of the runs before freed during the traced one
            tracemalloc.start()
            mod.sky_radiance(z, g, sectors, radius=radius, **AT_DEFAULTS)
            peaks[name] = tracemalloc.get_traced_memory()[1] / z.size
            tracemalloc.stop()
        out.append(f"{n} x {n}, radius {radius:,.0f} m, {sectors} sectors: traced peak old "
                   f"{peaks['old']:.1f} B, new {peaks['new']:.1f} B a cell (the sweep's float64 "
                   "heights included)")
    return out


def far_speed(base_package, repeats):
    """The far-field tile of both cores, interleaved in alternating order, best of
    ``repeats`` each by wall and CPU time; and how their V differ."""
    from profile_core import far_field_tile
    runs = {"old": far_field_tile(base_package)[0], "new": far_field_tile()[0]}
    best = {(k, c): math.inf for k in runs for c in ("wall", "cpu")}
    out = {name: run() for name, run in runs.items()}  # compile / load cache
    load = os.getloadavg()[0]
    for repeat in range(repeats):
        for name in ("old", "new") if repeat % 2 == 0 else ("new", "old"):
            t0, c0 = time.perf_counter(), time.process_time()
            out[name] = runs[name]()
            best[name, "wall"] = min(best[name, "wall"], time.perf_counter() - t0)
            best[name, "cpu"] = min(best[name, "cpu"], time.process_time() - c0)
    d = Diff()
    d.add(out["new"]["v"][0][1], out["old"]["v"][0][1], "far-field tile")
    return [f"far-field tile: wall old {best['old', 'wall']:.2f} s, new {best['new', 'wall']:.2f} s "
            f"(new/old {best['new', 'wall'] / best['old', 'wall']:.3f}); CPU old "
            f"{best['old', 'cpu']:.2f} s, new {best['new', 'cpu']:.2f} s (new/old "
            f"{best['new', 'cpu'] / best['old', 'cpu']:.3f}); best of {repeats}, load {load:.1f} "
            f"to {os.getloadavg()[0]:.1f}", d.line("far-field tile V vs old")]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--base", default="fe8f10e")
    ap.add_argument("--tiles", type=int, default=300)
    ap.add_argument("--dems", action="store_true")
    ap.add_argument("--speed", type=int, default=0, help="repeats of the speed A/B (0: none)")
    ap.add_argument("--sizes", type=int, nargs="+", default=[1000],
                    help="rows = columns of the speed A/B's fractal")
    ap.add_argument("--far", type=int, default=0,
                    help="repeats of the far-field tile's A/B (0: none)")
    ap.add_argument("--memory", action="store_true", help="traced peak bytes a cell")
    a = ap.parse_args()
    old = load_old(a.base)
    bases = {a.base: old}
    if has_stale(pathlib.Path(old.__file__).parent):
        # the base with only its stale line fixed first (a base after the fix has none)
        bases = {f"{a.base}+fix": load_old(a.base, "oldfix", fix_stale=True), a.base: old}
    print(f"threads: {os.environ.get('NUMBA_NUM_THREADS', 'default')}")
    if a.tiles:
        for (name, out), d in compare_tiles(bases, a.tiles).items():
            print(d.line(f"{a.tiles} tiles {out} vs {name}"))
    if a.dems:
        print("\n".join(compare_dems(bases)))
    if a.speed:
        for n in a.sizes:
            print("\n".join(speed(old, a.speed, n)), flush=True)
    if a.memory:
        print("\n".join(memory(old)), flush=True)
    if a.far:
        print("\n".join(far_speed(old.__name__.split(".")[0], a.far)), flush=True)


if __name__ == "__main__":
    main()
