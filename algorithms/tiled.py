"""The tile loop that the raster algorithms share: read a window, call the core, write its core.

A :class:`TiledRasterAlgorithm` (skyshade:horizon, multihillshade, pointshade) supplies its
parameters, :meth:`~TiledRasterAlgorithm.read_settings` (every parameter checked by its one
rule) and :meth:`~TiledRasterAlgorithm.plan`: the tiles for its search radius and the core
call of one tile.  Everything else happens here, once: the outputs are created, each tile's
window (core + halo, :mod:`core.tiling`) is read from the DEM and handed to the core, the
tile's core is written, progress is reported, a cancel is answered between tiles and, through
the core's progress callbacks, within them; a cancelled or failed run deletes its outputs.
"""
import contextlib
from dataclasses import dataclass
from typing import Callable, List, Optional

from qgis.core import QgsProcessingException

from ..core.grass_horizons import open_folder
from . import common
from .i18n import tr
from .common import CREATION_OPTIONS, OutputRaster, SkyShadeAlgorithm, Stopwatch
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

    ``compute(tile, z, progress, out)``: the core call of one tile.  ``z`` is the tile's
    window (heights x Z_FACTOR, NaN = nodata); ``progress(k, n)`` may be passed to the core,
    which calls it ``steps`` times a tile and stops (InterruptedError) when it returns True;
    ``out`` is a :class:`TileWriter` at the tile's core window.  ``summary()``: an optional
    message once every tile is written; ``done``: what the closing message adds after the
    raster's size (", 48 sectors").
    """
    tiles: list
    outputs: List[RasterOutput]
    compute: Callable
    steps: int = 1
    summary: Optional[Callable[[], str]] = None
    done: str = ""


@dataclass
class TileWriter:
    """The run's open outputs, written at the current tile's core window."""
    rasters: dict
    tile: object = None

    def __contains__(self, name):
        return name in self.rasters

    def write(self, name, core, band=1):
        """Write ``core`` (the tile's core cells) into band ``band`` of output ``name``."""
        self.rasters[name].write(band, core, self.tile.wr0, self.tile.wc0)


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
    total = len(plan.tiles) * plan.steps
    done = [0]

    def progress(k, n):
        done[0] += 1
        feedback.setProgress(100.0 * done[0] / total)
        return feedback.isCanceled()

    out = TileWriter(rasters)
    with _discarded_on_failure(rasters):
        try:
            for i, t in enumerate(plan.tiles):
                out.tile = t
                plan.compute(t, src.read(t.r0, t.r1, t.c0, t.c1), progress, out)
                if done[0] < (i + 1) * plan.steps:  # the core reported fewer steps (or none)
                    done[0] = (i + 1) * plan.steps
                    feedback.setProgress(100.0 * done[0] / total)
                if feedback.isCanceled():
                    break
        except InterruptedError:  # the core saw the cancel within a tile
            pass
    for r in rasters.values():
        r.close()
    if feedback.isCanceled():
        raise common.cancelled(*rasters.values())


class TiledRasterAlgorithm(SkyShadeAlgorithm):
    """A raster algorithm run tile by tile; subclasses supply :meth:`plan`."""

    def plan(self, src, settings, feedback):
        """The :class:`TilePlan` of a run on ``src`` with the checked ``settings``."""
        raise NotImplementedError

    def process_dem(self, src, parameters, context, feedback):
        clock = Stopwatch()
        plan = self.plan(src, self.read_settings(parameters, context), feedback)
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
