"""GRASS r.sun with SkyShade's horizons (HORIZONS_GRASS) against r.sun with r.horizon's, on
the whole shipped Big Tujunga DEM (1197 x 643 cells at 30 m): beam irradiation of one day,
cell by cell, and why the cells that differ do (help/horizon.html, "Horizons for GRASS
r.sun").

The runs (tests/grass_rsun.py, GRASS as scripts/tradeoff_peers.py runs it): r.horizon at its
defaults (maxdistance the whole map, distance 1), step 15; SkyShade with RADIUS larger than
the raster; r.sun day 172, time step 0.25 h, slope and aspect from r.slope.aspect, once with
each set of maps (r.horizon's clamped at 0, and as written) and once with its own shadowing.
Then, at the cells whose beams differ by more than 1 % and at as many random cells, both
horizons against the exact horizon of the grid-line surface (tests/reference.py,
``dense_horizons(..., grid_lines_only=True)``, with the earth's curvature as both use it).

Writes help/rsun_compare.json (the measurement) and the block between the page's
``<!--rsun-compare-->`` markers, rendered from it (tests/test_grass_horizons.py checks the
page against the file).

    python3 scripts/rsun_compare.py            # measure, rewrite the json and the block
    python3 scripts/rsun_compare.py --render   # only rewrite the block from the json
    python3 scripts/rsun_compare.py --check    # exit 1 if the block is not the json's
"""
import json
import math
import os
import re
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
PAGE = os.path.join(ROOT, "help", "horizon.html")
DATA = os.path.join(ROOT, "help", "rsun_compare.json")
START, END = "<!--rsun-compare-->", "<!--/rsun-compare-->"
STEP = 15
SAMPLES = 2000


def _paths():
    sys.path.insert(0, HERE)
    sys.path.insert(0, os.path.join(ROOT, "tests"))


def measure(work=os.path.join(ROOT, "build", "rsun_compare"), log=print):
    _paths()
    import bench
    import grass_rsun
    import reference as ref
    from osgeo import gdal
    gdal.UseExceptions()  # a program: it sets GDAL's error mode itself

    from skyshade.core.horizon import grass_horizons
    from skyshade.core.geometry import GridGeometry, curvature_matters
    if not grass_rsun.grass_available():
        raise SystemExit("GRASS is not installed (Debian package grass-core)")
    dem = bench.BIG_TUJUNGA
    log(f"r.horizon + r.sun on {dem} (step {STEP}) ...")
    r = grass_rsun.run_rsun(dem, work, STEP)
    c = grass_rsun.compare(r)
    log(json.dumps(c, indent=1))
    # cell by cell: the cells whose beams differ by > 1 %, and as many random cells, against
    # the exact horizons of the grid-line surface
    ds = gdal.Open(dem)
    b = ds.GetRasterBand(1)
    z = b.ReadAsArray().astype(np.float64)
    z[z == b.GetNoDataValue()] = np.nan
    gt = ds.GetGeoTransform()
    g = GridGeometry.projected(z.shape[0], gt[1], -gt[5])
    a, s = r["beam_grass"], r["beam_skyshade"]
    ok = np.isfinite(a) & np.isfinite(s) & (a > 0)
    rel = np.where(ok, np.abs(s - a) / np.where(ok, a, 1.0), np.nan)
    rng = np.random.default_rng(24)
    far = np.flatnonzero(ok.ravel() & (rel.ravel() > 0.01))
    far = rng.choice(far, min(SAMPLES, far.size), replace=False) if far.size else far
    near = rng.choice(np.flatnonzero(ok.ravel()), SAMPLES, replace=False)
    curvature = curvature_matters(math.hypot(z.shape[0] * g.dy, z.shape[1] * gt[1]))
    phis = np.array(grass_horizons.azimuths(STEP))
    out = {}
    for key, cells in (("beyond_1pct", far), ("random", near)):
        rows, cols = np.unravel_index(cells, z.shape)
        t = ref.dense_horizons(z, g, rows, cols, phis=phis, curvature=curvature,
                               grid_lines_only=True)
        exact = np.arctan(np.maximum(np.nan_to_num(t, nan=0.0, neginf=0.0), 0.0))  # (cells, k)
        rh = np.maximum(r["horizons_grass"][:, rows, cols].T, 0.0)
        ss = r["horizons_skyshade"][:, rows, cols].T
        out[key] = dict(cells=int(cells.size),
                        grass_err=float(np.degrees(np.abs(rh - exact)).mean()),
                        skyshade_err=float(np.degrees(np.abs(ss - exact)).mean()),
                        grass_p99=float(np.percentile(np.degrees(np.abs(rh - exact)), 99)),
                        skyshade_p99=float(np.percentile(np.degrees(np.abs(ss - exact)), 99)))
    log(json.dumps(out, indent=1))
    return dict(c, convergence=convergence(ds), dem=os.path.basename(dem), rows=int(z.shape[0]), cols=int(z.shape[1]),
                step=STEP, day=grass_rsun.DAY, time_step=grass_rsun.TIME_STEP,
                version=r["version"], curvature=bool(curvature),
                seconds_rhorizon=r["times"]["rhorizon"], seconds_skyshade=r["times"]["skyshade"],
                cells_beyond=int(np.sum(rel[ok] > 0.01)), exact=out)


def convergence(ds):
    """Degrees from grid north to true north at the raster's centre (the meridian
    convergence r.horizon corrects its directions for)."""
    from osgeo import osr
    gt = ds.GetGeoTransform()
    x = gt[0] + gt[1] * ds.RasterXSize / 2
    y = gt[3] + gt[5] * ds.RasterYSize / 2
    crs = osr.SpatialReference(wkt=ds.GetProjection())
    geo = crs.CloneGeogCS()
    for s_ in (crs, geo):
        s_.SetAxisMappingStrategy(osr.OAMS_TRADITIONAL_GIS_ORDER)
    lon, lat, _ = osr.CoordinateTransformation(crs, geo).TransformPoint(x, y)
    x2, y2, _ = osr.CoordinateTransformation(geo, crs).TransformPoint(lon, lat + 0.01)
    return math.degrees(math.atan2(x2 - x, y2 - y))


def _pct(x, digits=2):
    return f"{100.0 * x:.{digits}f}&nbsp;%"


def render(m):
    e = m["exact"]
    lines = [
        START,
        "<table>",
        "  <tr><th>r.sun beam irradiation, day "
        f"{m['day']}, Big Tujunga ({m['cols']} &times; {m['rows']} cells)</th><th>value</th></tr>",
        f"  <tr><td>mean, r.horizon's maps (clamped at 0)</td><td>{m['mean_grass']:.1f} Wh/m&sup2;"
        "</td></tr>",
        f"  <tr><td>mean, SkyShade's <code>HORIZONS_GRASS</code></td><td>"
        f"{m['mean_skyshade']:.1f} Wh/m&sup2; ({m['mean_rel'] * 100:+.2f}&nbsp;%)</td></tr>",
        f"  <tr><td>cells within 1&nbsp;%</td><td>{_pct(m['within_1pct'], 1)} of "
        f"{m['cells']:,}</td></tr>",
        f"  <tr><td>per cell |&Delta;| / beam: mean, 99th percentile, max</td><td>"
        f"{_pct(m['cell_mean_rel'])}, {_pct(m['cell_p99_rel'])}, {_pct(m['cell_max_rel'], 1)}"
        "</td></tr>",
        f"  <tr><td>horizons, SkyShade &minus; r.horizon (clamped): mean, mean |&Delta;|, 99th "
        f"percentile |&Delta;|</td><td>{m['dh_mean']:+.2f}&deg;, {m['dh_abs_mean']:.2f}&deg;, "
        f"{m['dh_p99']:.2f}&deg;</td></tr>",
        f"  <tr><td>r.sun's own shadowing (no maps), mean against r.horizon's maps</td><td>"
        f"{m['own_mean_rel'] * 100:+.2f}&nbsp;%</td></tr>",
        f"  <tr><td>r.horizon's maps as written (no clamp): their share below 0, the mean "
        f"beam</td><td>{_pct(m['negative_share'], 1)}, {m['raw_mean_rel'] * 100:+.1f}&nbsp;%"
        "</td></tr>",
        f"  <tr><td>time: r.horizon (1 thread), SkyShade (every core, compile included if "
        f"cold)</td><td>{m['seconds_rhorizon']:.1f} s, {m['seconds_skyshade']:.1f} s</td></tr>",
        "</table>",
        f"<p>Cell by cell: the {m['cells_beyond']:,} cells whose beams differ by more than "
        "1&nbsp;% are where the two sets of horizons differ. Against the exact horizon of the "
        "grid-line surface (<code>tests/reference.py</code>, the same "
        f"{len(range(0, 360, m['step']))} directions"
        f"{', with the earth' + chr(39) + 's curvature' if m['curvature'] else ''}) at "
        f"{e['beyond_1pct']['cells']:,} of them, r.horizon's horizons are off by "
        f"{e['beyond_1pct']['grass_err']:.2f}&deg; on average (99th percentile "
        f"{e['beyond_1pct']['grass_p99']:.2f}&deg;), SkyShade's by "
        f"{e['beyond_1pct']['skyshade_err']:.2f}&deg; ({e['beyond_1pct']['skyshade_p99']:.2f}"
        f"&deg;); at {e['random']['cells']:,} random cells r.horizon's by "
        f"{e['random']['grass_err']:.2f}&deg; ({e['random']['grass_p99']:.2f}&deg;), "
        f"SkyShade's by {e['random']['skyshade_err']:.2f}&deg; "
        f"({e['random']['skyshade_p99']:.2f}&deg;). The differences are r.horizon's own "
        "approximations: it steps one cell along each ray (<code>distance=1</code>) and takes "
        "the height of the nearest cell, so it misses a crest between samples or takes a "
        "neighbour's height for it; SkyShade's sweep is exact on the grid-line surface. r.sun "
        "then keeps each height in 1/150 rad (0.38&deg;) steps and interpolates between the "
        "two maps beside the sun's azimuth, so a small difference in a horizon the sun grazes "
        "moves sunrise or sunset by one of its time steps. r.horizon's directions are true "
        f"directions, SkyShade's the grid's: {abs(m['convergence']):.2f}&deg; apart at the "
        "raster's centre (the meridian convergence), within the cells' scatter. GRASS "
        f"{m['version']}, step {m['step']}, r.sun <code>step={m['time_step']:g}</code>; "
        "written by <code>scripts/rsun_compare.py</code>.</p>",
        END]
    return "\n".join(lines)


def current(text):
    m = re.search(re.escape(START) + ".*?" + re.escape(END), text, re.S)
    return m.group(0) if m else None


def write_page(block, page=PAGE):
    text = open(page, encoding="utf-8").read()
    if current(text) is None:
        raise SystemExit(f"{page} has no {START} ... {END} markers")
    text = text.replace(current(text), block)
    with open(page, "w", encoding="utf-8") as f:
        f.write(text)


def main(argv):
    if "--check" in argv:
        with open(DATA) as f:
            m = json.load(f)
        ok = current(open(PAGE, encoding="utf-8").read()) == render(m)
        print("up to date" if ok else "help/horizon.html's r.sun block is not the json's")
        return 0 if ok else 1
    if "--render" not in argv:
        m = measure()
        with open(DATA, "w") as f:
            json.dump(m, f, indent=1, sort_keys=True)
            f.write("\n")
    with open(DATA) as f:
        m = json.load(f)
    write_page(render(m))
    print(f"wrote {DATA} and the block in {PAGE}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
