"""Time against error of both methods on a sample of the user's DEM (no QGIS import).

"Model no more than a scene needs": each candidate setting is timed on a
sample window of the DEM and scored against a reference computed on the
same window with far more work than any candidate (the horizon technique at
REFERENCE_SECTORS sectors: the radiance averaged over that many rays; averaging
horizon *angles* over sub-rays instead would bias it, the formula being
nonlinear in the angle).  The recommendation
is the fastest setting whose mean and 99th-percentile errors meet the target.
"""
import math
import time
from dataclasses import dataclass

import numpy as np

from .geometry import automatic_radius
from .horizons import SECTOR_CENTRE, scene_statistics, sky_radiance
from .multihillshade import multihillshade_tile
from .sky_weights import TABLE1_COUNTS, sky_samples_for_count

REFERENCE_SECTORS = 1024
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


def _errors(V, ref, mask):
    d = np.abs(V - ref)[mask]
    return float(d.mean()), float(np.percentile(d, 99))


def evaluate(z, geometry, target, tolerance=0.002, sample_size=200, margin=None,
             sources=TABLE1_COUNTS, sectors=HORIZON_SECTORS, progress=None):
    """Trials of both methods on a representative window of ``z`` (heights x Z_FACTOR, NaN nodata).

    Returns (trials, info): ``info`` holds the window, the automatic radius and
    the reference's cost.  ``progress(fraction)`` may return True to cancel.
    """
    lo, hi, steep = scene_statistics(z, geometry)
    radius = automatic_radius(hi - lo, steep, tolerance)
    r0, c0, h, w = representative_window(z, sample_size)
    # context around the window, so horizons there see the terrain that matters
    if margin is None:
        margin = int(min(max(z.shape), math.ceil(radius / geometry.min_cell))) if radius else 0
        margin = min(margin, max(h, w) // 2)
    R0, R1 = max(0, r0 - margin), min(z.shape[0], r0 + h + margin)
    C0, C1 = max(0, c0 - margin), min(z.shape[1], c0 + w + margin)
    zc = z[R0:R1, C0:C1]
    gc = geometry.rows(R0, R1)
    inner = (slice(r0 - R0, r0 - R0 + h), slice(c0 - C0, c0 - C0 + w))
    mask = np.zeros(zc.shape, bool)
    mask[inner] = np.isfinite(zc[inner])

    steps = 1 + len(sectors) + len(sources)
    done = [0]

    def tick():
        done[0] += 1
        if progress is not None and progress(done[0] / steps):
            raise InterruptedError("cancelled")

    sky_radiance(zc[:8, :8], gc.rows(0, min(8, zc.shape[0])), 4)  # compile outside the timings
    t0 = time.perf_counter()
    ref, _ = sky_radiance(zc, gc, REFERENCE_SECTORS, SECTOR_CENTRE)
    ref_seconds = time.perf_counter() - t0
    tick()
    trials = []
    for n in sectors:
        t0 = time.perf_counter()
        V, _ = sky_radiance(zc, gc, n, SECTOR_CENTRE)
        dt = time.perf_counter() - t0
        trials.append(Trial("horizon", n, dt, *_errors(V, ref, mask)))
        tick()
    for n in sources:
        t0 = time.perf_counter()
        V = multihillshade_tile(zc, gc, sky_samples_for_count(n), True)
        dt = time.perf_counter() - t0
        trials.append(Trial("multihillshade", n, dt, *_errors(V, ref, mask)))
        tick()
    info = {"window": (r0, c0, h, w), "context": (R0, R1, C0, C1), "radius": radius,
            "relief": hi - lo, "steepest_deg": math.degrees(steep),
            "reference_seconds": ref_seconds, "cells": int(mask.sum()),
            "context_cells": int(zc.size)}
    return trials, info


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
