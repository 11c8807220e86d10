"""Time against error of both methods on a sample of the user's DEM (no QGIS import).

"Model no more than a scene needs": each candidate setting is timed on a
sample window of the DEM and scored against the exact V of SCORED_CELLS
cells of that window (core/horizon/exact_horizons.py: each cell's own rays marched
exactly over the grid-line surface of method.html section 3, at
EXACT_AZIMUTHS azimuths, with the sweep's normals and sector term of
method §2).  The horizon technique's own limit at many sectors would not do:
it shares the sweep's bias (lines a cell apart, method §4.5), and on the
Delft lidar it passed 32 sectors for a 0.002 target that 32 sectors miss.
The recommendation is the fastest setting whose mean and 99th-percentile
errors on those cells meet the target.  Each setting is also timed on a window of
about a quarter of the sample, so that its time on the whole raster is a straight
line through the two sizes (core/run/run_time.py), not a scaling by cell count.
"""
import math
import time
from dataclasses import dataclass

import numpy as np

from ..horizon.exact_horizons import EXACT_AZIMUTHS, exact_radiance
from ..geometry import automatic_radius
from ..horizon.horizons import SECTOR_CENTRE, scene_statistics, sky_radiance
from ..hillshade.multihillshade import multihillshade_tile
from ..horizon.refine import sweep_needs
from .run_time import RunOverhead, fit_cost, small_window, write_seconds
from ..sky.sky_weights import TABLE1_COUNTS, sky_samples_for_count

# Cells of the sample window scored against the exact V (a fixed-seed random
# subset): the 99th percentile is then the 5th worst, and the exact march costs
# about as much as the slowest candidate on a 200 x 200 sample.
SCORED_CELLS = 500
SEED = 20261215
HORIZON_SECTORS = (8, 12, 16, 24, 32, 48, 64, 96, 128)
# the 99th percentile may reach this multiple of the mean-error target
P99_FACTOR = 5.0
# the recommended setting's two timings are taken this many times more (the smallest kept:
# on a busy 2-core machine one timing of a small call can be several times its quiet time)
RETIMES = 4


@dataclass
class Trial:
    method: str          # "horizon" or "multihillshade"
    setting: int         # sectors or sources
    seconds: float       # on the sample with its context
    mean_error: float
    p99_error: float
    small_seconds: float = None  # on the smaller window (info["small_cells"]), or None

    @property
    def label(self):
        unit = "sectors" if self.method == "horizon" else "sources"
        return f"{self.method} {self.setting} {unit}"

    def meets(self, target):
        return self.mean_error <= target and self.p99_error <= P99_FACTOR * target


def representative_window(z, size):
    """(r0, c0) of a size x size window whose relief is the upper quartile of all windows.

    Candidate windows on a half-overlapping grid; the upper quartile rather
    than the maximum so that one cliff does not set the settings for a whole
    region, and rather than the median so that rugged parts are served.
    """
    rows, cols = z.shape
    h, w = min(size, rows), min(size, cols)
    step_r, step_c = max(1, h // 2), max(1, w // 2)
    cands = []
    for r0 in range(0, max(1, rows - h + 1), step_r):
        for c0 in range(0, max(1, cols - w + 1), step_c):
            win = z[r0:r0 + h, c0:c0 + w]
            if np.isfinite(win).mean() < 0.5:
                continue
            cands.append((float(np.nanmax(win) - np.nanmin(win)), r0, c0))
    if not cands:
        raise ValueError("no sample window is at least half valid")
    cands.sort()
    _, r0, c0 = cands[min(len(cands) - 1, (3 * len(cands)) // 4)]
    return r0, c0, h, w


def scored_cells(mask, n=SCORED_CELLS, seed=SEED):
    """(rows, cols) of up to ``n`` cells where ``mask`` is True: a fixed-seed random
    subset (every such cell when there are fewer), in raster order."""
    idx = np.flatnonzero(mask)
    if idx.size > n:
        idx = np.sort(np.random.default_rng(seed).choice(idx, n, replace=False))
    return np.unravel_index(idx, mask.shape)


def _errors(V, ref, cells):
    d = np.abs(V[cells] - ref)
    return float(d.mean()), float(np.percentile(d, 99))


def context_window(z, geometry, window, radius, margin=None):
    """The sample window with its context: (zc, gc, context, inner).

    ``window`` = (r0, c0, h, w) from :func:`representative_window`.  Around it
    lie ``margin`` cells (by default the automatic ``radius`` in cells, at most
    half the window), so that horizons there see the terrain that matters;
    ``context`` = (R0, R1, C0, C1) in rows and columns of ``z``, ``gc`` its
    geometry, ``inner`` the window's slices in ``zc``.
    """
    r0, c0, h, w = window
    if margin is None:
        margin = int(min(max(z.shape), math.ceil(radius / geometry.min_cell))) if radius else 0
        margin = min(margin, max(h, w) // 2)
    R0, R1 = max(0, r0 - margin), min(z.shape[0], r0 + h + margin)
    C0, C1 = max(0, c0 - margin), min(z.shape[1], c0 + w + margin)
    inner = (slice(r0 - R0, r0 - R0 + h), slice(c0 - C0, c0 - C0 + w))
    return z[R0:R1, C0:C1], geometry.rows(R0, R1), (R0, R1, C0, C1), inner


def _timed(method, n, z, g):
    """(seconds, V) of one setting on heights ``z`` of geometry ``g``."""
    t0 = time.perf_counter()
    if method == "horizon":
        V, _ = sky_radiance(z, g, n, SECTOR_CENTRE)
    else:
        V = multihillshade_tile(z, g, sky_samples_for_count(n), True)
    return time.perf_counter() - t0, V


def _run_trials(zc, gc, scored, ref, settings, small, tick):
    """One timed Trial per (method, setting) of ``settings`` on (zc, gc), scored on cells
    ``scored`` against ``ref`` and timed again on ``small`` = (heights, geometry, methods)
    where the method is in ``methods``; ``tick()`` after each.  Returns (trials, the first
    V)."""
    trials, first = [], None
    zs, gs, methods = small
    for method, n in settings:
        dt, V = _timed(method, n, zc, gc)
        first = V if first is None else first
        ds = _timed(method, n, zs, gs)[0] if method in methods else None
        trials.append(Trial(method, n, dt, *_errors(V, ref, scored), small_seconds=ds))
        tick()
    return trials, first


def _retime(trial, zc, gc, small, repeats=RETIMES):
    """The trial's two timings ``repeats`` times more, each kept at the smallest reading:
    the recommended setting's prediction is the one the report stands by, and a busy
    machine slows a timing, never speeds it up."""
    zs, gs, methods = small
    for _ in range(repeats):
        trial.seconds = min(trial.seconds, _timed(trial.method, trial.setting, zc, gc)[0])
        if trial.small_seconds is not None:
            trial.small_seconds = min(trial.small_seconds,
                                      _timed(trial.method, trial.setting, zs, gs)[0])


def evaluate(z, geometry, target, tolerance=0.002, sample_size=200, *, margin=None,
             sources=TABLE1_COUNTS, sectors=HORIZON_SECTORS, progress=None,
             cells=SCORED_CELLS, azimuths=EXACT_AZIMUTHS):
    """Trials of both methods on a representative window of ``z`` (heights x Z_FACTOR, NaN nodata).

    Every candidate runs on the window with its context; its V is scored on
    ``cells`` valid cells of the window against their exact V at ``azimuths``
    azimuths (the same raster, radius and edges).  Returns (trials, info):
    ``info`` holds the window, the automatic radius, the scored cells (rows
    and columns of ``z``) and the reference's cost.  ``progress(fraction)``
    may return True to cancel.  The options after ``sample_size`` are
    keyword-only.
    """
    lo, hi, steep, scene_seconds = _timed_scene(z, geometry)
    radius = automatic_radius(hi - lo, steep, tolerance)
    r0, c0, h, w = representative_window(z, sample_size)
    zc, gc, (R0, R1, C0, C1), inner = context_window(z, geometry, (r0, c0, h, w), radius,
                                                     margin)
    mask = np.zeros(zc.shape, bool)
    mask[inner] = np.isfinite(zc[inner])
    scored = scored_cells(mask, cells)

    steps = 2 + len(sectors) + len(sources)
    done = [0]

    def tick():
        done[0] += 1
        if progress is not None and progress(done[0] / steps):
            raise InterruptedError("cancelled")

    _compile(zc, gc, sources)
    t0 = time.perf_counter()
    ref, _ = exact_radiance(zc, gc, *scored, azimuths)
    ref_seconds = time.perf_counter() - t0
    tick()
    small = _small_sample(zc, gc)
    settings = [("horizon", n) for n in sectors] + [("multihillshade", n) for n in sources]
    trials, V = _run_trials(zc, gc, scored, ref, settings, small, tick)
    best = recommend(trials, target)
    if best is not None:
        _retime(best, zc, gc, small)
    tick()
    # the farthest any horizon can reach: the raster's diagonal (core/run/planning.py's extent)
    diagonal = math.hypot(z.shape[1] * float(geometry.dx_rows.max()), z.shape[0] * geometry.dy)
    info = {"window": (r0, c0, h, w), "context": (R0, R1, C0, C1), "radius": radius,
            "diagonal": diagonal, "whole_raster": not 0 < radius < diagonal,
            "radius_used": min(radius, diagonal) if radius > 0 else diagonal,
            "relief": hi - lo, "steepest_deg": math.degrees(steep),
            "reference_seconds": ref_seconds, "cells": int(mask.sum()),
            "context_cells": int(zc.size), "scored_cells": int(scored[0].size),
            "small_cells": int(small[0].size), "scene_per_cell": scene_seconds / max(1, z.size),
            "write": write_seconds(zc if V is None else V),
            "scored": (scored[0] + R0, scored[1] + C0), "reference_azimuths": int(azimuths)}
    return trials, info


def _timed_scene(z, geometry):
    """(lowest, highest, steepest facet, seconds) of the run's statistics pass over ``z``,
    timed after its kernel is loaded (the faster of two)."""
    scene_statistics(z[:8, :8], geometry.rows(0, min(8, z.shape[0])))  # loads its kernel
    seconds = math.inf
    for _ in range(2):
        t0 = time.perf_counter()
        lo, hi, steep = scene_statistics(z, geometry)
        seconds = min(seconds, time.perf_counter() - t0)
    return lo, hi, steep, seconds


def _compile(zc, gc, sources):
    """Load (or compile) every kernel the trials and the reference call, outside the timings."""
    k = min(8, zc.shape[0])
    sky_radiance(zc[:k, :8], gc.rows(0, k), 4)
    exact_radiance(zc[:k, :8], gc.rows(0, k), [0], [0], 4)
    if sources:
        multihillshade_tile(zc[:k, :8], gc.rows(0, k), sky_samples_for_count(sources[0]), True)


def _small_sample(zc, gc):
    """(heights, geometry, methods) of the smaller timing window (core/run/run_time.py
    small_window) of the sample with its context.  The horizon is timed there only where
    the window needs the same sweep as the sample: its time says nothing of the sample's
    where one has walls and the other not (a wall tile's sweep, core/horizon/refine.py)."""
    rs, cs = small_window(zc.shape)
    zs, gs = zc[rs, cs], gc.rows(rs.start, rs.stop)
    methods = {"multihillshade"} | ({"horizon"} if sweep_needs(zs, gs) == sweep_needs(zc, gc)
                                    else set())
    return zs, gs, methods


def cost_fit(trial, info):
    """The trial's :class:`core.run.run_time.CostFit`: the line through its two timings."""
    return fit_cost(info.get("small_cells", 0), trial.small_seconds, info["context_cells"],
                    trial.seconds)


def run_overhead(info, read_per_cell=0.0):
    """The :class:`core.run.run_time.RunOverhead` the sample measured: the scene statistics'
    kernel and the GeoTIFF's writing per cell (and its fixed part), and reading the
    raster twice at ``read_per_cell`` seconds (the caller's reading; 0: left out)."""
    fixed, write = info.get("write", (0.0, 0.0))
    return RunOverhead(fixed, info.get("scene_per_cell", 0.0) + write + 2 * read_per_cell)


def whole_raster_seconds(trial, info, full_cells, tile_cells=None, read_per_cell=0.0):
    """A trial's predicted time on the whole raster of ``full_cells`` cells: its
    :func:`cost_fit` at each tile's read window (``tile_cells``, cells each; None: one
    tile of ``full_cells``, core/run_time.run_tile_cells gives the run's), plus the
    :func:`run_overhead` of so many cells."""
    tiles = [full_cells] if tile_cells is None else tile_cells
    return (cost_fit(trial, info).run_seconds(tiles)
            + run_overhead(info, read_per_cell).seconds(full_cells))


def recommend(trials, target):
    """The fastest trial meeting the target; None when none does.  A method's time grows
    with its setting (sectors, sources), so of each method only its smallest setting that
    meets the target competes: the noise of a busy machine's timings cannot recommend a
    dearer setting of the same method."""
    ok = [t for t in trials if t.meets(target)]
    firsts = [min((t for t in ok if t.method == m), key=lambda t: t.setting)
              for m in sorted({t.method for t in ok})]
    return min(firsts, key=lambda t: t.seconds) if firsts else None


def pareto(trials):
    """Trials not beaten on both time and mean error by another."""
    front = []
    for t in trials:
        if not any(o.seconds <= t.seconds and o.mean_error < t.mean_error or
                   o.seconds < t.seconds and o.mean_error <= t.mean_error for o in trials):
            front.append(t)
    return sorted(front, key=lambda t: t.seconds)
