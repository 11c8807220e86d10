"""`make bench`: the paper's Figures 7 to 11, made by the plugin (qgis_process) on our DEMs.

Kennelly & Stewart show (Figure 7, a mountain range at 5x exaggeration; Figure 8, an urban lidar
model) four renderings: (a) diffuse illumination, (b) diffuse with the shadows of a point source
combined 4 : 1, (c) the point source's hillshade, (d) that hillshade with its shadows in the same
ratio; and (Figure 10) the multi-hillshade technique with 25 .. 529 sources beside the horizon
technique.  Here:

* Figure 7 on Big Tujunga (SRTM 30 m, whole raster), Z_FACTOR 5 as in the paper, the point
  source at azimuth 45, altitude 45 deg; (a) and (b) by ``skyshade:multihillshade`` with 121
  sources as the paper's Figure 7 (the GIS technique), (c) and (d) by ``skyshade:pointshade``;
* Figure 8 on Delft (AHN3 lidar DSM 1 m, whole raster), no exaggeration, the point source at
  azimuth 45, altitude 50 deg; (a) and (b) by ``skyshade:horizon`` (the paper made its urban
  renderings with the horizon technique), (c) and (d) by ``skyshade:pointshade``;
* Figure 9: the weights of the sources, the paper's equation 2 per ring inclination for each
  Table 1 spacing (core/sky/sky_weights.py, the weights ``skyshade:multihillshade`` uses), the
  zenith source's much larger weight left out of the plot as in the paper (given in its table);
* Figure 10 on Delft: ``skyshade:multihillshade`` with 25, 49, 81, 121, 225, 529 sources (cast
  shadows on) and ``skyshade:horizon`` at its defaults;
* Figure 11 on a 500 x 500 crop of Big Tujunga (the centred crop of ``make bench``; the paper's
  500 x 500 Houston lidar is not ours to ship): ``skyshade:multihillshade`` with 121 and 529
  sources beside ``skyshade:horizon`` at its defaults (the paper's comparison with Figure 8(a)),
  one stretch for the three (the horizon panel's).

Every rendering is scored at sampled cells against an independent reference on the same raster
(tests/reference.py): V from the dense horizons for (a) and Figure 10; V or cos(gamma) from the
reference's Horn normals, times 1 - 0.2 (1 - lit) with ``lit`` from the dense horizon along the
source's azimuth, for (b) to (d).  Writes help/images/fig7_*.png, fig8_*.png, fig10_*.png,
fig11_*.png (each rendering at full resolution, 8-bit grey with the 2-98 % stretch QGIS applies
on load, and one captioned sheet per figure), fig9_weights.png and help/paper_figures.csv;
:func:`markdown` gives the section of help/tradeoff.md.  ``--only fig9,fig11`` remakes some
figures and keeps the others' rows of the CSV.
"""
import argparse
import csv
import math
import os
import shutil
import sys
import time

import numpy as np
from osgeo import gdal

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(ROOT, "tests"))
import _pkg  # noqa: E402,F401
import bench  # noqa: E402
import qgisenv  # noqa: E402
import reference as ref  # noqa: E402
import tradeoff  # noqa: E402

gdal.UseExceptions()

IMAGES = os.path.join(ROOT, "help", "images")
WORK = os.path.join(ROOT, "build", "bench", "figures")
N_CELLS = 500
SEED = 20240607
WEIGHT = 0.2  # the paper's 4 : 1

FIG7 = dict(key="fig7", dem=bench.BIG_TUJUNGA, z=5.0, az=45.0, alt=45.0,
            title="Figure 7 on Big Tujunga (SRTM 30 m, 1197 x 643, Z_FACTOR 5 as the paper)")
FIG8 = dict(key="fig8", dem=tradeoff.DELFT, z=1.0, az=45.0, alt=50.0,
            title="Figure 8 on Delft (AHN3 lidar DSM 1 m, 265 x 230, no exaggeration)")
FIG10 = dict(key="fig10", dem=tradeoff.DELFT, z=1.0,
             title="Figure 10 on Delft: multi-hillshade with 25 .. 529 sources and the horizon "
                   "technique")
FIG9 = dict(key="fig9", title="Figure 9: the weights of the sources (equation 2), Table 1's "
                              "six spacings")
FIG11_SIZE = 500
FIG11 = dict(key="fig11", dem=None, z=1.0, ncol=3, panel_px=FIG11_SIZE, panel_files=False,
             title=f"Figure 11 on a {FIG11_SIZE} x {FIG11_SIZE} crop of Big Tujunga (SRTM 30 m): "
                   "121 and 529 sources, and the horizon technique")
RENDERED = (FIG7, FIG8, FIG10, FIG11)
ALL = ("fig7", "fig8", "fig9", "fig10", "fig11")
SHEETS = {"fig7": "fig7_bigtujunga.png", "fig8": "fig8_delft.png", "fig9": "fig9_weights.png",
          "fig10": "fig10_delft.png", "fig11": "fig11_bigtujunga500.png"}


def fig11_dem():
    """The centred 500 x 500 crop of Big Tujunga (bench.crop, the base case of make bench)."""
    return bench.crop(bench.BIG_TUJUNGA, FIG11_SIZE)


def _panels(fig):
    """(name, algorithm, parameters, caption, expected) of each rendering."""
    z = fig.get("z", 1.0)
    base = {"Z_FACTOR": z} if z != 1.0 else {}
    if fig["key"] in ("fig10", "fig11"):
        counts = tradeoff.MH_COUNTS if fig["key"] == "fig10" else (121, 529)
        out = [(f"{n:03d}", "skyshade:multihillshade", dict(base, SAMPLES=n),
                f"{n} sources", "V") for n in counts]
        out.append(("horizon", "skyshade:horizon", dict(base),
                    f"horizon technique (defaults, {tradeoff.DEFAULT_SECTORS} sectors)", "V"))
        return out
    shadow = dict(SHADOW_WEIGHT=WEIGHT, SHADOW_AZIMUTH=fig["az"], SHADOW_ALTITUDE=fig["alt"])
    sun = f"azimuth {fig['az']:g}, altitude {fig['alt']:g} deg"
    if fig["key"] == "fig7":
        diffuse = ("skyshade:multihillshade", dict(base, SAMPLES=121),
                   "diffuse illumination (multi-hillshade, 121 sources)")
    else:
        diffuse = ("skyshade:horizon", dict(base),
                   f"diffuse illumination (horizon, {tradeoff.DEFAULT_SECTORS} sectors)")
    point = dict(base, AZIMUTH=fig["az"], ALTITUDE=fig["alt"])
    return [
        ("a_diffuse", diffuse[0], diffuse[1], f"(a) {diffuse[2]}", "V"),
        ("b_diffuse_shadows", diffuse[0], dict(diffuse[1], **shadow),
         f"(b) diffuse + point shadows 4:1 ({sun})", "V_shadow"),
        ("c_point", "skyshade:pointshade", dict(point, SHADOW_DARKENING=0.0),
         f"(c) point illumination ({sun})", "COS"),
        ("d_point_shadows", "skyshade:pointshade", dict(point, SHADOW_DARKENING=WEIGHT),
         f"(d) point illumination with shadows 4:1", "COS_shadow"),
    ]


class FigureReference:
    """V, cos(gamma) and the point source's lit mask at sampled cells, from tests/reference.py."""

    def __init__(self, fig):
        z, g = tradeoff.load(fig["dem"])
        z = z * fig.get("z", 1.0)
        self.rows, self.cols = tradeoff.sample_cells(z, N_CELLS, margin=3, seed=SEED)
        kw = tradeoff.grid_lines_kw()
        phis = ref.sector_centres(tradeoff.N_AZ_REF)
        H = ref.dense_horizons(z, g, self.rows, self.cols, phis=phis, **kw)
        self.V, _ = ref.reference_radiance(z, g, self.rows, self.cols, H, phis)
        if "az" in fig:
            az, alt = math.radians(fig["az"]), math.radians(fig["alt"])
            Hs = ref.dense_horizons(z, g, self.rows, self.cols, phis=np.array([az]), **kw)[:, 0]
            self.lit = math.tan(alt) > Hs  # -inf (nothing ahead): lit
            p, q = ref.horn_gradient(z, ref.as_dx_rows(g, z.shape[0]), g.dy)
            p, q = p[self.rows, self.cols], q[self.rows, self.cols]
            cos_g = (math.sin(alt) - math.cos(alt) * (p * math.sin(az) + q * math.cos(az))) \
                / np.sqrt(1.0 + p * p + q * q)
            self.COS = np.maximum(cos_g, 0.0)
            factor = np.where(self.lit, 1.0, 1.0 - WEIGHT)
            self.V_shadow = self.V * factor
            self.COS_shadow = self.COS * factor

    def score(self, raster, expected):
        vals = raster[self.rows, self.cols]
        e = np.abs(vals - getattr(self, expected))
        e = e[np.isfinite(e)]
        return dict(mae=float(e.mean()), p99=float(np.percentile(e, 99)), max=float(e.max()),
                    cells=int(e.size))

    def shadow_disagreement(self, shaded, unshaded):
        """Sampled cells where the plugin's shadow (shaded < unshaded) differs from the
        reference's lit mask, among cells the source lights at all (unshaded > 0)."""
        a = shaded[self.rows, self.cols]
        b = unshaded[self.rows, self.cols]
        ok = np.isfinite(a) & np.isfinite(b) & (b > 1e-6)
        plugin_lit = a[ok] > b[ok] * (1.0 - 0.5 * WEIGHT)
        return int(np.sum(plugin_lit != self.lit[ok])), int(ok.sum())


def read_raster(path):
    return tradeoff.read_band(path)


def stretch(a, lo_hi=None):
    """(Byte array, (lo, hi)): the 2-98 % cumulative cut QGIS's loader uses, 0..255 linear;
    nodata (NaN) is 0 here and transparent in the PNG."""
    if lo_hi is None:
        lo_hi = tuple(float(v) for v in np.nanpercentile(a, [2, 98]))
    lo, hi = lo_hi
    hi = hi if hi > lo else lo + 1e-6
    b = np.clip((a - lo) / (hi - lo), 0, 1) * 255
    b = np.where(np.isfinite(a), b, 0).round().astype(np.uint8)
    return b, lo_hi


def write_png(path, byte, valid):
    """8-bit grey PNG, with an alpha band only when there are nodata cells."""
    nb = 1 if valid.all() else 2
    mem = gdal.GetDriverByName("MEM").Create("", byte.shape[1], byte.shape[0], nb, gdal.GDT_Byte)
    mem.GetRasterBand(1).WriteArray(byte)
    if nb == 2:
        mem.GetRasterBand(2).WriteArray(np.where(valid, 255, 0).astype(np.uint8))
    gdal.SetConfigOption("GDAL_PAM_ENABLED", "NO")
    try:
        gdal.GetDriverByName("PNG").CreateCopy(path, mem, options=["ZLEVEL=9"])
    finally:
        gdal.SetConfigOption("GDAL_PAM_ENABLED", None)


def run_plugin(alg, dem, params, out, env):
    args = ["run", alg, f"--INPUT={dem}", "--BAND=1", f"--OUTPUT={out}"]
    args += [f"--{k}={v}" for k, v in params.items()]
    t0 = time.perf_counter()
    proc = qgisenv.run_qgis_process(args, env)
    dt = time.perf_counter() - t0
    if proc.returncode != 0:
        raise RuntimeError(f"qgis_process {' '.join(args)} exited {proc.returncode}:\n"
                           f"{proc.stdout[-2000:]}\n{proc.stderr[-2000:]}")
    return dt


def sheet(fig, panels, path, series=None):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n = len(panels) + (1 if series else 0)
    ncol = fig.get("ncol") or (2 if n <= 4 else 4)
    nrow = int(math.ceil(n / ncol))
    h, w = panels[0]["byte"].shape
    dpi = 80
    panel_px = fig.get("panel_px") or min(2 * w, 620)  # small rasters at 2x, large ones shrunk
    fig_w = ncol * panel_px / dpi + 0.4
    fig_h = nrow * (panel_px * h / w / dpi + 0.75) + 0.6
    f, axes = plt.subplots(nrow, ncol, figsize=(fig_w, fig_h), squeeze=False)
    for ax in axes.ravel():
        ax.set_axis_off()
    for ax, p in zip(axes.ravel(), panels):
        img = np.ma.masked_where(~p["valid"], p["byte"])
        ax.imshow(img, cmap="gray", vmin=0, vmax=255,
                  interpolation="nearest" if panel_px >= w else "antialiased")
        extra = (f"; shadows differ at {p['shadow_diff']} of {p['shadow_n']} cells"
                 if p.get("shadow_n") else "")
        ax.set_title(f"{p['caption']}\nerror: mean {p['mae']:.4f}, p99 {p['p99']:.4f}{extra}",
                     fontsize=10)
    if series:
        ax = axes.ravel()[len(panels)]
        ax.set_axis_on()
        ns = [s[0] for s in series["mh"]]
        ax.plot(ns, [s[1] for s in series["mh"]], "o-", color="#2a9d3f", label="multi-hillshade mean")
        ax.plot(ns, [s[2] for s in series["mh"]], "^--", color="#2a9d3f", label="multi-hillshade p99")
        ax.axhline(series["horizon"][0], color="#1f5fbf", label="horizon mean")
        ax.axhline(series["horizon"][1], color="#1f5fbf", ls="--", label="horizon p99")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xticks(ns)
        ax.set_xticklabels([str(v) for v in ns])
        ax.set_xlabel("sources")
        ax.set_ylabel("|V - reference|")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
        ax.set_title("measured error against the dense reference", fontsize=10)
    f.suptitle(fig["title"], fontsize=12)
    f.tight_layout(rect=(0, 0, 1, 0.96))
    tradeoff.save_compact(f, path, dpi)
    plt.close(f)


CSV_KEYS = ["figure", "panel", "caption", "algorithm", "parameters", "expected", "seconds",
            "mae", "p99", "max", "cells", "shadow_diff", "shadow_n", "file", "sheet"]


def read_rows(path):
    """The rows of an earlier help/paper_figures.csv, numbers as numbers ([] if none)."""
    if not os.path.exists(path):
        return []
    rows = []
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            # numbers back as numbers; an empty number (no shadow count) is left out, as
            # the run left it; empty text (no parameters) stays ""
            for k in ("seconds", "mae", "p99", "max", "cells", "shadow_diff", "shadow_n"):
                if r.get(k) in ("", None):
                    r.pop(k, None)
                else:
                    r[k] = (float if k in ("seconds", "mae", "p99", "max") else int)(r[k])
            rows.append(r)
    return rows


def write_rows(rows, path):
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=CSV_KEYS, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})


def _render_figure(fig, env, made, images, log):
    """Render, score and write one figure of renderings; returns its rows."""
    R = FigureReference(fig)
    panels = []
    outputs = {}
    for name, alg, params, caption, expected in _panels(fig):
        key = (alg, fig["dem"], tuple(sorted(params.items())))
        if key in made:
            out, dt = made[key]
        else:
            out = os.path.join(WORK, f"{fig['key']}_{name}.tif")
            dt = run_plugin(alg, fig["dem"], params, out, env)
            made[key] = (out, dt)
        a = read_raster(out)
        outputs[name] = a
        s = R.score(a, expected)
        p = dict(figure=fig["key"], panel=name, caption=caption, algorithm=alg,
                 parameters=" ".join(f"{k}={v}" for k, v in params.items()),
                 expected=expected, seconds=dt, **s)
        panels.append(p)
        log(f"  {fig['key']} {name}: {alg} {p['parameters']} {dt:.1f} s, "
            f"mean {s['mae']:.4f} p99 {s['p99']:.4f}")
    for p in panels:
        if p["panel"] in ("b_diffuse_shadows", "d_point_shadows"):
            base = "a_diffuse" if p["panel"].startswith("b") else "c_point"
            p["shadow_diff"], p["shadow_n"] = R.shadow_disagreement(
                outputs[p["panel"]], outputs[base])
    cut = None
    if "horizon" in outputs:  # one stretch for a series: the horizon panel's
        cut = stretch(outputs["horizon"])[1]
    for p in panels:
        p["byte"], _ = stretch(outputs[p["panel"]], cut)
        p["valid"] = np.isfinite(outputs[p["panel"]])
        if fig.get("panel_files", True):
            p["file"] = f"{fig['key']}_{p['panel']}.png"
            write_png(os.path.join(images, p["file"]), p["byte"], p["valid"])
        else:  # the sheet shows every panel at full resolution: no copy of each
            p["file"] = SHEETS[fig["key"]]
    series = None
    if fig["key"] == "fig10":
        series = dict(mh=[(int(p["panel"]), p["mae"], p["p99"]) for p in panels
                          if p["panel"] != "horizon"],
                      horizon=next((p["mae"], p["p99"]) for p in panels
                                   if p["panel"] == "horizon"))
    sheet(fig, panels, os.path.join(images, SHEETS[fig["key"]]), series)
    for p in panels:
        p.pop("byte")
        p.pop("valid")
        p["sheet"] = SHEETS[fig["key"]]
    return panels


def weights_table():
    """Figure 9's numbers: per Table 1 count, (count, spacing deg, ring inclinations deg,
    ring weights, zenith weight, total weight), from core/sky/sky_weights.py."""
    from skyshade.core.sky.sky_weights import TABLE1_COUNTS, sky_samples_for_count
    out = []
    for n in TABLE1_COUNTS:
        s = sky_samples_for_count(n)
        out.append((n, math.degrees(s.spacing), np.degrees(s.ring_inclinations),
                    np.asarray(s.ring_weights), s.zenith_weight, s.total_weight()))
    return out


def figure9(path):
    """The paper's Figure 9: each source's weight against its inclination, one curve per
    spacing; the zenith source (a cap, far heavier) is not plotted, as in the paper."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    f, ax = plt.subplots(figsize=(7.2, 4.4))
    for n, e, th, w, _, _ in weights_table():
        ax.plot(th, w, "o-", ms=4, lw=1.2, label=f"{n} sources ({e:g} deg)")
    ax.set_yscale("log")
    ax.set_xlim(0, 90)
    ax.set_xticks(range(0, 91, 15))
    ax.set_xlabel("inclination of the source above the horizon (deg)")
    ax.set_ylabel("weight of one source (fraction of the sky)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, title="Table 1 count (spacing)", title_fontsize=8)
    ax.set_title("Equation 2: w = (a / 2 pi)(sin(theta + e/2) - sin(theta - e/2)), a = e",
                 fontsize=9.5)
    f.suptitle(FIG9["title"], fontsize=10.5)
    f.tight_layout(rect=(0, 0, 1, 0.95))
    tradeoff.save_compact(f, path, 90)
    plt.close(f)


def make_figures(images=IMAGES, env=None, log=print, only=None):
    """Render, score and write the figures (``only``: an iterable of keys such as "fig11";
    None = all); returns the rows of every rendering, the figures not remade read back from
    help/paper_figures.csv."""
    import glob
    keys = [k for k in ALL if only is None or k in only]
    os.makedirs(images, exist_ok=True)
    # from scratch: the remade figures' earlier renderings and sheets go first
    if only is None:
        shutil.rmtree(WORK, ignore_errors=True)
    for k in keys:
        for old in glob.glob(os.path.join(images, f"{k}_*.png")):
            os.remove(old)
    os.makedirs(WORK, exist_ok=True)
    csv_path = os.path.join(os.path.dirname(images), "paper_figures.csv")
    kept = [r for r in read_rows(csv_path) if r["figure"] not in keys]
    t_start = time.perf_counter()
    if "fig9" in keys:
        figure9(os.path.join(images, SHEETS["fig9"]))
        log(f"  fig9: {SHEETS['fig9']} (core/sky/sky_weights.py)")
    new = []
    made = {}  # (algorithm, DEM, parameters) -> output already made (Figure 10's horizon = 8a)
    for fig in RENDERED:
        if fig["key"] not in keys:
            continue
        env = env or bench.bench_env()
        if fig["key"] == "fig11":
            fig = dict(fig, dem=fig11_dem())
        new += _render_figure(fig, env, made, images, log)
    order = {k: i for i, k in enumerate(ALL)}
    rows = sorted(kept + new, key=lambda r: order[r["figure"]])  # stable: panels keep order
    write_rows(rows, csv_path)
    log(f"paper figures {', '.join(keys)} in {time.perf_counter() - t_start:.0f} s -> "
        f"help/images/fig*_*.png, help/paper_figures.csv")
    return rows


EXPECTED_TEXT = {
    "V": "V of the dense reference",
    "V_shadow": "reference V x (1 - 0.2 (1 - lit))",
    "COS": "cos(gamma) of the reference's Horn normals",
    "COS_shadow": "reference cos(gamma) x (1 - 0.2 (1 - lit))",
}


def markdown(rows):
    """The 'paper's figures' section of help/tradeoff.md (between the figures markers)."""
    lines = [tradeoff.FIG_BEGIN, "", "## The paper's figures, made by the plugin", "",
             "Each rendering below was made by `qgis_process run` of the named algorithm on the "
             "whole raster, and scored at 500 sampled cells against an independent reference on "
             "the same raster (tests/reference.py): the dense horizons' V for diffuse "
             "renderings, the reference's Horn normals for cos(gamma), and the dense horizon "
             "along the point source's azimuth for its cast shadows (combined 4 : 1, as the "
             "paper: shadowed cells 20 % darker). Images use the 2-98 % stretch QGIS applies "
             "when it loads an output; Figure 10's seven, and Figure 11's three, share their horizon "
             "panel's stretch.",
             "",
             "Differences from the paper: Big Tujunga (San Gabriel Mountains, much steeper) "
             "stands in for the Schell Creek range, at the paper's Z_FACTOR 5; Delft (265 x 230 "
             "at 1 m) for the 500 x 500 Houston model in Figures 8 and 10, and a 500 x 500 crop "
             "of Big Tujunga (30 m, no exaggeration) for it in Figure 11.", ""]
    figs = {"fig7": FIG7, "fig8": FIG8, "fig9": FIG9, "fig10": FIG10, "fig11": FIG11}
    for key in ALL:
        fig, sheet_name = figs[key], SHEETS[key]
        if key == "fig9":
            lines += [f"### {fig['title']}", "", f"![{fig['title']}](images/{sheet_name})", "",
                      FIG9_CAPTION, ""] + weights_md() + [""]
            continue
        if not any(r["figure"] == key for r in rows):
            continue
        lines += [f"### {fig['title']}", "", f"![{fig['title']}](images/{sheet_name})", "",
                  "| rendering | algorithm and parameters | scored against | mean abs. error "
                  "| p99 | shadow masks differing | image |", "|---|---|---|---|---|---|---|"]
        for r in rows:
            if r["figure"] != key:
                continue
            sh = f"{r['shadow_diff']} of {r['shadow_n']}" if r.get("shadow_n") else ""
            lines.append(f"| {r['caption']} | `{r['algorithm']}` {r['parameters']} | "
                         f"{EXPECTED_TEXT[r['expected']]} | {r['mae']:.4f} | {r['p99']:.4f} | "
                         f"{sh} | [{r['file']}](images/{r['file']}) |")
        lines.append("")
    lines.append(tradeoff.FIG_END)
    return lines


FIG9_CAPTION = ("The weight of one source at each ring's inclination (equation 2 with a = e, as "
                "a fraction of the sky's 2 pi), for each spacing of Table 1: w = (e / pi) cos(theta) "
                "sin(e / 2), largest near the horizon and falling as cos(theta) towards the "
                "zenith. The zenith source stands for the whole cap above 90 deg - e, several "
                "times a top-ring source's weight, and is left out of the plot as in the paper "
                "(its weight is in the table). The weights sum to 1 for every count; they are "
                "those of core/sky/sky_weights.py, which skyshade:multihillshade uses.")


def _weights_rows():
    for n, e, th, w, wz, tot in weights_table():
        yield (str(n), f"{e:g}", f"{len(th)} x {4 * (len(th) + 1)}",
               f"{th[0]:g} .. {th[-1]:g}", f"{w[0]:.5f} .. {w[-1]:.5f}", f"{wz:.5f}",
               f"{tot:.12f}")


WEIGHTS_HEAD = ("sources", "spacing e (deg)", "rings x azimuths", "ring inclinations (deg)",
                "one source's weight, lowest .. highest ring", "zenith source's weight",
                "sum of all weights")


def weights_md():
    return ["| " + " | ".join(WEIGHTS_HEAD) + " |", "|" + "---|" * len(WEIGHTS_HEAD)] + [
        "| " + " | ".join(r) + " |" for r in _weights_rows()]


def weights_html():
    out = ['<table class="tradeoff">', "<tr>" + "".join(f"<th>{h}</th>" for h in WEIGHTS_HEAD)
           + "</tr>"]
    out += ["<tr>" + "".join(f"<td>{c}</td>" for c in r) + "</tr>" for r in _weights_rows()]
    out.append("</table>")
    return "\n".join(out)


def _rows_html(rows, keep):
    body = [r for r in rows if keep(r)]
    out = ['<table class="tradeoff">', "<tr><th>rendering</th><th>algorithm and parameters</th>"
           "<th>scored against</th><th>mean abs. error</th><th>p99</th>"
           "<th>shadow masks differing</th></tr>"]
    for r in body:
        sh = f"{r['shadow_diff']} of {r['shadow_n']}" if r.get("shadow_n") else ""
        out.append(f"<tr><td>{r['caption']}</td><td><code>{r['algorithm']}</code> "
                   f"{r['parameters']}</td><td>{EXPECTED_TEXT[r['expected']]}</td>"
                   f"<td>{r['mae']:.4f}</td><td>{r['p99']:.4f}</td><td>{sh}</td></tr>")
    out.append("</table>")
    return "\n".join(out)


def _sheet_html(fig, sheet_name):
    if fig["key"] == "fig9":
        return (f'<figure>\n  <img src="images/{sheet_name}" alt="{fig["title"]}" '
                f'style="max-width:100%">\n  <figcaption>{FIG9_CAPTION}</figcaption>\n'
                "</figure>")
    return (f'<figure>\n  <img src="images/{sheet_name}" alt="{fig["title"]}" '
            f'style="max-width:100%">\n  <figcaption>{fig["title"]}: made by the plugin '
            "(<code>qgis_process</code>) in <code>make bench</code>, each rendering's error "
            "measured at 500 sampled cells against an independent reference on the same "
            'raster (<a href="tradeoff.md">tradeoff.md</a>).</figcaption>\n</figure>')


def update_help_html(rows, help_dir=os.path.join(ROOT, "help")):
    """The figures block inside each help page's tradeoff marker."""
    pages = {
        "horizon.html": [(FIG8, "fig8_delft.png", lambda r: r["figure"] == "fig8"),
                         (FIG10, "fig10_delft.png", lambda r: r["figure"] == "fig10")],
        "multihillshade.html": [(FIG9, SHEETS["fig9"], None),
                                (FIG10, "fig10_delft.png", lambda r: r["figure"] == "fig10"),
                                (FIG11, SHEETS["fig11"], lambda r: r["figure"] == "fig11"),
                                (FIG7, "fig7_bigtujunga.png", lambda r: r["figure"] == "fig7")],
        "pointshade.html": [(FIG7, "fig7_bigtujunga.png", lambda r: r["figure"] == "fig7"),
                            (FIG8, "fig8_delft.png", lambda r: r["figure"] == "fig8")],
    }
    done = []
    for page, parts in pages.items():
        html = "\n".join(_sheet_html(fig, sheet_name) + "\n"
                         + (weights_html() if keep is None else _rows_html(rows, keep))
                         for fig, sheet_name, keep in parts
                         if keep is None or any(keep(r) for r in rows))
        if tradeoff.set_html_block(os.path.join(help_dir, page), "figures", html):
            done.append(page)
    return done


def update_markdown(rows, md=os.path.join(ROOT, "help", "tradeoff.md")):
    """Put (or replace) the figures section in help/tradeoff.md."""
    section = "\n".join(markdown(rows))
    text = open(md).read() if os.path.exists(md) else ""
    i, j = text.find(tradeoff.FIG_BEGIN), text.find(tradeoff.FIG_END)
    if i >= 0 and j > i:
        text = text[:i] + section + text[j + len(tradeoff.FIG_END):]
    else:
        text = text.rstrip("\n") + ("\n\n" if text else "") + section + "\n"
    with open(md, "w") as f:
        f.write(text)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", help=f"comma-separated figures to remake ({', '.join(ALL)}); "
                                       "the others' rows are kept from help/paper_figures.csv")
    args = parser.parse_args(argv)
    rows = make_figures(only=args.only.split(",") if args.only else None)
    update_markdown(rows)
    update_help_html(rows)
    return 0


if __name__ == "__main__":
    sys.exit(main())
