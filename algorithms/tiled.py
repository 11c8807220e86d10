"""The tile loop that the raster algorithms share: read a window, call the core, write its core.

A :class:`TiledRasterAlgorithm` (skyshade:horizon, multihillshade, pointshade) supplies its
parameters, :meth:`~TiledRasterAlgorithm.read_settings` (every parameter checked by its one
rule, and the checked settings of core/run/jobs.py) and :meth:`~TiledRasterAlgorithm.plan`: the
log lines of its run around :meth:`~TiledRasterAlgorithm.plan_job`, which plans the run with
core/run/jobs.py's rules (the Python API's, the command line's and Dask's).  Everything else
happens here, once: the outputs are created, each tile's window (core + halo,
:mod:`core.run.tiling`) is read from the DEM and handed to core/run/jobs.py's ``compute_tile``, the
tile's core cells are written, progress is reported, a cancel is answered between tiles and,
through the core's progress callbacks, within them; a cancelled or failed run deletes its
outputs.
"""
import contextlib
import math
from dataclasses import dataclass
from typing import Callable, List, Optional

from qgis.core import QgsProcessingException

from ..core.run import jobs
from ..core.horizon.grass_horizons import open_folder
from ..core.run.planning import InputProblem
from .base import SkyShadeAlgorithm
from .i18n import tr
from .kernels import Stopwatch
from .outputs import OutputRaster
from .plan_messages import (cancelled, planning_problem, read_scene_statistics,
                            tile_raise_message, whole_search_message)
from .qgis_parameters import CREATION_OPTIONS, OUTPUT, words
from .styling import finish_output


@dataclass
class RasterOutput:
    """A float32 output raster of a run: its destination parameter and band descriptions."""
    name: str
    title: str                  # the layer's name when QGIS loads it
    descriptions: List[str]     # one per band
    optional: bool = False      # created only when a path is given
    files: Optional[List[str]] = None   # a folder output: one single-band file per band


@dataclass
class TilePlan:
    """What a run does, tile by tile.

    ``job``: the core :class:`core.run.jobs.Job` (its tiles, steps and settings); ``pyramid``
    its far field's (or None); ``albedo``: ALBEDO_RASTER read on each tile's core window
    (``read(r0, r1, c0, c1)``) or None; ``timing``: a core.hillshade.multihillshade.Timing the core
    adds to; ``guard()``: a context manager around each tile's core call (GDAL's hillshade
    errors).  ``summary()``: an optional message once every tile is written; ``done``: what
    the closing message adds after the raster's size (", 48 sectors").
    """
    job: object
    outputs: List[RasterOutput]
    pyramid: object = None
    albedo: object = None
    timing: object = None
    guard: Callable = contextlib.nullcontext
    summary: Optional[Callable[[], str]] = None
    done: str = ""


def destination(name):
    """The QGIS destination parameter of a core output name ("v" is OUTPUT)."""
    return OUTPUT if name == "v" else name.upper()


def core_name(name):
    """The core output name (core/run/jobs.py's, the API's) of a destination parameter."""
    return "v" if name == OUTPUT else name.lower()


@dataclass
class TileWriter:
    """The run's open outputs, written at the current tile's core window."""
    rasters: dict
    tile: object = None

    def write(self, name, core, band=1):
        """Write ``core`` (the tile's core cells) into band ``band`` of output ``name``."""
        self.rasters[name].write(band, core, self.tile.wr0, self.tile.wc0)

    def write_band(self, name, band, core):
        """Write one band of core/run/jobs.py's output ``name`` (a sector's horizons, as it
        is swept)."""
        self.write(destination(name), core, band)

    def write_tile(self, computed):
        """Write core/run/jobs.py's ``compute_tile`` result, {name: [(band, core cells)]}."""
        for name, bands in computed.items():
            for band, core in bands:
                self.write(destination(name), core, band)


@contextlib.contextmanager
def gdal_hillshade_errors():
    """GDAL's hillshade raises RuntimeError; the user gets a QgsProcessingException."""
    try:
        yield
    except RuntimeError as exc:
        raise QgsProcessingException(tr("GDAL's hillshade failed: {exc}").format(exc=exc)) from exc


@contextlib.contextmanager
def _discarded_on_failure(rasters):
    """Deletes the outputs (nothing half-written is left) when the block raises."""
    try:
        yield
    except BaseException:
        for r in rasters.values():
            r.discard()
        raise


def _open_outputs(alg, src, plan, parameters, context):
    """{name: OutputRaster} of the requested outputs, and {name: path or None} for the result."""
    options = alg.parameterAsString(parameters, CREATION_OPTIONS, context)
    rasters, paths = {}, {}
    with _discarded_on_failure(rasters):
        for o in plan.outputs:
            if o.files is not None:
                folder = alg.parameterAsFileOutput(parameters, o.name, context)
                paths[o.name] = folder or None
                if folder:
                    rasters[o.name] = open_folder(
                        folder, o.files, lambda path, k, o=o: OutputRaster(
                            path, src, 1, options, context, [o.descriptions[k]]))
                continue
            path = alg.parameterAsOutputLayer(parameters, o.name, context)
            paths[o.name] = path or None
            if path or not o.optional:
                rasters[o.name] = OutputRaster(path, src, len(o.descriptions), options, context,
                                               o.descriptions)
    return rasters, paths


def run_tiles(src, plan, rasters, feedback):
    """Read, compute and write every tile of ``plan``; raises the cancel message if cancelled.

    The outputs are closed at the end; a failure deletes them before it propagates."""
    job = plan.job
    steps = job.steps
    total = len(job.plan.tiles) * steps
    done = [0]

    def progress(k, n):
        done[0] += 1
        feedback.setProgress(100.0 * done[0] / total)
        return feedback.isCanceled()

    out = TileWriter(rasters)
    with _discarded_on_failure(rasters):
        try:
            for i, t in enumerate(job.plan.tiles):
                out.tile = t
                z = src.read(t.r0, t.r1, t.c0, t.c1)
                rho = (plan.albedo.read(t.wr0, t.wr1, t.wc0, t.wc1)
                       if plan.albedo is not None else None)
                with plan.guard():
                    computed = jobs.compute_tile(job, t, z, plan.pyramid, progress,
                                                 albedo=rho, timing=plan.timing,
                                                 band_sink=out.write_band)
                out.write_tile(computed)
                del computed
                if done[0] < (i + 1) * steps:  # the core reported fewer steps (or none)
                    done[0] = (i + 1) * steps
                    feedback.setProgress(100.0 * done[0] / total)
                if feedback.isCanceled():
                    break
        except InterruptedError:  # the core saw the cancel within a tile
            pass
    for r in rasters.values():
        r.close()
    if feedback.isCanceled():
        raise cancelled(*rasters.values())


class TiledRasterAlgorithm(SkyShadeAlgorithm):
    """A raster algorithm run tile by tile; subclasses supply :meth:`plan`."""

    def plan(self, src, settings, scene, feedback):
        """The :class:`TilePlan` of a run on ``src`` with the checked ``settings`` (of
        :meth:`read_settings`) and the raster's ``scene`` (core.run.planning.Scene)."""
        raise NotImplementedError

    def plan_job(self, src, settings, scene, feedback):
        """(core Job, far-field pyramid or None) of this algorithm's run with the core
        ``settings`` (core/run/jobs.py plan_job, the rules of every face): the far field's
        levels, a raised TILE_SIZE and the tiles go to the log, then the pyramid is read
        (a cancel is answered between its bands)."""
        try:
            job = jobs.plan_job(self.name(), src, settings, scene=scene)
        except InputProblem as exc:
            if exc.values.get("far") is not None:
                feedback.pushInfo(exc.values["far"].describe())
            if exc.values.get("raised") is not None:
                feedback.pushInfo(tile_raise_message(exc.values["raised"]))
            raise (words(exc) if exc.code == "rule" else planning_problem(exc)) from None
        p = job.plan
        if p.far is not None:
            feedback.pushInfo(p.far.describe())
        if p.raised is not None:
            feedback.pushInfo(tile_raise_message(p.raised))
        if p.whole is not None:
            feedback.pushInfo(whole_search_message(p.whole))
        feedback.pushInfo(tr("{n_tiles} tile(s) of at most {biggest:,} cells (halo included); "
                             "earth curvature {curvature}.").format(
                              n_tiles=len(p.tiles), biggest=p.biggest,
                              curvature=tr("on") if p.curvature else tr("off")))
        if p.far is None:
            return job, None
        clock = Stopwatch()
        pyramid = jobs.make_pyramid(job, src.read, progress=lambda frac: feedback.isCanceled())
        feedback.pushInfo(tr("Far-field pyramid: {levels} level(s), {mib:,.1f} MiB, read in "
                             "{clock}.").format(levels=len(pyramid.levels),
                                                mib=pyramid.nbytes / 2 ** 20, clock=clock))
        if pyramid.held < len(pyramid.levels):
            feedback.pushInfo(tr("Its first level ({mib:,.1f} MiB whole) is not held: each "
                                 "tile makes its window of it from its own read.").format(
                                     mib=4 * math.prod(pyramid.level_shape(0)) / 2 ** 20))
        return job, pyramid

    def process_dem(self, src, parameters, context, feedback):
        clock = Stopwatch()
        settings = self.read_settings(parameters, context)
        plan = self.plan(src, settings, read_scene_statistics(src, feedback), feedback)
        rasters, paths = _open_outputs(self, src, plan, parameters, context)
        run_tiles(src, plan, rasters, feedback)
        if plan.summary is not None:
            feedback.pushInfo(plan.summary())
        for o in plan.outputs:
            if o.files is None:   # a folder's files are not loaded (GRASS reads them)
                finish_output(self, context, paths[o.name], o.name, o.title)
        feedback.pushInfo(tr("Done in {clock}: {cols} x {rows} cells{done}.").format(
            clock=clock, cols=src.cols, rows=src.rows, done=plan.done))
        return paths
