"""skyshade:settingsreport: what each setting costs and buys on the user's own DEM."""
import base64
import html
import io
import math
import os
import tempfile
import time

import numpy as np
from qgis.core import (
    QgsProcessingOutputNumber,
    QgsProcessingOutputString,
    QgsProcessingParameterExtent,
    QgsProcessingParameterFileDestination,
    QgsProcessingParameterNumber,
)

from ..core.gdal_errors import raising
from ..core.geometry import DEFAULT_TOLERANCE
from ..core.run.run_time import run_tile_cells
from ..core.run.settings_eval import (HORIZON_SECTORS, P99_FACTOR, SCORED_CELLS, evaluate, pareto,
                                      recommend, representative_window, whole_raster_seconds)
from ..core.sky.sky_weights import TABLE1_COUNTS
from . import compat
from .base import SkyShadeAlgorithm
from .i18n import tr, tr_noop
from .kernels import Stopwatch
from .outputs import write_text_safely
from .plan_messages import cancelled, read_scene_statistics
from .qgis_parameters import INPUT, add_dem_parameters, fail

EXTENT = "EXTENT"
ERROR_TARGET = "ERROR_TARGET"
SAMPLE_SIZE = "SAMPLE_SIZE"
OUTPUT_HTML = "OUTPUT_HTML"
RECOMMENDED = "RECOMMENDED"
RECOMMENDED_METHOD = "RECOMMENDED_METHOD"
AUTO_RADIUS = "AUTO_RADIUS"
RECOMMENDED_SECONDS = "RECOMMENDED_SECONDS"


def chart_png(trials, target, estimates):
    """Time (each trial's predicted whole-raster seconds, ``estimates`` in the trials'
    order) against mean error, Pareto front marked; None without matplotlib."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except Exception:
        return None
    est = {id(t): e for t, e in zip(trials, estimates)}
    fig, ax = plt.subplots(figsize=(6.4, 4.2), dpi=100)
    for method, marker in (("horizon", "o"), ("multihillshade", "s")):
        ts = [t for t in trials if t.method == method]
        ax.plot([est[id(t)] for t in ts], [max(t.mean_error, 1e-6) for t in ts],
                marker=marker, label=method)
        for t in ts:
            ax.annotate(str(t.setting), (est[id(t)], max(t.mean_error, 1e-6)),
                        fontsize=7, xytext=(3, 3), textcoords="offset points")
    front = pareto(trials)
    ax.plot([est[id(t)] for t in front], [max(t.mean_error, 1e-6) for t in front],
            color="k", lw=0.8, ls="--", label="Pareto front")
    ax.axhline(target, color="r", lw=0.8, label=f"target {target:g}")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("predicted time for the whole raster (s)")
    ax.set_ylabel("mean |V - reference|")
    ax.legend(fontsize=8)
    ax.grid(True, which="both", lw=0.3)
    buf = io.BytesIO()
    fig.tight_layout()
    fig.savefig(buf, format="png")
    plt.close(fig)
    return base64.b64encode(buf.getvalue()).decode("ascii")


def estimates(trials, info, shape, geometry, scene, read_per_cell=0.0, run_fixed=0.0):
    """Each trial's predicted seconds on the whole raster of ``shape``: core/run/run_time.py's
    line through its two timings at each tile the run would plan (``scene``: the raster's
    core.run.planning.Scene), what the run does besides (reading the raster at
    ``read_per_cell`` seconds, its statistics, writing the GeoTIFF) and ``run_fixed``
    seconds once (:func:`run_fixed_seconds`)."""
    cells = shape[0] * shape[1]
    return [whole_raster_seconds(t, info, cells, run_tile_cells(t.method, t.setting, shape,
                                                                 geometry, scene),
                                 read_per_cell) + run_fixed
            for t in trials]


TINY = 8  # cells a side of the run that measures a run's fixed costs


def tiny_run_seconds(src, origin, method, setting, repeats=3):
    """Seconds of skyshade:``method`` at ``setting`` (sectors or sources) on a TINY x TINY
    window of the DEM at ``origin`` (row, column), through the algorithm itself: a run's
    fixed costs (opening the DEM, planning, creating the output, its style file).  The
    best of ``repeats``; None where the small run fails (all nodata there, say)."""
    from osgeo import gdal
    from qgis.core import QgsApplication, QgsProcessingContext, QgsProcessingFeedback
    r0, c0 = origin
    n_r, n_c = min(TINY, src.rows), min(TINY, src.cols)
    r0, c0 = max(0, min(r0, src.rows - n_r)), max(0, min(c0, src.cols - n_c))
    best_s = math.inf
    with tempfile.TemporaryDirectory() as folder:
        dem = os.path.join(folder, "dem.tif")
        with raising():
            gdal.Translate(dem, src.ds, srcWin=[c0, r0, n_c, n_r], bandList=[src.band_index])
        name = "SECTORS" if method == "horizon" else "SAMPLES"
        for i in range(repeats):
            alg = QgsApplication.processingRegistry().createAlgorithmById(f"skyshade:{method}")
            params = {INPUT: dem, "BAND": 1, name: setting,
                      "OUTPUT": os.path.join(folder, f"v{i}.tif")}
            t0 = time.perf_counter()
            try:
                _, ok = alg.run(params, QgsProcessingContext(), QgsProcessingFeedback())
            except Exception:
                ok = False
            if not ok:
                return None
            best_s = min(best_s, time.perf_counter() - t0)
    return best_s


def run_fixed_seconds(readings, best, info):
    """A run's fixed costs that the sample's timings do not hold: the smallest of the tiny
    runs' ``readings`` (:func:`tiny_run_seconds`, taken before and after the trials: a
    busy machine's slow spells last seconds), less what core/run/run_time.py's line already
    counts for the recommended setting on so few cells.  0 without a recommendation or a
    reading."""
    readings = [r for r in readings if r is not None]
    if best is None or not readings:
        return 0.0
    cells = min(TINY, info["context"][1] - info["context"][0]) * min(
        TINY, info["context"][3] - info["context"][2])
    return max(0.0, min(readings) - whole_raster_seconds(best, info, cells, [cells]))


def report_html(name, trials, info, best, target, predicted, png):
    """The report; ``predicted``: each trial's whole-raster seconds (:func:`estimates`)."""
    r0, c0, h, w = info["window"]
    est = {id(t): e for t, e in zip(trials, predicted)}
    rows = []
    front = {id(t) for t in pareto(trials)}
    for t in trials:
        mark = " <b>recommended</b>" if t is best else ""
        rows.append(
            f"<tr><td>{html.escape(t.label)}{mark}</td><td>{t.seconds:.3f}</td>"
            f"<td>{est[id(t)]:.2f}</td><td>{t.mean_error:.4f}</td>"
            f"<td>{t.p99_error:.4f}</td><td>{'yes' if t.meets(target) else 'no'}</td>"
            f"<td>{'yes' if id(t) in front else ''}</td></tr>")
    if best is None:
        advice = (tr("No tried setting meets a mean error of {target:g}; use the horizon "
                     "algorithm with 128 sectors or more, or relax the target.").format(
                      target=target))
    else:
        algorithm, parameter = ((tr("Diffuse sky shade (horizon)"), "SECTORS")
                                if best.method == "horizon" else
                                (tr("Diffuse sky shade (multi-hillshade)"), "SAMPLES"))
        advice = (tr("Use <b>{algorithm}</b> with <b>{parameter} = {best_setting}</b>: mean "
                     "error {best_mean_error:.4f}, 99th percentile {best_p99_error:.4f}; "
                     "predicted time for the whole raster on this machine "
                     "{best_seconds:.2f} s.").format(
                      algorithm=algorithm, parameter=parameter, best_setting=best.setting,
                      best_mean_error=best.mean_error, best_p99_error=best.p99_error,
                      best_seconds=est[id(best)]))
    img = f'<p><img src="data:image/png;base64,{png}" alt="time against error"></p>' if png else (
        "<p>(matplotlib is not available: chart omitted)</p>")
    if info.get("whole_raster"):
        radius_text = tr("the whole raster (the automatic radius, {radius:,.0f} m, reaches beyond "
                         "the raster's diagonal, {diagonal:,.0f} m)").format(
                          radius=info["radius"], diagonal=info["diagonal"])
    else:
        radius_text = tr("{radius:,.0f} m").format(radius=info["radius"])
    return f"""<!DOCTYPE html>
<html><head><meta charset="utf-8"><title>Sky shade settings report: {html.escape(name)}</title>
<style>body{{font-family:sans-serif;max-width:52em}} td,th{{padding:2px 8px;text-align:right}}
td:first-child{{text-align:left}} table{{border-collapse:collapse}} tr:nth-child(even){{background:#eee}}</style>
</head><body>
<h1>Sky shade settings report</h1>
<p>DEM: {html.escape(name)}. Sample: {h} x {w} cells at row {r0}, column {c0} (the window
whose relief is the upper quartile of all windows), with {info['context_cells']:,} cells of
context. Relief {info['relief']:.1f} m, steepest facet {info['steepest_deg']:.1f} deg.</p>
<p>Automatic search radius (the plugin's help/method.html section 5: terrain farther away
cannot change V by more than the tolerance): {radius_text}.</p>
<h2>Recommendation for a mean error of {target:g} (99th percentile at most {P99_FACTOR * target:g})</h2>
<p>{advice}</p>
{img}
<h2>Every setting tried</h2>
<p>Errors on {info['scored_cells']:,} cells of the sample (a fixed random subset) against
their exact V: each cell's own rays marched exactly over the grid-line surface the plugin models
(help/method.html section 3) at {info['reference_azimuths']} azimuths, with the same normals and
sky integral (section 2), so an error is the setting's whole error, the horizon technique's own
bias included ({info['reference_seconds']:.1f} s on the sample). Times on the sample with its
context ({info['context_cells']:,} cells) on this machine. The prediction for the whole raster
is a straight line, a fixed part and a part per cell, through each setting's time there and
on a centred window of {info.get('small_cells', 0):,} cells (a call's set-up does not grow
with its cells, so scaling by cell count alone over-predicts), taken at every tile the run
would read, plus reading the raster, its statistics, writing the output GeoTIFF and a run's
fixed costs (the recommended run itself on an 8 x 8 window of the DEM), each measured
here.</p>
<table><tr><th>setting</th><th>s (sample)</th><th>s (whole, predicted)</th><th>mean |error|</th>
<th>99th pct</th><th>meets target</th><th>Pareto</th></tr>
{''.join(rows)}
</table>
<p>How to read it: each point is one setting; lower is more accurate, left is faster. The
recommended setting is the fastest that meets the target. V is 1 on an open plain; half a
grey level of an 8-bit rendering is 0.002.</p>
</body></html>
"""


class SettingsReportAlgorithm(SkyShadeAlgorithm):
    def name(self):
        return "settingsreport"

    def displayName(self):  # noqa: N802
        return tr("Sky shade settings report")

    def shortDescription(self):  # noqa: N802
        return tr("Times both methods at several settings on a sample of your DEM and recommends one.")

    def tags(self):
        return self.search_tags(tr_noop(
            "benchmark,accuracy,sectors,samples,report,sky view factor"))

    def shortHelpString(self):  # noqa: N802
        return (
            tr("Model no more than the scene needs: runs the horizon algorithm (8 to 128 sectors) "
               "and the multi-hillshade algorithm (25 to 529 sources) on a representative "
               "sample window of the DEM, scores each against the exact V of a few hundred "
               "of its cells (an exact ray march per cell), and writes an HTML report "
               "with the time-against-error chart, the automatic search radius and the fastest "
               "setting that meets the error target.\n\n"
               "Error target: mean |V error| (V is 1 on an open plain; 0.002 = half a grey "
               "level); the 99th percentile may be at most 5 times it.\n"
               "Extent (optional): where to take the sample from.\n"
               "Sample size: cells on a side of the sample window (50..1000; bigger is more "
               "representative and slower).")
        )

    def initAlgorithm(self, config=None):  # noqa: N802
        add_dem_parameters(self)
        p = QgsProcessingParameterExtent(EXTENT, tr("Sample from this extent"), optional=True)
        p.setHelp(tr("Optional: the part of the DEM to take the sample window from (at least 8 x 8 "
                     "cells of it); empty = the whole DEM. Choose terrain typical of what you "
                     "will shade: the recommendation holds for terrain like the sample's."))
        self.addParameter(p)
        p = QgsProcessingParameterNumber(
            ERROR_TARGET, tr("Error target (mean |V error|)"), compat.NUMBER_DOUBLE, 0.002,
            minValue=1e-4, maxValue=0.1)
        p.setHelp(tr("The largest mean |V error| against the reference that a recommended "
                     "setting may have, 0.0001..0.1, default 0.002 (half a grey level of 8 bits; "
                     "V is 1 on an open plain); its 99th percentile may be at most 5 times it."))
        self.addParameter(p)
        p = QgsProcessingParameterNumber(
            SAMPLE_SIZE, tr("Sample size (cells on a side)"), compat.NUMBER_INTEGER, 200,
            minValue=50, maxValue=1000)
        p.setHelp(tr("Cells on a side of the sample window, 50..1000, default 200. Bigger is "
                     "more representative and slower: every setting runs on the whole window "
                     "(time grows with its area; 128 sectors and 529 sources take the "
                     "longest), the exact ray march that scores them on 500 of its cells only "
                     "with its side."))
        self.addParameter(compat.set_advanced(p))
        p = QgsProcessingParameterFileDestination(
            OUTPUT_HTML, tr("Settings report"), tr("HTML files (*.html)"))
        p.setHelp(tr("The HTML report: the time-against-error chart of every setting tried, "
                     "the automatic search radius and the recommended method and setting."))
        self.addParameter(p)
        self.addOutput(QgsProcessingOutputNumber(RECOMMENDED, tr("Recommended setting")))
        self.addOutput(QgsProcessingOutputString(RECOMMENDED_METHOD, tr("Recommended method")))
        self.addOutput(QgsProcessingOutputNumber(AUTO_RADIUS, tr("Automatic search radius (m)")))
        self.addOutput(QgsProcessingOutputNumber(
            RECOMMENDED_SECONDS, tr("Predicted seconds of the recommended setting on the "
                                    "whole raster")))

    def process_dem(self, src, parameters, context, feedback):
        clock = Stopwatch()
        target = self.parameterAsDouble(parameters, ERROR_TARGET, context)
        size = self.parameterAsInt(parameters, SAMPLE_SIZE, context)
        r0, r1, c0, c1 = 0, src.rows, 0, src.cols
        if parameters.get(EXTENT):
            ext = self.parameterAsExtent(parameters, EXTENT, context, src.crs)
            gt = src.geotransform
            c0 = max(0, int(math.floor((ext.xMinimum() - gt[0]) / gt[1])))
            c1 = min(src.cols, int(math.ceil((ext.xMaximum() - gt[0]) / gt[1])))
            r0 = max(0, int(math.floor((ext.yMaximum() - gt[3]) / gt[5])))
            r1 = min(src.rows, int(math.ceil((ext.yMinimum() - gt[3]) / gt[5])))
            if r1 - r0 < 8 or c1 - c0 < 8:
                raise fail(EXTENT, tr("the extent covers fewer than 8 x 8 cells of the DEM"),
                           tr("Draw a larger extent over the DEM, or leave it empty."))
        t0 = time.perf_counter()
        z = src.read(r0, r1, c0, c1)
        read_per_cell = (time.perf_counter() - t0) / max(1, z.size)
        if not np.isfinite(z).any():
            raise fail(INPUT, tr("no valid height in the chosen area"),
                       tr("Choose another extent or band."))
        feedback.pushInfo(tr("Timing {n_settings} settings on a sample of up to "
                             "{size} x {size} cells, scored against an exact ray march on up "
                             "to {SCORED_CELLS} of them.").format(
                              n_settings=len(HORIZON_SECTORS) + len(TABLE1_COUNTS), size=size,
                              SCORED_CELLS=SCORED_CELLS))
        # a run's fixed costs, once before the trials (the fewest sectors at the sample
        # window's centre) and once after them (the recommended setting)
        try:
            wr0, wc0, wh, ww = representative_window(z, size)
            tiny = [tiny_run_seconds(src, (r0 + wr0 + wh // 2, c0 + wc0 + ww // 2), "horizon",
                                     min(HORIZON_SECTORS))]
            trials, info = evaluate(z, src.geometry.rows(r0, r1), target, DEFAULT_TOLERANCE, size,
                                    progress=lambda f: (feedback.setProgress(100 * f),
                                                        feedback.isCanceled())[1])
        except InterruptedError:
            raise cancelled()
        except ValueError as exc:
            raise fail(INPUT, str(exc), tr("Choose an extent with more valid cells."))
        best = recommend(trials, target)
        for t in trials:
            feedback.pushInfo(tr("  {label:28s} {seconds:7.3f} s  mean {mean_error:.4f}  "
                                 "p99 {p99_error:.4f}").format(
                                  label=t.label, seconds=t.seconds, mean_error=t.mean_error,
                                  p99_error=t.p99_error))
        # the run's tiles, by the algorithms' own plan of the whole raster
        scene = read_scene_statistics(src, feedback)
        wr0, wc0, wh, ww = info["window"]
        centre = (r0 + wr0 + wh // 2, c0 + wc0 + ww // 2)
        if best is not None:
            tiny.append(tiny_run_seconds(src, centre, best.method, best.setting))
        fixed = run_fixed_seconds(tiny, best, info)
        predicted = estimates(trials, info, (src.rows, src.cols), src.geometry, scene,
                              read_per_cell, fixed)
        seconds = next((e for t, e in zip(trials, predicted) if t is best), None)
        png = chart_png(trials, target, predicted)
        out = self.parameterAsFileOutput(parameters, OUTPUT_HTML, context)
        write_text_safely(
            out, report_html(src.layer.name(), trials, info, best, target, predicted, png))
        feedback.pushInfo(tr("Recommended: {recommended}; "
                             "automatic radius {auto_radius:.0f} m. Done in {clock}.").format(
                              recommended=(tr("{label}, predicted {seconds:.2f} s on the whole "
                                              "raster").format(label=best.label, seconds=seconds)
                                           if best else tr("none meets the target")),
                              auto_radius=info['radius_used'], clock=clock))
        return {OUTPUT_HTML: out, RECOMMENDED: best.setting if best else None,
                RECOMMENDED_METHOD: best.method if best else "",
                AUTO_RADIUS: info["radius_used"], RECOMMENDED_SECONDS: seconds}
