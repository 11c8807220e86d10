"""Where one ``sky_radiance`` call spends its time, per kernel (method.html section 4.7).

V alone (AT_DEFAULTS), spectral fractal (tests/synthetic.py, 30 m cells, 1,500 m relief), 32
sectors, the unlimited radius and the automatic one (core.geometry.automatic_radius of the
scene, with the earth curvature where core.geometry.curvature_matters says so: the windowed
sweep), one tile, in-process after compilation.  Each kernel of ``core.kernels.horizon_entry`` is timed from Python
(wall and CPU time of the process, all threads); "Python" is the rest of the call.  The best
of N repeats (by the call's CPU time) is printed as an HTML table row and a text line.

    python scripts/profile_core.py [--sizes 500 2000] [--repeats 3] [--sectors 32] [--passes]
                                   [--far]

--passes: the unlimited sweep kernel's two passes per line (method.html section 4.7) on one
thread, the gathering pass alone and the whole sweep (the hull pass is the difference), on the
fractal and on a tilted plane, the first octant's directions of the sectors, every case in each
round, the least of each.

--far: one tile of the far field instead (method.html section 5.1): the interior tile of the
10,000^2 DEM of ``scripts/bench_far.py`` (1 m cells, made in build/bench if missing) at the
defaults of skyshade:horizon (48 sectors), through ``core.run.jobs.compute_tile``; its far-field
kernels timed beside the others.
"""
import argparse
import importlib
import math
import os
import pathlib
import sys
import time

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "tests"))
import _pkg  # noqa: E402,F401
from skyshade.core.horizon import horizons  # noqa: E402
from skyshade.core.numba_runtime import kernels  # noqa: E402
from skyshade.core.geometry import GridGeometry, automatic_radius, curvature_matters  # noqa: E402
from synthetic import spectral_fractal  # noqa: E402

# a sum as skyshade:horizon makes it at its defaults: V alone, no sky-view factor (until
# 2026-12-25 this profile and scripts/ab_core.py's A/B summed the sky-view factor too)
AT_DEFAULTS = dict(sky_view=False)
TIMED = ("sweep", "near_field", "radiance_from_tan", "horn_gradient")
FAR_TIMED = TIMED + ("far_vertices", "carry_level", "carry_down", "block_extremes")
FAR_SIZE = 10000


class Timer:
    """Wraps the timed kernels of the kernel module; sums their wall and CPU time."""

    def __init__(self, K, timed=TIMED):
        self.K = K
        self.timed = timed
        self.wall = dict.fromkeys(timed, 0.0)
        self.cpu = dict.fromkeys(timed, 0.0)
        self.orig = {name: getattr(K, name) for name in timed}

    def __enter__(self):
        for name in self.timed:
            setattr(self.K, name, self._wrap(name, self.orig[name]))
        return self

    def __exit__(self, *exc):
        for name in self.timed:
            setattr(self.K, name, self.orig[name])

    def _wrap(self, name, f):
        def timed(*args):
            w, c = time.perf_counter(), time.process_time()
            out = f(*args)
            self.wall[name] += time.perf_counter() - w
            self.cpu[name] += time.process_time() - c
            return out
        return timed


def raster_diagonal(z, g):
    """Metres across the raster's diagonal."""
    return math.hypot(z.shape[0] * g.dy, z.shape[1] * g.dx_ref)


def automatic_setting(z, g):
    """The scene's automatic search radius (0 where it reaches across the raster: the
    unlimited sweep) and whether the earth's curvature matters at that distance."""
    lo, hi, steep = horizons.scene_statistics(z, g)
    radius = automatic_radius(hi - lo, steep)
    extent = raster_diagonal(z, g)
    radius = 0.0 if radius >= extent else radius
    return radius, curvature_matters(radius if radius > 0 else extent)


def profile(n, sectors, radius_kind, repeats):
    z = spectral_fractal(n, n, seed=1, relief=1500.0)
    g = GridGeometry.projected(n, 30.0, 30.0)
    if radius_kind == "unlimited":
        radius, curvature = 0.0, False
    else:
        radius, curvature = automatic_setting(z, g)
    K = kernels("kernels.horizon_entry")
    horizons.sky_radiance(z[:64, :64], g.rows(0, 64), 4, radius=radius, curvature=curvature)
    best = None
    for _ in range(repeats):
        with Timer(K) as t:
            w, c = time.perf_counter(), time.process_time()
            horizons.sky_radiance(z, g, sectors, radius=radius, curvature=curvature,
                                  **AT_DEFAULTS)
            wall, cpu = time.perf_counter() - w, time.process_time() - c
        if best is None or cpu < best[1]:
            best = (wall, cpu, dict(t.wall), dict(t.cpu))
    return radius, curvature, best


def far_field_tile(package="skyshade.core"):
    """(compute, tile) of the far-field profile's tile with the core ``package`` (this
    checkout's, or a base's: scripts/ab_core.py): ``compute()`` runs the tile (its outputs),
    ``tile`` is its core.run.tiling.Tile; the plan and the pyramid made first, untimed."""
    import bench_far
    jobs = importlib.import_module(package + ".run.jobs")
    rasters = importlib.import_module(package + ".run.rasters")
    src = rasters.GdalSource(bench_far.dem(FAR_SIZE))
    job = jobs.plan_job("horizon", src, jobs.horizon_settings())
    if job.plan.far is None:
        raise SystemExit(f"{FAR_SIZE:,}^2 took no far field")
    pyramid = jobs.make_pyramid(job, src.read)
    # the middle tile of the middle row (past the middle for an even count): halo on every side
    tiles = job.plan.tiles
    side = math.isqrt(len(tiles))
    tile = tiles[(side // 2) * side + side // 2]
    z = src.read(tile.r0, tile.r1, tile.c0, tile.c1)
    return (lambda: jobs.compute_tile(job, tile, z, pyramid)), tile, job


def profile_far(repeats):
    """The far-field tile's best of ``repeats`` by CPU time, per kernel."""
    compute, tile, job = far_field_tile()
    compute()  # compiles, or loads the cache
    best = None
    K = kernels("kernels.horizon_entry")
    for _ in range(repeats):
        with Timer(K, FAR_TIMED) as t:
            w, c = time.perf_counter(), time.process_time()
            compute()
            wall, cpu = time.perf_counter() - w, time.process_time() - c
        if best is None or cpu < best[1]:
            best = (wall, cpu, dict(t.wall), dict(t.cpu))
    return tile, job, best


def print_far(repeats):
    tile, job, (wall, cpu, kw, kc) = profile_far(repeats)
    core = (tile.wr1 - tile.wr0) * (tile.wc1 - tile.wc0)
    per = core * job.settings["sweeps"]
    rest = cpu - sum(kc.values())
    shares = [kc[k] / cpu for k in FAR_TIMED] + [rest / cpu]
    label = (f"far field, {FAR_SIZE:,}^2 (tile of {tile.r1 - tile.r0:,} x {tile.c1 - tile.c0:,}, "
             f"core {tile.wr1 - tile.wr0:,} x {tile.wc1 - tile.wc0:,} of {len(job.plan.tiles)})")
    print(f"{label}: wall {wall:.3f} s, CPU {cpu:.3f} s = {cpu / per * 1e9:.1f} ns CPU per core "
          f"cell and direction; " + ", ".join(f"{k} {s:.0%} (CPU {kc[k]:.3f} s, wall {kw[k]:.3f} s)"
                                              for k, s in zip(FAR_TIMED, shares))
          + f", Python and the rest {shares[-1]:.0%}", flush=True)
    print(f"<tr><td>{label}</td><td>{wall:.3f} s</td><td>{cpu:.3f} s</td>"
          f"<td>{cpu / per * 1e9:.1f} ns</td>" + "".join(f"<td>{s:.0%}</td>" for s in shares)
          + "</tr>")


def gathering_pass():
    """A kernel that runs only the gathering pass (``lines.gather_columns``) of every line of a
    direction, as the unlimited sweep does before its hull pass."""
    from numba import njit
    from skyshade.core.kernels import lines
    from skyshade.core.kernels.records import LineColumns

    @njit(nogil=True)
    def run(d):
        n_rows, n_cols = d.surface.heights.shape
        e = np.empty
        cols = LineColumns(e(n_cols), e(n_cols), e(n_cols), e(n_cols), e(n_cols), e(n_cols),
                           e(n_cols))
        for i in range(d.lines.count):
            k = d.lines.first + i
            first, last = lines.line_columns(k, d.lines, n_rows, n_cols)
            if first <= last:
                lines.gather_columns(d, k, first, last, cols)
    return run


def passes(sizes, repeats, sectors=32):
    """{(size, terrain): (gathering pass, whole sweep)} in ns per cell and direction on one
    thread: the unlimited sweep kernel of the first octant's directions of ``sectors``, every
    case in each round (so that the machine's drift falls on all of them alike), the least
    of each."""
    import numba
    from skyshade.core.horizon.direction import Direction, Surface, plan_direction
    K = kernels("kernels.horizon_entry")
    gather = gathering_pass()
    cases = {}
    for n in sizes:
        g = GridGeometry.projected(n, 30.0, 30.0)
        y, x = np.mgrid[0:n, 0:n] * 30.0
        terrains = {"fractal": spectral_fractal(n, n, seed=1, relief=1500.0),
                    "tilted plane (1:10 east, 1:20 north)": 0.1 * x + 0.05 * y}
        for name, z in terrains.items():
            sweep = horizons.HorizonSweep(z, g)
            out = np.empty(z.shape)
            directions = []
            for phi in horizons.sector_azimuths(sectors)[:sectors // 8]:
                plan = plan_direction(phi, g, z.shape)
                o = plan.orientation
                d = Direction(Surface(o.view(sweep.z), o.view(getattr(sweep, plan.gradient)),
                                      0.0), plan.lines, plan.columns, plan.steps)
                directions.append((d, o.view(out),
                                   K.sweep_strategy(d.lines, d.surface.heights.shape[0])))
            cases[n, name] = directions
    stages = {"gathering": lambda d, h, st: gather(d),
              "sweep": lambda d, h, st: K.sweep(d, h, 1, st)}
    kept = numba.get_num_threads()
    numba.set_num_threads(1)
    try:
        best = {(c, s): math.inf for c in cases for s in stages}
        for _ in range(repeats + 1):   # the first round compiles, or loads the cache
            for c, directions in cases.items():
                for s, run in stages.items():
                    w = time.perf_counter()
                    for d, h, st in directions:
                        run(d, h, st)
                    best[c, s] = min(best[c, s], time.perf_counter() - w)
    finally:
        numba.set_num_threads(kept)
    return {c: tuple(best[c, s] * 1e9 / (c[0] * c[0] * len(directions)) for s in stages)
            for c, directions in cases.items()}


def print_passes(sizes, repeats, sectors):
    rows = []
    for (n, terrain), (gathering, whole) in passes(sizes, repeats, sectors).items():
        label = f"{n:,}^2, {terrain}"
        print(f"{label}: one thread, ns per cell and direction: gathering pass {gathering:.1f}, "
              f"hull pass {whole - gathering:.1f}, the sweep {whole:.1f} (least of {repeats})",
              flush=True)
        rows.append(f"<tr><td>{label}</td><td>{gathering:.1f} ns</td>"
                    f"<td>{whole - gathering:.1f} ns</td><td>{whole:.1f} ns</td></tr>")
    print("\n".join(rows))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[500, 2000])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--sectors", type=int, default=32)
    ap.add_argument("--passes", action="store_true",
                    help="the unlimited sweep's gathering and hull passes, one thread")
    ap.add_argument("--far", action="store_true", help="one far-field tile instead")
    a = ap.parse_args()
    import numba
    print(f"threads {numba.get_num_threads()}, load {os.getloadavg()[0]:.2f} "
          f"{os.getloadavg()[1]:.2f} {os.getloadavg()[2]:.2f}")
    if a.far:
        print_far(a.repeats)
        return
    if a.passes:
        print_passes(a.sizes, a.repeats, a.sectors)
        return
    rows = []
    for n in a.sizes:
        for kind in ("unlimited", "automatic"):
            radius, curv, (wall, cpu, kw, kc) = profile(n, a.sectors, kind, a.repeats)
            per = n * n * a.sectors
            rest = cpu - sum(kc.values())
            shares = [kc[k] / cpu for k in TIMED] + [rest / cpu]
            label = (f"{n:,}^2, {kind}" + (f" ({radius:,.0f} m{', curvature' if curv else ''})"
                                           if radius > 0 else ""))
            print(f"{label}: wall {wall:.3f} s, CPU {cpu:.3f} s = {cpu / per * 1e9:.1f} ns CPU per "
                  f"cell and direction; " + ", ".join(
                      f"{k} {s:.0%} (CPU {kc[k]:.3f} s, wall {kw[k]:.3f} s)"
                      for k, s in zip(TIMED, shares)) + f", Python and the rest {shares[-1]:.0%}",
                  flush=True)
            rows.append(f"<tr><td>{label}</td><td>{wall:.3f} s</td><td>{cpu:.3f} s</td>"
                        f"<td>{cpu / per * 1e9:.1f} ns</td>"
                        + "".join(f"<td>{s:.0%}</td>" for s in shares) + "</tr>")
    print("\n".join(rows))


if __name__ == "__main__":
    main()
