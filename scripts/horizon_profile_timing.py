"""The time per point of skyshade:horizonprofile's core on the largest shipped DEM (Big
Tujunga, SRTM 30 m, 1197 x 643), written between help/horizonprofile.html's
``<!--profile-timing-->`` markers: 20 points, 360 azimuths, the whole raster (the reach of
the automatic radius there), curvature on; best of 3, after a warm-up (the kernel compiled).

    python3 scripts/horizon_profile_timing.py
"""
import os
import re
import sys
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tests"))
import _pkg  # noqa: E402,F401  (the checkout as package skyshade)

from skyshade.core.horizon import horizon_profile as hp  # noqa: E402
from test_reference_accuracy import load_dem  # noqa: E402

PAGE = os.path.join(ROOT, "help", "horizonprofile.html")
START, END = "<!--profile-timing-->", "<!--/profile-timing-->"


def main():
    z, g = load_dem(os.path.join(ROOT, "data", "bigtujunga_srtm1_utm11n_30m.tif"))
    rng = np.random.default_rng(1)
    ok = np.flatnonzero(np.isfinite(z))
    rows, cols = np.unravel_index(rng.choice(ok, 20, replace=False), z.shape)
    hp.horizon_profile(z, g, rows[:1], cols[:1], 8, 0.0, True)   # compile / load
    best = min(_timed(lambda: hp.horizon_profile(z, g, rows, cols, 360, 0.0, True))
               for _ in range(3))
    import numba
    load = os.getloadavg()[0]
    text = (f"{START}On the largest shipped DEM (Big Tujunga, SRTM 30 m, {z.shape[1]} x "
            f"{z.shape[0]} cells), 360 azimuths to the raster's edge, curvature on: "
            f"{1000 * best / len(rows):.1f} ms per point (20 points, best of 3, the core, "
            f"Numba {numba.__version__} with {numba.get_num_threads()} threads, load average "
            f"{load:.1f}; scripts/horizon_profile_timing.py){END}")
    page = open(PAGE, encoding="utf-8").read()
    page = re.sub(re.escape(START) + ".*?" + re.escape(END), lambda m: text, page, flags=re.S)
    with open(PAGE, "w", encoding="utf-8") as f:
        f.write(page)
    print(text)


def _timed(fn):
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0


if __name__ == "__main__":
    main()
