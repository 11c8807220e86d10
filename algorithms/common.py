"""Shared parameters, raster I/O and run-time glue for the SkyShade algorithms.

The parameter names are the ones QGIS's own terrain algorithms use (INPUT,
BAND, Z_FACTOR, CREATION_OPTIONS, OUTPUT) and are defined here once.
"""
import contextlib
import math
import os
import secrets
import sys
import time

import numpy as np
from osgeo import gdal
from qgis.core import (
    QgsProcessingAlgorithm,
    QgsProcessingException,
    QgsProcessingParameterBand,
    QgsProcessingParameterBoolean,
    QgsProcessingParameterEnum,
    QgsProcessingParameterFileDestination,
    QgsProcessingParameterFolderDestination,
    QgsProcessingParameterNumber,
    QgsProcessingParameterRasterDestination,
    QgsProcessingParameterRasterLayer,
    QgsProcessingParameterString,
    QgsRasterFileWriter,
)
from qgis.PyQt.QtCore import QUrl

from ..core import numba_runtime as _numba
from ..core import parameters as parameters_
from ..core import planning
from ..core.errors import NumbaUnavailableError
from ..core.geometry import GridGeometry
# The planning rules' constants (TILE_SIZE's raise, memory per tile, the far field's tiles,
# Z_FACTOR and heights), defined once in core/planning.py for the QGIS algorithms and the
# Python API alike; which rasters take the far field: core.far_field.MIN_CELLS
# (SKYSHADE_FAR_FIELD_MIN_CELLS overrides it).
from ..core.planning import (  # noqa: F401
    DEFAULT_TILE, FAR_TILE_BYTES, MAX_HEIGHT, MAX_TILES, MAX_Z_FACTOR, MEMORY_LIMIT, MIN_TILE)
# outputs checked and written with the same code on every face (core/outputs.py)
from ..core.outputs import (  # noqa: F401
    TEMP_MARK, UNFINISHED, can_create_in, creation_problem, gdal_errors_quiet, gdal_file_list,
    input_collision, output_collision, remove_stale_temporaries, suppress_flush, temporary_files,
    temporary_path, temporary_prefix, written_paths)
from . import compat
from .i18n import CONTEXT, tr, tr_noop

INPUT = "INPUT"
BAND = "BAND"
Z_FACTOR = "Z_FACTOR"
CREATION_OPTIONS = "CREATION_OPTIONS"
OUTPUT = "OUTPUT"
RADIUS = "RADIUS"
TILE_SIZE = "TILE_SIZE"
SHADOW_WEIGHT = "SHADOW_WEIGHT"
SHADOW_AZIMUTH = "SHADOW_AZIMUTH"
SHADOW_ALTITUDE = "SHADOW_ALTITUDE"
SKY = "SKY"

#: nodata of every output (core/rasters.py's, the command line's and the API's too): no output
#: value can take it (V, sky-view factor and shading lie in [0, 1], horizons in [-90, 90]
#: degrees), whatever the input's nodata was
from ..core.rasters import OUTPUT_NODATA  # noqa: E402
from ..core.gdal_errors import raising  # noqa: E402  (GDAL's exceptions on around its calls)


def definition(spec, metadata=None):
    """The QGIS definition of a :class:`core.parameters.Parameter`: its kind, name, default
    and range from the table, its label and help through tr(); ``metadata``: a widget."""
    label = tr(spec.label)
    kind = spec.kind
    if kind == parameters_.RASTER:
        p = QgsProcessingParameterRasterLayer(spec.name, label, optional=spec.optional)
    elif kind == parameters_.BAND:
        p = QgsProcessingParameterBand(spec.name, label, spec.default, parameters_.INPUT.name,
                                       optional=spec.optional)
    elif kind in (parameters_.NUMBER, parameters_.INTEGER):
        number = compat.NUMBER_DOUBLE if kind == parameters_.NUMBER else compat.NUMBER_INTEGER
        bounds = {k: v for k, v in (("minValue", spec.minimum), ("maxValue", spec.maximum))
                  if v is not None}
        p = QgsProcessingParameterNumber(spec.name, label, number, spec.default, **bounds)
    elif kind == parameters_.ENUM:
        p = QgsProcessingParameterEnum(spec.name, label, [tr(v) for v in spec.options],
                                       defaultValue=spec.default)
    elif kind == parameters_.BOOLEAN:
        p = QgsProcessingParameterBoolean(spec.name, label, defaultValue=spec.default)
    elif kind == parameters_.STRING:
        p = QgsProcessingParameterString(spec.name, label, defaultValue=spec.default,
                                         optional=spec.optional)
    elif kind == parameters_.FOLDER_OUT:
        p = QgsProcessingParameterFolderDestination(spec.name, label, optional=spec.optional,
                                                    createByDefault=spec.create)
    else:
        p = QgsProcessingParameterRasterDestination(spec.name, label, optional=spec.optional,
                                                    createByDefault=spec.create)
    if metadata is not None:
        p.setMetadata(metadata)
    p.setHelp(spec.help_text(tr))
    return compat.set_advanced(p) if spec.advanced else p


def add_parameters(alg, specs, metadata=None):
    """Add the definitions of ``specs`` (core.parameters' table), in order; ``metadata``:
    {name: widget metadata}.  CREATION_OPTIONS gets its widget here."""
    metadata = dict(metadata or {})
    metadata.setdefault(CREATION_OPTIONS, compat.creation_options_widget())
    for spec in specs:
        alg.addParameter(definition(spec, metadata.get(spec.name)))


def add_dem_parameters(alg):
    """INPUT, BAND and Z_FACTOR (skyshade:settingsreport's first parameters)."""
    add_parameters(alg, parameters_.DEM_PARAMETERS)


def words(exc):
    """The QgsProcessingException of a core.parameters rule's InputProblem, worded through
    tr() from its templates (its English text where it has none)."""
    if exc.code != "rule":
        return QgsProcessingException(str(exc))
    v = exc.values
    return fail(exc.param, tr(v["problem"]).format(**v), tr(v["fix"]).format(**v))


def read(alg, parameters, context, algorithm, name, given=None):
    """Parameter ``name`` of ``algorithm`` read by its kind and checked by its one rule
    (core.parameters.check; the ranges are checked by checkParameterValues)."""
    spec = parameters_.parameter(algorithm, name)
    reader = {parameters_.NUMBER: alg.parameterAsDouble, parameters_.INTEGER: alg.parameterAsInt,
              parameters_.ENUM: alg.parameterAsEnum, parameters_.BOOLEAN: alg.parameterAsBoolean,
              parameters_.STRING: alg.parameterAsString}[spec.kind]
    try:
        return parameters_.check(algorithm, name, reader(parameters, name, context), given,
                                 ranges=False)
    except planning.InputProblem as exc:
        raise words(exc) from None


def read_sky(alg, parameters, context):
    """The :class:`core.sky_model.Sky` of SKY (empty: uniform): its one rule."""
    try:
        return parameters_.sky(alg.parameterAsString(parameters, SKY, context))
    except planning.InputProblem as exc:
        raise words(exc) from None


def check_sky_cost(sky, n_sectors=None, samples=None):
    """Refuse, naming SKY and what it would cost, a sky whose sector tables (at
    ``n_sectors``) or multi-hillshade weights (over ``samples``) cost more than a run
    allows (core.parameters.sky_cost): before any heavy work."""
    try:
        parameters_.sky_cost(sky, n_sectors, samples)
    except planning.InputProblem as exc:
        raise words(exc) from None


def require(ok, param, problem, fix):
    """A parameter rule: raise :func:`fail` (naming ``param``) unless ``ok``."""
    if not ok:
        raise fail(param, problem, fix)


def read_point_shadow(alg, parameters, context, algorithm):
    """(azimuth, altitude) in radians and the weight; weight 0 means off.

    The one rule of SHADOW_WEIGHT, SHADOW_ALTITUDE and SHADOW_AZIMUTH (core.parameters)."""
    w = read(alg, parameters, context, algorithm, SHADOW_WEIGHT)
    alt = read(alg, parameters, context, algorithm, SHADOW_ALTITUDE, {SHADOW_WEIGHT: w})
    az = read(alg, parameters, context, algorithm, SHADOW_AZIMUTH)
    return math.radians(az % 360.0), math.radians(alt), w


def read_radius(alg, parameters, context, algorithm="horizon"):
    """RADIUS in metres (0 = automatic): its one rule."""
    return read(alg, parameters, context, algorithm, RADIUS)


def z_factor_problem(zf):
    """None, or the message for an unusable Z_FACTOR (not positive, not finite, too large)."""
    problem = parameters_.z_factor_problem(zf)
    return None if problem is None else str(words(problem))


def fail(param, problem, fix):
    """A QgsProcessingException naming the parameter, the problem and the fix."""
    return QgsProcessingException(tr("{param}: {problem}. {fix}").format(
        param=param, problem=problem, fix=fix))


def require_kernels(name="_horizon_kernels", feedback=None):
    """Import the Numba kernels or raise an actionable QgsProcessingException. With a feedback,
    the install instructions go to its log once and the exception (which QGIS repeats in its
    log) is one line naming the installer."""
    try:
        return _numba.kernels(name)
    except NumbaUnavailableError as exc:
        if feedback is None:
            raise QgsProcessingException(str(exc)) from exc
        feedback.pushInfo(str(exc))
        from .installnumba import numba_missing_hint
        raise QgsProcessingException(tr(
            "SkyShade needs Numba, which does not import here ({cause}): {hint}. How to "
            "install it elsewhere: above.").format(cause=exc.__cause__, hint=numba_missing_hint())
        ) from exc


def configure_threads(context, feedback):
    n = compat.context_max_threads(context)
    if n > 0:
        _numba.set_threads(n)


@raising()
def check_dem_parameters(alg, parameters, context):
    """Shared checks for checkParameterValues: (ok, message)."""
    layer = alg.parameterAsRasterLayer(parameters, INPUT, context)
    if layer is None or not layer.isValid():
        return False, tr("{INPUT}: the elevation layer could not be opened. Choose a readable raster.").format(
            INPUT=INPUT)
    band = alg.parameterAsInt(parameters, BAND, context)
    if band < 1 or band > layer.bandCount():
        return False, (tr("{BAND}: band {band} does not exist; the layer has {band_count} "
                          "band(s). Choose a band from 1 to {band_count}.").format(
                           BAND=BAND, band=band, band_count=layer.bandCount()))
    zf = alg.parameterAsDouble(parameters, Z_FACTOR, context)
    problem = z_factor_problem(zf)
    if problem:
        return False, problem
    source = layer.source().split("|")[0]
    try:
        ds = gdal.Open(source, gdal.GA_ReadOnly)
    except RuntimeError as exc:
        return False, (tr("{INPUT}: GDAL cannot read '{source}' ({exc}). Save the layer as a "
                          "GeoTIFF and try again.").format(INPUT=INPUT, source=source, exc=exc))
    crs = layer.crs()
    problem = grid_problem(raster_geotransform(ds), ds.RasterYSize,
                           crs.isValid() and crs.isGeographic())
    ds = None
    if problem:
        return False, tr("{INPUT}: {problem}. {fix}").format(
            INPUT=INPUT, problem=problem[0], fix=problem[1])
    return True, ""


#: QGIS's (and GDAL's pixel) convention for a raster without georeferencing: row 0 on top,
#: one unit per cell; GDAL itself reports (0, 1, 0, 0, 0, 1), which would read as south-up.
UNGEOREFERENCED = (0.0, 1.0, 0.0, 0.0, 0.0, -1.0)
_WARP = tr_noop("Warp it to a north-up grid first (Raster > Projections > Warp).")


def raster_geotransform(ds):
    """The dataset's geotransform, or :data:`UNGEOREFERENCED` where it has none."""
    gt = ds.GetGeoTransform(can_return_null=True)
    return UNGEOREFERENCED if gt is None else tuple(gt)


def grid_problem(gt, rows, geographic):
    """None for a usable north-up grid, else (problem, fix) for a QgsProcessingException.

    Refused: rotation or shear, zero or non-finite cell sizes, east-to-west columns and
    south-up rows (sweep azimuths and the point sources' directions would be mirrored),
    geographic rasters beyond +-90 degrees or reaching a pole (east-west cells shrink
    to 0 m there: dx < 1e-3 dy).
    """
    if not all(math.isfinite(v) for v in gt):
        return tr("the geotransform holds non-finite numbers"), tr("Check the raster's georeferencing.")
    if gt[2] != 0 or gt[4] != 0:
        return tr("the raster has a rotated or sheared geotransform"), tr(_WARP)
    if gt[1] == 0 or gt[5] == 0:
        return tr("the raster's cell size is 0"), tr("Check the raster's georeferencing.")
    if gt[1] < 0:
        return tr("the raster runs east to west (negative pixel width)"), tr(_WARP)
    if gt[5] > 0:
        return tr("the raster is south-up (positive pixel height)"), tr(_WARP)
    if geographic:
        lat_top = gt[3]
        lat_bottom = gt[3] + gt[5] * rows
        if lat_top > 90.0001 or lat_bottom < -90.0001:
            return (tr("latitudes beyond +-90 degrees in a geographic raster"),
                    tr("Check the raster's georeferencing."))
        g = GridGeometry.geographic(rows, lat_top, gt[1], gt[5])
        if np.min(g.dx_rows) < 1e-3 * g.dy:
            return (tr("the raster reaches a pole, where east-west cells shrink to 0 m"),
                    tr("Reproject it to a polar projection (e.g. EPSG:3413 or 3031)."))
    return None


def _destination_path(alg, parameters, context, definition):
    name = definition.name()
    if parameters.get(name) in (None, ""):
        return None  # not asked for, or a fresh temporary file: nothing to collide with
    if isinstance(definition, QgsProcessingParameterFileDestination):
        out = alg.parameterAsFileOutput(parameters, name, context)
    else:
        out = alg.parameterAsOutputLayer(parameters, name, context)
    if not out or out.startswith(("memory:", "ogr:", "postgres", "/vsi", "TEMPORARY_OUTPUT")):
        return None
    return out


def _read_paths(alg, parameters, context):
    """(parameter name, file) for every raster the run reads, with GDAL's file list."""
    from qgis.core import QgsProcessingParameterRasterLayer

    found = []
    for d in alg.parameterDefinitions():
        if not isinstance(d, QgsProcessingParameterRasterLayer) or not parameters.get(d.name()):
            continue
        layer = alg.parameterAsRasterLayer(parameters, d.name(), context)
        if layer is None:
            continue
        src = layer.source().split("|")[0]
        found += [(d.name(), f) for f in gdal_file_list(src)]
    return found


def writable_raster_extensions():
    """Extensions of the raster formats a run can write: GDAL drivers that create a Float32
    raster band by band (CreateCopy-only formats such as PNG, and VRT, whose Create keeps no
    pixels, are left out)."""
    exts = []
    for ext in QgsRasterFileWriter.supportedFormatExtensions():
        if _writable_driver(ext) is not None and ext not in exts:
            exts.append(ext)
    return exts or ["tif"]


def _writable_driver(ext):
    name = QgsRasterFileWriter.driverForExtension(ext) if ext else "GTiff"
    if not name or name in ("VRT", "MEM"):
        return None
    driver = gdal.GetDriverByName(name)
    if driver is None:
        return None
    md = driver.GetMetadata() or {}
    if md.get("DCAP_CREATE") != "YES" or "Float32" not in md.get(
            "DMD_CREATIONDATATYPES", "").split():
        return None
    return driver


def check_output_path(alg, parameters, context, name=OUTPUT):
    """(ok, message) for one destination parameter, checked before anything is computed.

    Refused: a folder that is missing, not writable or not a folder; a file that cannot be
    overwritten; a format that cannot be written; and any file the output writes (the
    raster, its .qml, its .aux.xml) that is a file the run reads (INPUT, ALBEDO_RASTER) or
    a file another output of the same run writes.
    """
    from qgis.core import QgsProcessingParameterRasterDestination

    definition = alg.parameterDefinition(name)
    out = _destination_path(alg, parameters, context, definition) if definition else None
    if not out:
        return True, ""
    directory = os.path.dirname(os.path.abspath(out))
    if os.path.isdir(out):
        return False, (tr("{name}: '{out}' is a folder. Give a file name, e.g. "
                          "{example}.").format(
                           name=name, out=out, example=os.path.join(out, 'skyshade.tif')))
    if not os.path.isdir(directory):
        what = tr("is a file, not a folder") if os.path.exists(directory) else tr("does not exist")
        return False, (tr("{name}: the folder '{directory}' {what}. Create the folder or "
                          "choose another one.").format(name=name, directory=directory, what=what))
    if not can_create_in(directory, out):
        return False, (tr("{name}: the folder '{directory}' is not writable. Choose a "
                          "folder you can write to.").format(name=name, directory=directory))
    if os.path.exists(out) and not os.access(out, os.W_OK):
        return False, (tr("{name}: '{out}' exists and cannot be overwritten. Choose "
                          "another file name.").format(name=name, out=out))
    raster = isinstance(definition, QgsProcessingParameterRasterDestination)
    ext = os.path.splitext(out)[1].lstrip(".").lower()
    if raster and _writable_driver(ext) is None:
        return False, (tr("{name}: SkyShade cannot write '.{ext}' rasters tile by tile. Save as "
                          ".tif (GeoTIFF) or another of: "
                          "{extensions}.").format(
                           name=name, ext=ext,
                           extensions=', '.join('.' + e for e in writable_raster_extensions())))
    mine = written_paths(out) if raster else [out]
    hit = input_collision(mine, _read_paths(alg, parameters, context))
    if hit:
        w, read, param = hit
        what = (tr("the output path is the input raster itself") if w == out else
                tr("writing '{file}' would overwrite '{read}'").format(
                    file=os.path.basename(w), read=read))
        return False, (tr("{name}: {what}, which the run reads as {param}. Choose "
                          "another file name; SkyShade never modifies its input.").format(
                           name=name, what=what, param=param))
    others = []
    for d in alg.destinationParameterDefinitions():
        if d.name() == name:
            continue
        other = _destination_path(alg, parameters, context, d)
        if other:
            others.append((d.name(), written_paths(other) if isinstance(
                d, QgsProcessingParameterRasterDestination) else [other]))
    hit = output_collision(mine, others)
    if hit:
        w, t, other_name = hit
        other = dict(others)[other_name][0]
        what = (tr("the same file") if w == out and t == other else
                tr("the same style or statistics file '{file}'").format(
                    file=os.path.basename(w)))
        return False, (tr("{name} and {other} would both write {what}. Give "
                          "each output its own file name (not differing only in "
                          ".tif/.tiff).").format(name=name, other=other_name, what=what))
    return True, ""


def read_scene_statistics(src, feedback, block=1024):
    """The :class:`core.planning.Scene` of the whole raster (lowest, highest, steepest
    facet, has nodata), read once in row blocks (core.planning.read_scene: with nodata the
    steepest facet is taken as 90 deg); a cancel is answered between blocks."""
    try:
        scene = planning.read_scene(src.read, (src.rows, src.cols), src.geometry, block,
                                    cancelled=feedback.isCanceled)
    except InterruptedError:
        raise QgsProcessingException(tr("Cancelled.")) from None
    except planning.InputProblem as exc:
        raise planning_problem(exc) from None
    return scene


def tile_raise_message(r):
    """The log line of a raised TILE_SIZE (a core.planning.TileRaise)."""
    if r.far:
        return tr("{TILE_SIZE} {tile_size} raised to {smallest} cells: with the far field's "
                  "halo of {halo} cells on each side, {tile_size}-cell tiles would read up to "
                  "{ratio:.0f} times the cells they compute (from this size on at most "
                  "{max_ratio:.2f} times).").format(
                   TILE_SIZE=TILE_SIZE, tile_size=r.asked, smallest=r.size, halo=r.halo,
                   ratio=r.ratio, max_ratio=r.max_ratio)
    return tr("{TILE_SIZE} {tile_size} raised to {smallest} cells: with a halo of {halo} "
              "cells on each side, {tile_size}-cell tiles would read up to "
              "{ratio:.0f} times the cells they "
              "compute (from this size on at most {max_ratio:.2f} "
              "times), and a run is kept to about {MAX_TILES} tiles (each has a fixed "
              "cost per sector or source).").format(
               TILE_SIZE=TILE_SIZE, tile_size=r.asked, smallest=r.size, halo=r.halo,
               ratio=r.ratio, max_ratio=r.max_ratio, MAX_TILES=MAX_TILES)


#: the ``what`` of core.planning.plan_run's "tiles_too_big" (the horizon sweep's, the shadow
#: algorithms'), worded through tr() by :func:`planning_problem`
SEARCHES = (tr_noop("search"), tr_noop("shadow search"))


def planning_problem(exc):
    """The QgsProcessingException of a core.planning.InputProblem, worded through tr()
    from its code and values (its English text where it has no code)."""
    v = exc.values
    if exc.code == "all_nodata":
        return fail(INPUT, tr("the band holds no valid height (all nodata)"),
                    tr("Choose another band or fix the raster's nodata value."))
    if exc.code == "heights_overflow":
        return fail(Z_FACTOR, tr("heights x {Z_FACTOR} reach {height:.3g} m, beyond "
                    "what the slope arithmetic can square ({MAX_HEIGHT:g} m)").format(
                        Z_FACTOR=Z_FACTOR, height=v["height"], MAX_HEIGHT=MAX_HEIGHT),
                    tr("Give a smaller Z factor, or check the band's scale and nodata value."))
    if exc.code == "tiles_too_big":
        shown = tr("{radius:.0f} m").format(
            radius=v["radius"]) if v["radius"] > 0 else tr("the whole raster")
        return fail(RADIUS, tr("a {what} radius of {shown} needs tiles of {biggest:,} cells "
                    "(~{gigabytes:.0f} GB)").format(
                        what=tr(v["what"]), shown=shown, biggest=v["biggest"],
                        gigabytes=v["gigabytes"]),
                    tr("Give a smaller radius in metres, or a TILE_SIZE above 0.")
                    if v["tile_size"] <= 0 else tr("Give a smaller radius in metres."))
    return QgsProcessingException(str(exc))


def cancelled(*outputs):
    """The exception of a cancelled run; deletes the given (partial) OutputRasters first,
    so that nothing half-written is left at the destination."""
    for o in outputs:
        if o is not None:
            o.discard()
    if any(o is not None for o in outputs):
        return QgsProcessingException(
            tr("Cancelled: the incomplete output was deleted and nothing was loaded."))
    return QgsProcessingException(tr("Cancelled: the output is incomplete and was not loaded."))


class DemSource:
    """The input DEM band, opened read-only through GDAL, read in windows."""

    @raising()
    def __init__(self, alg, parameters, context, feedback):
        layer = alg.parameterAsRasterLayer(parameters, INPUT, context)
        if layer is None:
            raise fail(INPUT, tr("no elevation layer"), tr("Choose a raster layer."))
        self.layer = layer
        self.band_index = alg.parameterAsInt(parameters, BAND, context)
        self.z_factor = alg.parameterAsDouble(parameters, Z_FACTOR, context)
        problem = z_factor_problem(self.z_factor)
        if problem:
            raise QgsProcessingException(problem)
        source = layer.source().split("|")[0]
        try:
            self.ds = gdal.Open(source, gdal.GA_ReadOnly)
        except RuntimeError as exc:
            raise fail(INPUT, tr("GDAL cannot read '{source}' ({exc})").format(
                source=source, exc=exc),
                       tr("Save the layer as a GeoTIFF and try again.")) from exc
        if self.band_index < 1 or self.band_index > self.ds.RasterCount:
            raise fail(BAND, tr("band {band} does not exist").format(band=self.band_index),
                       tr("Choose a band from 1 to {band_count}.").format(
                           band_count=self.ds.RasterCount))
        self.band = self.ds.GetRasterBand(self.band_index)
        self.nodata = self.band.GetNoDataValue()
        # GDAL's scale and offset (QGIS shows scaled values: decimetres as metres)
        self.scale = self.band.GetScale()
        self.offset = self.band.GetOffset()
        self.scale = 1.0 if self.scale in (None, 0) else float(self.scale)
        self.offset = 0.0 if self.offset is None else float(self.offset)
        self.source = source
        self.feedback = feedback
        if (self.scale, self.offset) != (1.0, 0.0):
            feedback.pushInfo(tr("{INPUT}: band {band} holds scaled values: heights "
                                 "= {scale:g} x value + {offset:g}.").format(
                                  INPUT=INPUT, band=self.band_index, scale=self.scale,
                                  offset=self.offset))
        self.rows = self.ds.RasterYSize
        self.cols = self.ds.RasterXSize
        gt = raster_geotransform(self.ds)
        self.geotransform = gt
        self.crs = layer.crs()
        self.geographic = self.crs.isValid() and self.crs.isGeographic()
        problem = grid_problem(gt, self.rows, self.geographic)
        if problem:
            raise fail(INPUT, *problem)
        if gt == UNGEOREFERENCED and self.ds.GetGeoTransform(can_return_null=True) is None:
            feedback.pushWarning(
                tr("{INPUT}: the raster has no georeferencing; cells are taken as 1 m squares, "
                   "row 0 north.").format(INPUT=INPUT))
        elif not self.crs.isValid():
            feedback.pushWarning(
                tr("{INPUT}: the layer has no CRS; cell sizes are taken as metres.").format(
                    INPUT=INPUT))
        if self.geographic:
            self.geometry = GridGeometry.geographic(self.rows, gt[3], gt[1], gt[5])
        else:
            self.geometry = GridGeometry.projected(self.rows, gt[1], gt[5])

    @raising()
    def read(self, r0, r1, c0, c1):
        """Heights (scale x value + offset) x Z_FACTOR as float64, NaN where nodata or not
        finite. A block GDAL cannot read (a truncated or damaged file) is a clear error."""
        try:
            raw = self.band.ReadAsArray(c0, r0, c1 - c0, r1 - r0)
        except RuntimeError as exc:
            raise fail(INPUT, tr("GDAL cannot read rows {r0}-{last_row} of '{source}' "
                       "({exc}); the file is truncated or damaged").format(
                           r0=r0, last_row=r1 - 1, source=self.source, exc=exc),
                       tr("Restore the file or export the layer again (Raster > Conversion > "
                          "Translate), then run again.")) from exc
        if raw is None:
            raise fail(INPUT, tr("GDAL returned no data for rows {r0}-{last_row} of "
                       "'{source}'").format(
                           r0=r0, last_row=r1 - 1,
                           source=self.source), tr("Restore the file or export the layer again."))
        a = raw.astype(np.float64)
        bad = ~np.isfinite(a)
        if self.nodata is not None and not math.isnan(self.nodata):
            # the nodata value is a raw value: compared before scaling
            bad |= a == self.nodata
        if (self.scale, self.offset) != (1.0, 0.0):
            a *= self.scale
            a += self.offset
        a[bad] = np.nan
        a *= self.z_factor
        return a

    @property
    def output_nodata(self):
        """Never the input's nodata: a DEM's nodata 0 or 1 is a valid horizon, shade or V."""
        return OUTPUT_NODATA


class OutputRaster:
    """A float32 raster on the input's grid, written tile by tile through GDAL.

    Written under a temporary name beside the destination and renamed onto it only when the
    run succeeds (GDAL's own practice for safe writes), so that the destination holds either
    the previous file or a complete new one; a failed or cancelled run deletes the temporary
    file. Nodata is :data:`OUTPUT_NODATA`, which no output value can take.
    """

    @raising()
    def __init__(self, path, src, n_bands, creation_options, context, descriptions=None):
        ext = os.path.splitext(path)[1].lstrip(".")
        driver = _writable_driver(ext.lower())
        if driver is None:
            raise fail(OUTPUT, tr("SkyShade cannot write '.{ext}' rasters tile by tile").format(
                ext=ext),
                       tr("Save as .tif (GeoTIFF)."))
        driver_name = driver.ShortName
        opts = [o.strip() for o in (creation_options or "").split("|") if o.strip()]
        if driver_name == "GTiff" and not any(o.upper().startswith("COMPRESS") for o in opts):
            opts += ["COMPRESS=DEFLATE", "PREDICTOR=3"]
        if driver_name == "GTiff" and not any(o.upper().startswith("TILED") for o in opts):
            opts += ["TILED=YES"]
        if driver_name == "GTiff" and n_bands * src.rows * src.cols * 4 > 3.5e9:
            opts += ["BIGTIFF=IF_SAFER"]
        directory = os.path.dirname(os.path.abspath(path))
        if not os.path.isdir(directory) or not os.access(directory, os.W_OK):
            raise fail(OUTPUT, tr("cannot write into '{directory}'").format(directory=directory),
                       tr("Choose a folder you can write to."))
        self.path = path
        self.driver = driver
        self.nodata = src.output_nodata
        self.feedback = getattr(src, "feedback", None)
        self.owner = src
        self.ds = None
        self.done = False
        remove_stale_temporaries(path)
        self.token = secrets.token_hex(4)
        self.tmp_path = temporary_path(path, token=self.token)
        UNFINISHED.add(self)  # from here on a SIGTERM deletes this process's files
        try:
            self._probe(driver, opts, src, n_bands)
        except QgsProcessingException:
            self.discard()
            raise
        try:
            self.ds = driver.Create(self.tmp_path, src.cols, src.rows, n_bands,
                                    gdal.GDT_Float32, opts)
            self.ds.SetGeoTransform(src.geotransform)
            wkt = src.ds.GetProjection()
            if wkt:
                self.ds.SetProjection(wkt)
            for i in range(n_bands):
                b = self.ds.GetRasterBand(i + 1)
                b.SetNoDataValue(self.nodata)
                if descriptions:
                    b.SetDescription(descriptions[i])
        except RuntimeError as exc:
            self.discard()
            raise fail(OUTPUT, tr("cannot create '{path}' ({exc})").format(path=path, exc=exc),
                       tr("Check the path, the free space and the creation options.")) from exc

    def _probe(self, driver, opts, src, n_bands):
        """Write and read back a small raster with the same driver and options first, so that
        options GDAL accepts at creation but fails on when writing (COMPRESS=JPEG on
        Float32; a 7-pixel block) are refused before anything is computed."""
        probe = temporary_path(self.path, "-probe", self.token)
        problem = creation_problem(driver, opts, probe, src.rows, src.cols, n_bands,
                                   self.nodata)
        if problem is not None:
            raise fail(CREATION_OPTIONS, tr("GDAL's {driver} driver cannot write a "
                       "Float32 raster with '{options}' ({problem})").format(
                           driver=driver.ShortName, options='|'.join(opts), problem=problem),
                       tr("Remove or correct the option (block sizes must be multiples of 16; "
                          "JPEG holds only 8/12-bit bands: use COMPRESS=DEFLATE or LZW). "
                          "Nothing was written."))

    @raising()
    def write(self, band, array, r0, c0):
        a = np.asarray(array, dtype=np.float32)
        a = np.where(np.isfinite(a), a, np.float32(self.nodata)).astype(np.float32)
        self.ds.GetRasterBand(band).WriteArray(a, c0, r0)

    def temporary_files(self):
        """This process's temporary files for the destination (the probe's included)."""
        return temporary_files(self.path, self.token) or [self.tmp_path]

    def close(self):
        """Finish the file: renamed onto the destination, unless the run is failing (an
        exception on its way) or was cancelled, in which case the temporary file goes."""
        if self.done:
            return
        failing = sys.exc_info()[0] is not None
        cancelled = self.feedback is not None and self.feedback.isCanceled()
        if failing or cancelled:
            self.discard()
        else:
            self.commit()

    @raising()
    def commit(self):
        if self.done:
            return
        try:
            ds, self.ds = self.ds, None
            if ds is not None:
                ds.FlushCache()
                ds = None
            self._rename()
        except RuntimeError as exc:
            self.discard()
            raise fail(OUTPUT, tr("GDAL could not finish '{path}' ({exc})").format(
                path=self.path, exc=exc),
                       tr("Check the free space and the creation options.")) from exc
        self.done = True
        UNFINISHED.remove(self)

    def _rename(self):
        stale = self.path + ".aux.xml"  # the previous file's statistics
        with contextlib.suppress(OSError):
            os.remove(stale)
        if self.driver.ShortName in ("GTiff", "COG"):
            os.replace(self.tmp_path, self.path)  # atomic
        else:
            if os.path.exists(self.path):
                with gdal_errors_quiet():
                    self.driver.Delete(self.path)
            self.driver.Rename(self.path, self.tmp_path)
        if os.path.exists(self.tmp_path + ".aux.xml"):
            os.replace(self.tmp_path + ".aux.xml", stale)

    def discard(self):
        """Close and delete the temporary file; the destination keeps what it held."""
        if self.done:
            return
        ds, self.ds = self.ds, None
        if ds is not None:
            suppress_flush(ds)
            with gdal_errors_quiet():
                ds = None
        if os.path.exists(self.tmp_path):
            with gdal_errors_quiet():
                self.driver.Delete(self.tmp_path)
        for f in self.temporary_files():
            with contextlib.suppress(OSError):
                os.remove(f)
        self.done = True
        UNFINISHED.remove(self)


def write_text_safely(path, text):
    """Write a text file under a temporary name beside ``path``, then rename it onto
    ``path``: the destination holds the previous file or the whole new one."""
    tmp = temporary_path(path)
    try:
        with open(tmp, "w", encoding="utf-8") as f:
            f.write(text)
        os.replace(tmp, path)
    except OSError as exc:
        with contextlib.suppress(OSError):
            os.remove(tmp)
        raise QgsProcessingException(tr("Cannot write '{path}' ({exc}). Choose a folder you "
                                        "can write to.").format(path=path, exc=exc)) from exc


@contextlib.contextmanager
def bounded_gdal_cache(limit_bytes=256 * 2**20):
    """Cap GDAL's block cache while tiles stream through (default 5 % of RAM),
    so that peak memory follows the tile size, not the raster."""
    old = gdal.GetCacheMax()
    if old > limit_bytes:
        gdal.SetCacheMax(limit_bytes)
    try:
        yield
    finally:
        gdal.SetCacheMax(old)


class Stopwatch:
    def __init__(self):
        self.t0 = time.perf_counter()

    def __str__(self):
        return f"{time.perf_counter() - self.t0:.2f} s"


def announce_compile(feedback, kernel_module):
    """Say so when the kernels are not yet loaded in this process (first run compiles)."""
    if not _numba.is_compiled(kernel_module.near_field):  # every horizon run calls it
        feedback.pushInfo(tr("First run in this QGIS session: loading the Numba kernels "
                             "(from Numba's cache; compiled where it has none, on the first "
                             "run only)."))


def say_compiling(feedback):
    """Progress text (which the log shows too) when Numba begins compiling (an empty cache:
    the first run)."""
    feedback.setProgressText(tr("Numba kernels: compiling, first run only…"))


class SkyShadeAlgorithm(QgsProcessingAlgorithm):
    """Common base: group, icon, help URL, and flags."""

    def tr(self, string, context=""):
        """``string`` translated, as QGIS's own Python algorithms do it (``self.tr``); the
        context defaults to the plugin's one (:data:`i18n.CONTEXT`), so a string keeps its
        translation whichever subclass or helper calls it."""
        return tr(string, context or CONTEXT)

    def search_tags(self, tags):
        """The comma-separated ``tags`` in English (what the help and most searches use)
        followed by their translation's, as QGIS's own algorithms translate theirs."""
        english = tags.split(",")
        return english + [t for t in self.tr(tags).split(",") if t and t not in english]

    def group(self):
        return self.tr("Terrain shading")

    def groupId(self):  # noqa: N802
        return "terrainshading"

    def icon(self):
        from ..skyshade_provider import SkyShadeProvider
        return SkyShadeProvider().icon()

    def helpUrl(self):  # noqa: N802
        """The algorithm's page in help/ (figures, parameters, units), as a file:// URL."""
        here = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
        page = os.path.join(here, "help", f"{self.name()}.html")
        if not os.path.exists(page):
            page = os.path.join(here, "help", "index.html")
        # QUrl builds file:///C:/... on Windows, where "file://" + path would not be a URL
        return QUrl.fromLocalFile(page).toString()

    def createInstance(self):  # noqa: N802
        return type(self)()

    def processAlgorithm(self, parameters, context, feedback):  # noqa: N802
        """What every SkyShade run does first, then :meth:`process_dem` with the opened DEM."""
        with bounded_gdal_cache():
            kernels = require_kernels(feedback=feedback)
            configure_threads(context, feedback)
            announce_compile(feedback, kernels)
            with _numba.CompileWatch(lambda: say_compiling(feedback)) as watch:
                src = DemSource(self, parameters, context, feedback)
                try:
                    outputs = self.process_dem(src, parameters, context, feedback)
                except BaseException as exc:
                    # outputs the failing run had not closed: their temporary files go
                    UNFINISHED.discard_all(owner=src)
                    folder = _numba.damaged_cache(exc) if isinstance(exc, Exception) else None
                    if folder is not None:
                        raise QgsProcessingException(
                            tr("Numba's cache of the compiled SkyShade kernels is damaged "
                               "({exc!r}). Delete the folder '{folder}' (or the files in it) "
                               "and run again: the kernels are then compiled afresh (once)."
                               ).format(exc=exc, folder=folder)) from exc
                    raise
            if watch.compiled:
                feedback.pushInfo(tr("Numba kernels: compiling, first run only, took "
                                     "{seconds:.1f} s (they are cached: later runs do not "
                                     "compile).").format(seconds=watch.seconds))
            return outputs

    def process_dem(self, src, parameters, context, feedback):
        raise NotImplementedError

    def read_settings(self, parameters, context):
        """The run's parameters, each checked by its one rule (a QgsProcessingException
        naming it); :meth:`checkParameterValues` calls it too, so a bad value is refused
        before the run starts and the run reads what was checked."""
        return None

    def checkParameterValues(self, parameters, context):  # noqa: N802
        """The DEM, :meth:`read_settings`, the output paths, then every number and choice
        within its range, with a message that names the parameter, the value and the range
        (QGIS's own check only says "Incorrect parameter value for NAME")."""
        ok, msg = check_dem_parameters(self, parameters, context)
        if not ok:
            return ok, msg
        try:
            self.read_settings(parameters, context)
        except QgsProcessingException as exc:
            return False, str(exc)
        for d in self.destinationParameterDefinitions():
            # every raster and file output (OUTPUT_HTML too): folders, formats, and no
            # output on an input or on another output, before anything is computed
            if isinstance(d, (QgsProcessingParameterRasterDestination,
                              QgsProcessingParameterFileDestination)):
                ok, msg = check_output_path(self, parameters, context, d.name())
                if not ok:
                    return ok, msg
        problem = parameter_range_problem(self, parameters, context)
        if problem:
            return False, problem
        return super().checkParameterValues(parameters, context)


def _plain(value):
    return f"{value:g}" if isinstance(value, float) else str(value)


def parameter_range_problem(alg, parameters, context):
    """None, or a message for the first number or enum parameter outside its range."""
    from qgis.core import QgsProcessingParameterEnum

    for d in alg.parameterDefinitions():
        name = d.name()
        value = parameters.get(name)
        if value is None or not isinstance(value, (int, float, str)) or isinstance(value, bool):
            continue
        if isinstance(d, QgsProcessingParameterNumber):
            try:
                v = float(value)
            except ValueError:
                return f"{name}: '{value}' is not a number. Give a number ({d.description()})."
            lo, hi = d.minimum(), d.maximum()
            bounded_lo, bounded_hi = lo > -1e300, hi < 1e300
            if math.isnan(v) or (bounded_lo and v < lo) or (bounded_hi and v > hi):
                if bounded_lo and bounded_hi:
                    rng = f"from {_plain(lo)} to {_plain(hi)}"
                elif bounded_lo:
                    rng = f"of at least {_plain(lo)}"
                else:
                    rng = f"of at most {_plain(hi)}"
                return (f"{name}: {_plain(v)} is out of range. Give a value {rng} "
                        f"({d.description()}).")
        elif isinstance(d, QgsProcessingParameterEnum) and not d.allowMultiple():
            try:
                i = int(value)
            except ValueError:
                i = -1
            if not 0 <= i < len(d.options()):
                choices = "; ".join(f"{k} = {o}" for k, o in enumerate(d.options()))
                return (f"{name}: '{value}' is not one of the choices. Give the index of one: "
                        f"{choices}.")
    return None
