"""`make bench`: the numbers the help quotes about the techniques' known limits, measured here.

Each claim is measured on a small synthetic scene with a closed form (tests/synthetic.py,
method.html §9), by the core functions the algorithms call (in-process, no qgis_process:
the algorithms add only I/O around them), and written into the help pages and the README
wherever the text carries its marker::

    <!--hn:KEY-->VALUE<!--/hn-->

tests/test_help_numbers.py measures the same afresh and fails when a page disagrees.

* ``canyon_<N>``: multi-hillshade (N sources, cast shadows) on the floor of a canyon 300 m
  deep whose floor is 30 m wide (three 10 m cells; walls as one-cell ramps, so 40 m between
  the walls' mid-heights), running north-south, i.e. along two of the sources' azimuths:
  the mean floor value less Oke's closed form.  ``canyon1m_121``: the same canyon on 1 m
  cells (29 floor cells, walls 30 m apart).  ``canyon_cap_121``: the zenith cap's share
  ``(1 - cos e) / sum w sin(theta)`` that a pit is bounded by, for comparison.
* ``pit_<N>``: a cylindrical pit 100 m deep, 9 m across (horizons of 87 deg all round):
  the floor centre less the horizon technique's value (48 sectors).
* ``max_<Ns>``: SECTOR_VALUE max (the maximum of 4 sub-rays per sector) on the floor of a
  canyon as deep as wide (H = W = 10 m, 1 m cells), Ns sectors: mean error against Oke's
  closed form; ``centre_48`` the default centre ray's, for comparison.
* ``plane_<N>``: multi-hillshade on an open plane of 30 deg facing north: V (mean of the
  interior cells); ``plane_exact`` = (1 + cos 30 deg)/2.

Run alone: ``NUMBA_CACHE_DIR=build/numba-cache .venv/bin/python scripts/help_numbers.py``
(``--check``: report differences, write nothing, exit 1 if any).
"""
import argparse
import glob
import math
import os
import re
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, "tests"))
import _pkg  # noqa: E402,F401  (the checkout as package "skyshade")
import synthetic as S  # noqa: E402

from skyshade.core.geometry import GridGeometry  # noqa: E402
from skyshade.core.horizon.horizons import SECTOR_CENTRE, SECTOR_MAX, sky_radiance  # noqa: E402
from skyshade.core.hillshade.multihillshade import multihillshade_tile  # noqa: E402
from skyshade.core.sky.sky_weights import sky_samples_for_count  # noqa: E402

COUNTS = (25, 121, 529)
MARKER = re.compile(r"<!--hn:([a-z0-9_]+)-->(.*?)<!--/hn-->", re.S)
# the pages that carry markers (every marker found is checked; these must carry the keys named)
PAGES = {
    "help/multihillshade.html": ["canyon_25", "canyon_121", "canyon_529", "canyon1m_121",
                                 "plane_25", "plane_121", "plane_529", "plane_exact"],
    "help/method.html": ["canyon_121", "canyon1m_121", "max_32", "max_48",
                         "plane_25", "plane_121", "plane_529", "plane_exact"],
    "help/horizon.html": ["max_32", "max_48"],
    "help/failure-regimes.html": ["canyon_121", "pit_25", "pit_121", "pit_529"],
    "README.md": ["canyon_121", "plane_121", "plane_exact"],
}


def _floor_excess(case, V):
    rows, cols, exp = (np.array(v) for v in zip(*case.points))
    floor = case.z[rows, cols] == 0.0
    return float(np.mean(V[rows, cols][floor] - exp[floor]))


def canyon_excess(count, cell=10.0, n_floor=3, H=300.0):
    """Mean floor excess of multi-hillshade over Oke's form in a north-south canyon."""
    case = S.canyon(H=H, n_floor=n_floor, cell=cell, offsets=[0])
    V = multihillshade_tile(case.z, case.geometry, sky_samples_for_count(count))
    return _floor_excess(case, V)


def zenith_cap_share(count):
    """What the never-shadowed zenith source alone gives a flat floor: (1 - cos e) / P."""
    s = sky_samples_for_count(count)
    return s.zenith_weight / s.plain_response()


def pit_excess(count):
    """Multi-hillshade less the horizon technique at the centre of a deep cylindrical pit
    (tests/test_multihillshade.py's pit: horizons of 87 deg all round)."""
    n, c = 41, 20
    yy, xx = np.mgrid[0:n, 0:n]
    z = np.where(np.hypot(yy - c, xx - c) <= 4.0, 0.0, 100.0)
    g = GridGeometry.projected(n, 1.0, 1.0)
    Vm = multihillshade_tile(z, g, sky_samples_for_count(count))
    Vh, _ = sky_radiance(z, g)
    return float(Vm[c, c] - Vh[c, c])


def sector_value_bias(n_sectors, sector_value=SECTOR_MAX):
    """Mean V error on the floor of a canyon as deep as wide (H = W = 10 m, 1 m cells)."""
    case = S.canyon(min_ray_angle=S.SUBRAY_ANGLE)
    z, g, pts = case
    V, _ = sky_radiance(z, g, n_sectors, sector_value=sector_value)
    return float(np.mean([V[r, c] - v for r, c, v in pts if v < 1.0]))


def open_plane(count, slope_deg=30.0):
    """Multi-hillshade V on an open plane facing north (mean of the interior cells)."""
    n, dx = 16, 10.0
    yy = np.mgrid[0:n, 0:n][0]
    z = 500.0 + math.tan(math.radians(slope_deg)) * yy * dx  # rising southwards
    g = GridGeometry.projected(n, dx, dx)
    V = multihillshade_tile(z, g, sky_samples_for_count(count))
    return float(V[3:-3, 3:-3].mean())


def measure():
    """{key: value} of every number the help quotes (floats)."""
    m = {}
    for n in COUNTS:
        m[f"canyon_{n}"] = canyon_excess(n)
        m[f"pit_{n}"] = pit_excess(n)
        m[f"plane_{n}"] = open_plane(n)
    m["canyon1m_121"] = canyon_excess(121, cell=1.0, n_floor=29)
    m["canyon_cap_121"] = zenith_cap_share(121)
    m["max_32"] = sector_value_bias(32)
    m["max_48"] = sector_value_bias(48)
    m["centre_48"] = sector_value_bias(48, SECTOR_CENTRE)
    m["plane_exact"] = S.v_plane(math.radians(30.0))
    return m


def formatted(m):
    """The text each marker shows: V to 4 decimals (``plane_*``), errors signed to 3
    (negative ones with HTML's minus sign; the README gets a hyphen)."""
    return {k: f"{v:.4f}" if k.startswith("plane") else f"{v:+.3f}".replace("-", "&minus;")
            for k, v in m.items()}


def page_text(text, values, markdown=False):
    """``text`` with every marker's value replaced (unknown keys left alone)."""
    def sub(mo):
        key = mo.group(1)
        if key not in values:
            return mo.group(0)
        v = values[key].replace("&minus;", "-") if markdown else values[key]
        return f"<!--hn:{key}-->{v}<!--/hn-->"
    return MARKER.sub(sub, text)


def markers(text):
    """[(key, shown value)] of every marker in ``text``."""
    return MARKER.findall(text)


def pages(root=ROOT):
    found = sorted(set(glob.glob(os.path.join(root, "help", "*.html"))
                       + [os.path.join(root, "README.md")]))
    return [p for p in found if os.path.exists(p)]


def update(values, root=ROOT, check=False, log=print):
    """Write the values into every page's markers; returns the list of (page, key, old, new)
    that differ (with ``check`` nothing is written)."""
    diffs = []
    for path in pages(root):
        text = open(path, encoding="utf-8").read()
        md = path.endswith(".md")
        new = page_text(text, values, markdown=md)
        if new == text:
            continue
        for (k, old), (_, now) in zip(markers(text), markers(new)):
            if old != now:
                diffs.append((os.path.relpath(path, root), k, old, now))
        if not check:
            with open(path, "w", encoding="utf-8") as f:
                f.write(new)
    for d in diffs:
        log(f"  {'differs' if check else 'updated'}: {d[0]} {d[1]}: {d[2]} -> {d[3]}")
    return diffs


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="write nothing; exit 1 on a difference")
    args = parser.parse_args(argv)
    m = measure()
    for k, v in sorted(m.items()):
        print(f"{k:16s} {v:+.5f}")
    diffs = update(formatted(m), check=args.check)
    print(f"help numbers: {len(m)} measured, {len(diffs)} page values "
          f"{'differ' if args.check else 'changed'}")
    return 1 if (args.check and diffs) else 0


if __name__ == "__main__":
    sys.exit(main())
