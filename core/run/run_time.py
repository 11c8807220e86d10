"""How long a whole run takes, from timings of the same setting on a sample at two sizes.

The settings report (core/run/settings_eval.py) times each setting on a sample of the DEM.
Scaling one timing by cell count alone over-predicted the whole-raster run 1.3 to 10 times
on the shipped DEMs on a busy 2-core machine (issue 26): every call of the core has costs
that do not grow with its cells (a sweep's set-up per direction, GDAL's per source, Numba's
parallel regions, which on a machine doing other work each wait for a descheduled
thread: 107 ns a cell and sector on a 400 x 400 sample against 59 on the 1197 x 643
raster with 2 threads, 42 against 52 with 1), and on a sample of a few hundred cells a
side they are a large part of the time; one timing there can also be several times the
next.  scripts/settings_report_check.py measures the prediction against the run.
So each setting is timed on the sample with its context and on a window of about a
quarter of it, and a straight line ``seconds = fixed + per_cell x cells`` is fitted
through the two (:func:`fit_cost`).  A run costs the line at each of its tiles' read
windows (:func:`run_tile_cells`: the tiles the algorithms plan, core/run/planning.py), plus
what a run does besides (:class:`RunOverhead`: reading the raster, its statistics, writing
the GeoTIFF, each measured on this machine, :func:`write_seconds`; the algorithm's own
fixed costs the QGIS report measures with a run on a few cells).
"""
import math
import os
import tempfile
import time
from dataclasses import dataclass

import numpy as np

from . import planning
from ..gdal_errors import raising
from ..geometry import DEFAULT_TOLERANCE
from .jobs import BYTES_PER_CELL, BYTES_PER_RING_CELL
from ..sky.sky_weights import sky_samples_for_count

#: the smaller timing window's share of the sample's cells (a side of about a half)
SMALL_SHARE = 0.25


@dataclass(frozen=True)
class CostFit:
    """``seconds = fixed + per_cell x cells`` of one setting on one machine."""
    fixed: float
    per_cell: float

    def seconds(self, cells):
        return self.fixed + self.per_cell * cells

    def run_seconds(self, tile_cells):
        """The line summed over a run's tiles (``tile_cells``: each tile's read window)."""
        return sum(self.seconds(c) for c in tile_cells)


@dataclass(frozen=True)
class RunOverhead:
    """What a run costs beyond its tiles' core calls, per cell of the raster and once:
    reading it twice (the scene's statistics, then the tiles), the statistics' kernel
    and writing the output GeoTIFF."""
    fixed: float = 0.0
    per_cell: float = 0.0

    def seconds(self, cells):
        return self.fixed + self.per_cell * cells


def fit_cost(small_cells, small_seconds, large_cells, large_seconds):
    """The :class:`CostFit` through (small_cells, small_seconds) and (large_cells,
    large_seconds).  Timings are noisy: the fixed part is kept within 0 and 0.9 x the
    smaller of the two times (a negative one, or one above the small run's time, is
    noise), and the per-cell part then runs through the large timing, which holds most
    of the work.  With one size only (equal cell counts, or no small timing) the time
    is taken as proportional to the cells."""
    if small_seconds is None or not large_cells > small_cells > 0:
        return CostFit(0.0, large_seconds / max(1, large_cells))
    per_cell = (large_seconds - small_seconds) / (large_cells - small_cells)
    fixed = small_seconds - per_cell * small_cells
    fixed = min(max(fixed, 0.0), 0.9 * min(small_seconds, large_seconds))
    return CostFit(fixed, (large_seconds - fixed) / large_cells)


def small_window(shape, share=SMALL_SHARE):
    """(row slice, column slice) of a centred window holding about ``share`` of a
    ``shape`` raster's cells (sides scaled by sqrt(share), at least 8 cells)."""
    f = math.sqrt(share)
    out = []
    for n in shape:
        m = min(n, max(8, int(round(n * f))))
        a = (n - m) // 2
        out.append(slice(a, a + m))
    return tuple(out)


def run_tile_cells(method, setting, shape, geometry, scene, tolerance=DEFAULT_TOLERANCE):
    """Cells of each tile's read window (core + halo) of skyshade:``method`` at
    ``setting`` (sectors or sources) at the defaults otherwise, on a raster of ``shape``
    and ``geometry`` whose statistics are ``scene`` (a :class:`core.run.planning.Scene`):
    the plan the algorithm makes (core/run/jobs.py's, the QGIS algorithms' rules)."""
    if method == "horizon":
        plan = planning.plan_horizon_run(shape, geometry, scene, 0.0, planning.DEFAULT_TILE,
                                         tolerance, BYTES_PER_CELL["horizon"])
    else:
        samples = sky_samples_for_count(setting)
        radius, lowest = planning.multihillshade_radius(
            scene.relief, planning.lowest_shadowed_inclination(samples, True, 0.0, 0.0), 0.0)
        plan = planning.plan_shadow_run(shape, geometry, scene, radius, planning.DEFAULT_TILE,
                                        BYTES_PER_CELL["multihillshade"]
                                        + BYTES_PER_RING_CELL * samples.n_rings,
                                        lowest is not None, automatic=True)
    return [t.read_shape[0] * t.read_shape[1] for t in plan.tiles]


def write_seconds(V, repeats=2):
    """(fixed seconds, seconds per cell) of writing an output as the algorithms do (a
    float32 GeoTIFF, DEFLATE, PREDICTOR=3, tiled, core/run/rasters.py) into a temporary
    file: the best of ``repeats`` writes of ``V`` and of an 8 x 8 raster."""
    def once(a):
        fd, path = tempfile.mkstemp(suffix=".tif", prefix="skyshade_timing_")
        os.close(fd)
        try:
            with raising() as gdal:
                t0 = time.perf_counter()
                ds = gdal.GetDriverByName("GTiff").Create(
                    path, a.shape[1], a.shape[0], 1, gdal.GDT_Float32,
                    ["COMPRESS=DEFLATE", "PREDICTOR=3", "TILED=YES"])
                band = ds.GetRasterBand(1)
                band.SetNoDataValue(-9999.0)
                band.WriteArray(a)
                ds.FlushCache()
                ds = band = None
                return time.perf_counter() - t0
        finally:
            os.remove(path)
    a = np.where(np.isfinite(V), V, -9999.0).astype(np.float32)
    tiny = min(once(a[:8, :8]) for _ in range(repeats))
    full = min(once(a) for _ in range(repeats))
    return tiny, max(0.0, full - tiny) / max(1, a.size)
