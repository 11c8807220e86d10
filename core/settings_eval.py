"""Time against error of both methods on a sample of the user's DEM (no QGIS import).

"Model no more than a scene needs": each candidate setting is timed on a
sample window of the DEM and scored against the exact V of SCORED_CELLS
cells of that window (core/exact_horizons.py: each cell's own rays marched
exactly over the grid-line surface of method.html section 3, at
EXACT_AZIMUTHS azimuths, with the sweep's normals and sector term of
method §2).  The horizon technique's own limit at many sectors would not do:
it shares the sweep's bias (lines a cell apart, method §4.5), and on the
Delft lidar it passed 32 sectors for a 0.002 target that 32 sectors miss.
The recommendation is the fastest setting whose mean and 99th-percentile
errors on those cells meet the target.
"""
import math
import time
from dataclasses import dataclass

import numpy as np

from .exact_horizons import EXACT_AZIMUTHS, exact_radiance
from .geometry import automatic_radius
from .horizons import SECTOR_CENTRE, scene_statistics, sky_radiance
from .multihillshade import multihillshade_tile
from .sky_weights import TABLE1_COUNTS, sky_samples_for_count

# Cells of the sample window scored against the exact V (a fixed-seed random
# subset): the 99th percentile is then the 5th worst, and the exact march costs
# about as much as the slowest candidate on a 200 x 200 sample.
SCORED_CELLS = 500
SEED = 20261215
HORIZON_SECTORS = (8, 12, 16, 24, 32, 48, 64, 96, 128)
# the 99th percentile may reach this multiple of the mean-error target
P99_FACTOR = 5.0


@dataclass
class Trial:
    method: str          # "horizon" or "multihillshade"
    setting: int         # sectors or sources
    seconds: float       # on the sample
    mean_error: float
    p99_error: float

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


def _run_trials(zc, gc, scored, ref, sectors, sources, tick):
    """One timed Trial per horizon sector count and per multi-hillshade source
    count on (zc, gc), scored on cells ``scored`` against ``ref``; ``tick()``
    after each."""
    trials = []
    for n in sectors:
        t0 = time.perf_counter()
        V, _ = sky_radiance(zc, gc, n, SECTOR_CENTRE)
        dt = time.perf_counter() - t0
        trials.append(Trial("horizon", n, dt, *_errors(V, ref, scored)))
        tick()
    for n in sources:
        t0 = time.perf_counter()
        V = multihillshade_tile(zc, gc, sky_samples_for_count(n), True)
        dt = time.perf_counter() - t0
        trials.append(Trial("multihillshade", n, dt, *_errors(V, ref, scored)))
        tick()
    return trials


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
    lo, hi, steep = scene_statistics(z, geometry)
    radius = automatic_radius(hi - lo, steep, tolerance)
    r0, c0, h, w = representative_window(z, sample_size)
    zc, gc, (R0, R1, C0, C1), inner = context_window(z, geometry, (r0, c0, h, w), radius,
                                                     margin)
    mask = np.zeros(zc.shape, bool)
    mask[inner] = np.isfinite(zc[inner])
    scored = scored_cells(mask, cells)

    steps = 1 + len(sectors) + len(sources)
    done = [0]

    def tick():
        done[0] += 1
        if progress is not None and progress(done[0] / steps):
            raise InterruptedError("cancelled")

    # compile outside the timings
    k = min(8, zc.shape[0])
    sky_radiance(zc[:k, :8], gc.rows(0, k), 4)
    exact_radiance(zc[:k, :8], gc.rows(0, k), [0], [0], 4)
    t0 = time.perf_counter()
    ref, _ = exact_radiance(zc, gc, *scored, azimuths)
    ref_seconds = time.perf_counter() - t0
    tick()
    trials = _run_trials(zc, gc, scored, ref, sectors, sources, tick)
    # the farthest any horizon can reach: the raster's diagonal (core/planning.py's extent)
    diagonal = math.hypot(z.shape[1] * float(geometry.dx_rows.max()), z.shape[0] * geometry.dy)
    info = {"window": (r0, c0, h, w), "context": (R0, R1, C0, C1), "radius": radius,
            "diagonal": diagonal, "whole_raster": not 0 < radius < diagonal,
            "radius_used": min(radius, diagonal) if radius > 0 else diagonal,
            "relief": hi - lo, "steepest_deg": math.degrees(steep),
            "reference_seconds": ref_seconds, "cells": int(mask.sum()),
            "context_cells": int(zc.size), "scored_cells": int(scored[0].size),
            "scored": (scored[0] + R0, scored[1] + C0), "reference_azimuths": int(azimuths)}
    return trials, info


def whole_raster_seconds(trial, info, full_cells):
    """A trial's time scaled to ``full_cells``: the trial ran on the sample with its context
    (``info["context_cells"]`` cells), and a sweep's time grows with the cells it covers."""
    return trial.seconds * full_cells / max(1, info["context_cells"])


def recommend(trials, target):
    """The fastest trial meeting the target; None when none does."""
    ok = [t for t in trials if t.meets(target)]
    return min(ok, key=lambda t: t.seconds) if ok else None


def pareto(trials):
    """Trials not beaten on both time and mean error by another."""
    front = []
    for t in trials:
        if not any(o.seconds <= t.seconds and o.mean_error < t.mean_error or
                   o.seconds < t.seconds and o.mean_error <= t.mean_error for o in trials):
            front.append(t)
    return sorted(front, key=lambda t: t.seconds)
