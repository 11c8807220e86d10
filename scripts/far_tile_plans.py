"""Tile plans of a far-field run against each other, timed in rounds (method.html section 5.1).

A run's CPU time is modelled from one tile of each class (the first, a middle and the last
tile along each axis, weighted by how many tiles of that class the plan has), so that a
plan's tiles can be timed against another plan's in the same rounds: the machine's drift
then reaches every plan alike, which two whole runs of 8 minutes each cannot promise.  The
DEM is the 10,000^2 one of scripts/bench_far.py (1 m cells, made in build/bench if missing),
at the defaults of skyshade:horizon; TILE_SIZE 0 is the default plan.

    python scripts/far_tile_plans.py [--rounds 2] [--sizes 0 2000 2500] [--n 10000]
"""
import argparse
import math
import os
import pathlib
import sys
import time

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parent / "tests"))
import _pkg  # noqa: E402,F401
import bench_far  # noqa: E402
from skyshade.core.run import jobs, rasters  # noqa: E402


def classes(tiles):
    """[(tile, weight)]: one tile of each (row class, column class), first / middle / last."""
    n = math.isqrt(len(tiles))
    if n * n != len(tiles) or n < 3:
        raise SystemExit(f"{len(tiles)} tiles: the model needs a square plan of 3 x 3 or more")
    picks = [(0, 1), (n // 2, n - 2), (n - 1, 1)]
    return [(tiles[i * n + j], wi * wj) for i, wi in picks for j, wj in picks]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--sizes", type=int, nargs="+", default=[0, 2000, 2500])
    ap.add_argument("--n", type=int, default=10000)
    a = ap.parse_args(argv)
    src = rasters.GdalSource(bench_far.dem(a.n))
    plans = []
    for size in a.sizes:
        job = jobs.plan_job("horizon", src, jobs.horizon_settings(
            **({} if size == 0 else {"tile_size": size})))
        if job.plan.far is None:
            raise SystemExit(f"{a.n:,}^2 took no far field")
        plans.append((size, job, jobs.make_pyramid(job, src.read), classes(job.plan.tiles)))
    warm = plans[0][3][4][0]
    jobs.compute_tile(plans[0][1], warm, src.read(warm.r0, warm.r1, warm.c0, warm.c1),
                      plans[0][2])  # compiles, or loads the cache
    seconds = {size: [[] for _ in range(9)] for size, *_ in plans}
    for r in range(a.rounds):
        for k in range(9):
            # each class's tiles of every plan one after another, the order turned each time
            for size, job, pyramid, cls in (plans if (k + r) % 2 == 0 else plans[::-1]):
                tile = cls[k][0]
                z = src.read(tile.r0, tile.r1, tile.c0, tile.c1)
                c = time.process_time()
                jobs.compute_tile(job, tile, z, pyramid)
                seconds[size][k].append(time.process_time() - c)
        base = sum(s[-1] * w for s, (_, w) in zip(seconds[plans[0][0]], plans[0][3]))
        for size, job, _, cls in plans:
            total = sum(s[-1] * w for s, (_, w) in zip(seconds[size], cls))
            t = cls[4][0]
            print(f"round {r + 1}: TILE_SIZE {size or 'default'}: {len(job.plan.tiles)} tiles, "
                  f"middle tile {t.r1 - t.r0:,}^2 read for {t.wr1 - t.wr0:,}^2; modelled run "
                  f"{total:.0f} s CPU, {total / base:.3f} of the first plan "
                  f"(load {os.getloadavg()[0]:.1f})", flush=True)


if __name__ == "__main__":
    main()
