"""`make bench`: openness, ours against RVT's, and what openness and a sky-view-factor-only run
cost against the uniform V.

* RVT (PyPI rvt-py, in-process; installed as scripts/tradeoff_peers.py installs it, never
  touching NumPy) computes positive openness with ``rvt.vis.sky_view_factor(compute_opns=True)``
  and negative openness the way RVT's own ``rvt.default`` does, from the DEM times -1; ours comes
  from the sweep's horizons (core/sky/openness.py, method §2.1).  Same DEM, same radius in cells,
  same directions: RVT's azimuths are k 360 / n (k = 0..n-1), and ours are computed at exactly
  those (HorizonSweep.horizon_tan), and also at the plugin's sector centres (k + 1/2) 360 / n,
  which is what skyshade:horizon's POSITIVE_OPENNESS / NEGATIVE_OPENNESS write.  Scored on the
  cells at least one radius (+1) from the raster's edge, where both see the same terrain;
  the edge band is given apart.
* Cost: the core on a 1000 x 1000 fractal at 32 sectors, unlimited radius (the case of the
  core's ns-per-cell row): V (with the sky-view factor, as a default run), V plus positive
  openness, the sky-view factor alone (no radiance pass) and negative openness (a second
  sweep, of -z); interleaved repeats, best wall and best CPU time of each (the CPU time of
  all threads holds up under other processes' load).  And end to end through qgis_process
  on the same fractal: OUTPUT + SKY_VIEW against SKY_VIEW alone (the algorithm's own time).

Writes the table into help/benchmarks.md (after the rows bench.py writes) and into the
``openness:rvt`` block of help/horizon.html.  Run alone: ``python scripts/openness_vs_rvt.py``.
"""
import math
import os
import re
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "tests"))
import _pkg  # noqa: E402,F401
from bench_horizon import read  # noqa: E402
from skyshade.core.horizon.horizons import HorizonSweep, sky_radiance  # noqa: E402
from skyshade.core.sky.openness import (OpennessSums, inverted_sweep, negative_openness_tile)  # noqa: E402
from synthetic import spectral_fractal  # noqa: E402

ROOT = os.path.dirname(HERE)
DATA = os.path.join(ROOT, "data")
DEMS = [("Big Tujunga (SRTM 30 m)", os.path.join(DATA, "bigtujunga_srtm1_utm11n_30m.tif")),
        ("Delft (AHN3 DSM 1 m)", os.path.join(DATA, "delft_ahn3_dsm_1m.tif"))]
# (directions, radius in cells): RVT's defaults, and a wider search
SETTINGS = [(16, 10), (32, 30)]
# timed runs of each of ours and RVT's, after an untimed one (least_time)
REPEATS = 3
BENCH_MD = os.path.join(ROOT, "help", "benchmarks.md")
HORIZON_HTML = os.path.join(ROOT, "help", "horizon.html")
MD_BEGIN, MD_END = "<!-- openness:rvt (written by make bench) -->", "<!-- /openness:rvt -->"


def load_rvt(log=print):
    """rvt.vis, installed the way the trade-off bench installs it; None when unavailable."""
    try:
        import rvt.vis
        return rvt.vis
    except Exception:
        pass
    try:
        import tradeoff_peers
        tradeoff_peers.ensure_peers(log)
        import rvt.vis
        return rvt.vis
    except Exception as exc:  # not installed: skipped, never faked
        log(f"RVT skipped: rvt-py not importable ({exc})")
        return None


def rvt_openness(vis, z, cell, n_dir, r_px):
    """RVT's (positive, negative) openness in degrees and the seconds each took."""
    out, secs = [], []
    for sign in (1.0, -1.0):
        d, t = least_time(lambda: vis.sky_view_factor(
            (sign * z).astype(np.float32), cell, compute_svf=False, compute_opns=True,
            svf_n_dir=n_dir, svf_r_max=r_px, svf_noise=0))
        secs.append(t)
        out.append(d["opns"].astype(np.float64))
    return out, secs


def ours_at(z, g, phis, radius):
    """Our (positive, negative) openness at azimuths ``phis`` (radians) and the seconds."""
    out, secs = [], []
    for make in (lambda: HorizonSweep(z, g, radius=radius),
                 lambda: inverted_sweep(z, g, radius=radius)):
        def run():
            sweep = make()
            sums = OpennessSums(z.shape)
            for phi in phis:
                sums.add(sweep.horizon_tan(phi))
            return sums
        sums, t = least_time(run)
        secs.append(t)
        out.append(sums.degrees())
    return out, secs


def least_time(fn, repeats=REPEATS):
    """(fn's result, the least wall-clock seconds of ``repeats`` runs after one untimed run):
    a single run of a tenth of a second, the first in a process, times the loading of the
    kernels from Numba's cache and the other processes' load as much as the work."""
    out = fn()
    best = math.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return out, best


def plugin_openness(z, g, n_sectors, radius):
    """(positive, negative) as skyshade:horizon computes them (sector centres)."""
    sums = OpennessSums(z.shape)
    sky_radiance(z, g, n_sectors, radius=radius, horizon_sink=lambda i, H: sums.add(H),
                 radiance=False, sky_view=False)
    return sums.degrees(), negative_openness_tile(z, g, n_sectors, radius=radius)


def scores(a, b, r_px):
    """Pearson r, mean d = a - b and p99 |d| in the interior; mean |d| in the edge band."""
    both = np.isfinite(a) & np.isfinite(b)
    interior = np.zeros_like(both)
    k = r_px + 1
    interior[k:-k, k:-k] = True
    m = both & interior
    d = a[m] - b[m]
    edge = a[both & ~interior] - b[both & ~interior]
    return dict(r=float(np.corrcoef(a[m], b[m])[0, 1]), mean=float(d.mean()),
                p99=float(np.percentile(np.abs(d), 99)),
                edge=float(np.abs(edge).mean()) if edge.size else math.nan, cells=int(m.sum()))


def exact_openness(z, g, phis, radius, cells):
    """(positive, negative) openness of ``cells`` (rows, cols) from the exact ray march over
    the grid-line surface (core/horizon/exact_horizons.py: each ray on its own, method §3), the
    truth both are scored against."""
    from skyshade.core.horizon.exact_horizons import exact_horizons
    from skyshade.core.sky.openness import openness

    out = []
    for zz in (z, -z):
        H = exact_horizons(zz, g, cells[0], cells[1], phis, radius=radius)
        out.append(openness(H.T[:, :, None])[:, 0])
    return out


def rvt_steps_on_the_ray(z, cells, n_dir, r_px):
    """(positive, negative) openness of ``cells`` sampled at RVT's own distances (1 to r_px
    pixels in steps of 1/3) but on the ray itself, heights interpolated bilinearly: RVT
    without its rounding to whole-pixel offsets, to show what that rounding does."""
    rows, cols = (np.asarray(c, dtype=np.float64) for c in cells)
    steps = np.arange((r_px - 1) * 3 + 1) / 3.0 + 1.0
    out = []
    for zz in (z, -z):
        z0 = zz[cells]
        best = np.full((rows.size, n_dir), -np.inf)
        for k in range(n_dir):
            a = 2.0 * math.pi * k / n_dir
            for s in steps:     # RVT's direction k: rows - cos(a) s, columns - sin(a) s
                fr, fc = rows - math.cos(a) * s, cols - math.sin(a) * s
                r0 = np.clip(np.floor(fr).astype(int), 0, zz.shape[0] - 2)
                c0 = np.clip(np.floor(fc).astype(int), 0, zz.shape[1] - 2)
                u, v = fr - r0, fc - c0
                h = ((1 - u) * (1 - v) * zz[r0, c0] + (1 - u) * v * zz[r0, c0 + 1]
                     + u * (1 - v) * zz[r0 + 1, c0] + u * v * zz[r0 + 1, c0 + 1])
                best[:, k] = np.fmax(best[:, k], (h - z0) / s)
        out.append(90.0 - np.degrees(np.arctan(best)).mean(axis=1))
    return out


def sample_cells(shape, r_px, n=400, seed=0):
    rng = np.random.default_rng(seed)
    k = r_px + 1
    return (rng.integers(k, shape[0] - k, n), rng.integers(k, shape[1] - k, n))


def compare(vis, log=print):
    """One row per DEM, setting and quantity."""
    rows = []
    for name, path in DEMS:
        z, g = read(path)
        cell = float(g.dy)
        for n_dir, r_px in SETTINGS:
            radius = r_px * cell
            phis = 2.0 * math.pi * np.arange(n_dir) / n_dir
            (rp, rn), rt = rvt_openness(vis, z, cell, n_dir, r_px)
            (op, on), ot = ours_at(z, g, phis, radius)
            cp, cn = plugin_openness(z, g, n_dir, radius)
            cells = sample_cells(z.shape, r_px)
            ep, en = exact_openness(z, g, phis, radius, cells)
            # RVT's heights are divided by the cell size: so are these, to the same tangents
            sp, sn = rvt_steps_on_the_ray(z / cell, cells, n_dir, r_px)
            for q, ours, centre, theirs, exact, on_ray, t_o, t_r in (
                    ("positive", op, cp, rp, ep, sp, ot[0], rt[0]),
                    ("negative", on, cn, rn, en, sn, ot[1], rt[1])):
                s = scores(ours, theirs, r_px)
                sc = scores(centre, theirs, r_px)
                vs_exact = (float(np.nanmean(ours[cells] - exact)),
                            float(np.nanmean(theirs[cells] - exact)),
                            float(np.nanmean(on_ray - exact)))
                rows.append(dict(dem=name, shape=f"{z.shape[1]} x {z.shape[0]}", n_dir=n_dir,
                                 r_px=r_px, radius=radius, quantity=q, same=s, centres=sc,
                                 exact=vs_exact, ours_s=t_o, rvt_s=t_r))
                log(f"{name} {n_dir} dirs {r_px} px {q}: r {s['r']:.4f} mean d {s['mean']:+.3f}"
                    f" p99 {s['p99']:.2f} edge {s['edge']:.2f}; centres r {sc['r']:.4f} mean"
                    f" {sc['mean']:+.3f}; vs exact: ours {vs_exact[0]:+.3f} RVT "
                    f"{vs_exact[1]:+.3f} RVT's steps on the ray {vs_exact[2]:+.3f}; "
                    f"ours {t_o:.2f} s RVT {t_r:.2f} s")
    return rows


def _best(fns, repeats):
    """Best wall and best CPU seconds (all threads) of each of ``fns`` (a dict), run
    interleaved ``repeats`` times: under other processes' load the CPU time still counts
    only this work."""
    wall = {k: math.inf for k in fns}
    cpu = {k: math.inf for k in fns}
    for _ in range(repeats):
        for k, fn in fns.items():
            t0, c0 = time.perf_counter(), time.process_time()
            fn()
            wall[k] = min(wall[k], time.perf_counter() - t0)
            cpu[k] = min(cpu[k], time.process_time() - c0)
    return wall, cpu


def fractal_case(n=1000, cell=30.0):
    """The cost case: the core's n x n spectral fractal, in memory and as a GeoTIFF."""
    from osgeo import gdal, osr
    gdal.UseExceptions()  # a program: it sets GDAL's error mode itself

    from skyshade.core.geometry import GridGeometry

    z = spectral_fractal(n, n, seed=1)
    path = os.path.join(ROOT, "build", "bench", f"fractal_{n}.tif")
    if not os.path.exists(path):
        os.makedirs(os.path.dirname(path), exist_ok=True)
        ds = gdal.GetDriverByName("GTiff").Create(path, n, n, 1, gdal.GDT_Float32)
        ds.SetGeoTransform((500000.0, cell, 0.0, 4000000.0, 0.0, -cell))
        srs = osr.SpatialReference()
        srs.ImportFromEPSG(32611)
        ds.SetProjection(srs.ExportToWkt())
        ds.GetRasterBand(1).WriteArray(z.astype(np.float32))
        ds = None
    return z, GridGeometry.projected(n, cell, cell), path


def cost(sectors=32, repeats=5):
    """Core seconds (wall, CPU) of V, V + positive openness, the sky-view factor alone, the
    horizons alone (the floor of any run: what skipping the radiance pass can at most save)
    and negative openness on the 1000 x 1000 fractal, unlimited radius."""
    z, g, _ = fractal_case()
    sky_radiance(z[:64, :64], g.rows(0, 64), 4)  # compile / load the cache
    negative_openness_tile(z[:64, :64], g.rows(0, 64), 4)

    def v_and_positive():
        sums = OpennessSums(z.shape)
        sky_radiance(z, g, sectors, horizon_sink=lambda i, H: sums.add(H))
        return sums.degrees()

    return _best({"V": lambda: sky_radiance(z, g, sectors),
                  "V+PO": v_and_positive,
                  "SVF": lambda: sky_radiance(z, g, sectors, radiance=False),
                  "H": lambda: sky_radiance(z, g, sectors, radiance=False, sky_view=False),
                  "NO": lambda: negative_openness_tile(z, g, sectors)}, repeats)


def end_to_end(sectors=32, repeats=3):
    """skyshade:horizon's own time ("Done in") through qgis_process on the fractal GeoTIFF:
    OUTPUT + SKY_VIEW (what a sky-view factor cost before OUTPUT was optional) against
    SKY_VIEW alone; interleaved, best of each."""
    import bench

    _, _, path = fractal_case()
    sv = os.path.join(bench.BUILD, "openness_svf.tif")
    runs = {"V+SVF": dict(params={"SECTORS": sectors, "SKY_VIEW": sv}),
            "SVF": dict(params={"SECTORS": sectors}, output_name="SKY_VIEW")}
    best = {k: math.inf for k in runs}
    bench.qgis_process_time("skyshade:horizon", path, {"SECTORS": 4}, repeats=1)  # warm
    for _ in range(repeats):
        for k, kw in runs.items():
            r = bench.qgis_process_time("skyshade:horizon", path, repeats=1, warmup=0, **kw)
            best[k] = min(best[k], min(r["algorithm_s"] or [r["min"]]))
    return best


def cost_rows(t, e2e=None):
    """bench.py's (what, measured) rows from :func:`cost` and :func:`end_to_end`."""
    wall, cpu = t
    load = os.getloadavg()[0]
    rows = [
        ("openness cost, core, 1000 x 1000 fractal, 32 sectors, unlimited radius",
         f"V {wall['V']:.2f} s wall ({cpu['V']:.2f} s CPU); V + POSITIVE_OPENNESS "
         f"{wall['V+PO'] / wall['V']:.2f}x wall, {cpu['V+PO'] / cpu['V']:.2f}x CPU "
         f"(target < 1.3x); NEGATIVE_OPENNESS is a second sweep (of -z), on its own "
         f"{wall['NO'] / wall['V']:.2f}x wall, {cpu['NO'] / cpu['V']:.2f}x CPU of V, added to "
         f"the first (load average {load:.1f})"),
        ("sky-view factor alone (no radiance pass), core, same case",
         f"{wall['SVF']:.2f} s wall ({cpu['SVF']:.2f} s CPU) vs {wall['V']:.2f} s "
         f"({cpu['V']:.2f} s) with V: speed-up {wall['V'] / wall['SVF']:.2f}x wall, "
         f"{cpu['V'] / cpu['SVF']:.2f}x CPU; the horizons alone (no sum at all, the "
         f"floor) {wall['H']:.2f} s ({cpu['H']:.2f} s CPU), {cpu['V'] / cpu['H']:.2f}x CPU: "
         f"the radiance pass is {100 * (1 - cpu['H'] / cpu['V']):.0f} % of the time")]
    if e2e:
        rows.append(("sky-view factor alone (OUTPUT skipped), skyshade:horizon through "
                     "qgis_process, same case as a GeoTIFF, 32 sectors",
                     f"{e2e['SVF']:.2f} s vs {e2e['V+SVF']:.2f} s with OUTPUT too: speed-up "
                     f"{e2e['V+SVF'] / e2e['SVF']:.2f}x (the algorithm's own time, best of 3 "
                     f"interleaved; load average {load:.1f})"))
    return rows


def _fmt_row(r, sep):
    s, c = r["same"], r["centres"]
    cells = [r["dem"], r["shape"], f"{r['n_dir']}, {r['r_px']} ({r['radius']:g} m)", r["quantity"],
             f"{s['r']:.4f}", f"{s['mean']:+.2f}", f"{s['p99']:.2f}", f"{s['edge']:.2f}",
             f"{c['r']:.4f}", f"{c['mean']:+.2f}",
             f"{r['exact'][0]:+.2f} / {r['exact'][1]:+.2f} / {r['exact'][2]:+.2f}",
             f"{r['ours_s']:.2f} / {r['rvt_s']:.2f}"]
    return sep[0] + sep[1].join(cells) + sep[2]


HEADER = ["DEM", "cells", "directions, radius in cells", "openness",
          "r (RVT's azimuths)", "mean d, deg", "p99 of abs(d), deg", "edge band: mean abs(d)",
          "r (sector centres)", "mean d (centres)",
          "mean vs exact ray march: ours / RVT / RVT's steps on the ray",
          "seconds ours / RVT"]


def caption(load):
    return (f"Openness, ours minus RVT's (rvt-py {_rvt_version()}, "
            "``sky_view_factor(compute_opns=True, svf_noise=0)``; negative: the same on -DEM), "
            "in degrees, on the cells at least radius + 1 cells from the raster's edge; "
            "'edge band': the cells nearer the edge. Ours at RVT's azimuths k 360 / n, and at "
            "the plugin's sector centres (what skyshade:horizon writes). 'vs exact ray march': "
            "the mean of each minus the openness of an exact march of every ray over the "
            "grid-line surface (core/horizon/exact_horizons.py, 400 interior cells, RVT's azimuths and "
            "radius), the same truth for both; 'RVT's steps on the ray': RVT's sample "
            "distances (1/3-pixel steps) taken on the ray itself, heights interpolated, i.e. RVT "
            "without its rounding to whole-pixel offsets. 'seconds': the least of "
            f"{REPEATS} runs of each after an untimed one. Written by "
            f"`make bench` on {time.strftime('%Y-%m-%d %H:%M')} (load average {load:.1f}).")


def _rvt_version():
    try:
        from importlib.metadata import version
        return version("rvt-py")
    except Exception:
        return "?"


def markdown(rows, load):
    lines = [MD_BEGIN, "", "## Openness against RVT", "", caption(load).replace("``", "`"), "",
             "| " + " | ".join(HEADER) + " |", "|" + "---|" * len(HEADER)]
    lines += [_fmt_row(r, ("| ", " | ", " |")) for r in rows]
    return "\n".join(lines + ["", MD_END])


def _code(text):
    text = re.sub(r"``(.*?)``", r"<code>\1</code>", text)
    return re.sub(r"`(.*?)`", r"<code>\1</code>", text)


def html(rows, load, costs=()):
    head = "<tr>" + "".join(f"<th>{h}</th>" for h in HEADER) + "</tr>"
    body = "\n".join(_fmt_row(r, ("<tr><td>", "</td><td>", "</td></tr>")) for r in rows)
    cost = "".join(f"<li>{_code(name)}: {_code(value)}</li>\n" for name, value in costs)
    cost = f"<ul>\n{cost}</ul>\n" if cost else ""
    return (f"{MD_BEGIN}\n<table>\n<caption>{_code(caption(load))}</caption>\n{head}\n{body}"
            f"\n</table>\n{cost}{MD_END}")


def _replace_block(text, block):
    i, j = text.find(MD_BEGIN), text.find(MD_END)
    if i >= 0 and j > i:
        return text[:i] + block + text[j + len(MD_END):]
    return None


def update_pages(rows, load, costs=(), md=BENCH_MD, page=HORIZON_HTML):
    """The table into help/benchmarks.md (appended, or replacing its block) and, with the
    cost rows below it, into the block of help/horizon.html (which must hold the markers)."""
    text = open(md, encoding="utf-8").read() if os.path.exists(md) else ""
    new = _replace_block(text, markdown(rows, load))
    if new is None:
        new = text.rstrip("\n") + "\n\n" + markdown(rows, load) + "\n"
    with open(md, "w", encoding="utf-8") as f:
        f.write(new)
    text = open(page, encoding="utf-8").read()
    new = _replace_block(text, html(rows, load, costs))
    if new is None:
        raise RuntimeError(f"{page} has no {MD_BEGIN} ... {MD_END} block")
    with open(page, "w", encoding="utf-8") as f:
        f.write(new)
    print(f"wrote the openness table into {md} and {page}")


def update_rows(rows, md=BENCH_MD):
    """Put bench.py-style (what, measured) rows into help/benchmarks.md's table (a row of the
    same name replaced, else added at the table's end): for a run of this script alone."""
    lines = open(md, encoding="utf-8").read().split("\n")
    for name, value in rows:
        row = f"| {name} | {value} |"
        same = [i for i, line in enumerate(lines) if line.startswith(f"| {name} |")]
        if same:
            lines[same[0]] = row
        else:  # after the last row of the first table (bench.py's), not of the RVT table
            last = lines.index("| what | measured |")
            while last + 1 < len(lines) and lines[last + 1].startswith("|"):
                last += 1
            lines.insert(last + 1, row)
    with open(md, "w", encoding="utf-8") as f:
        f.write("\n".join(lines))


def main(rows_out=None):
    """Runs both parts; appends the cost rows to ``rows_out`` (bench.py's rows) when given.
    Returns the comparison rows, the load average at the start and the cost rows."""
    load = os.getloadavg()[0]
    t = cost()
    try:
        e2e = end_to_end()
    except Exception as exc:  # qgis_process missing or failing: the core rows still stand
        print(f"end to end skipped: {exc}")
        e2e = None
    crow = cost_rows(t, e2e)
    for name, value in crow:
        print(f"{name}  {value}")
    if rows_out is not None:
        rows_out.extend(crow)
    vis = load_rvt()
    rows = compare(vis) if vis is not None else []
    return rows, load, crow


if __name__ == "__main__":
    cost_out = []
    rows, load, costs = main(cost_out)
    update_rows(cost_out)
    if rows:
        update_pages(rows, load, costs)
