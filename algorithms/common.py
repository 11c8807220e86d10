"""Shared parameters, raster I/O and run-time glue for the SkyShade algorithms.

The parameter names are the ones QGIS's own terrain algorithms use (INPUT,
BAND, Z_FACTOR, CREATION_OPTIONS, OUTPUT) and are defined here once.
"""
import contextlib
import math
import os
import time

import numpy as np
from osgeo import gdal
from qgis.core import (
    QgsProcessingAlgorithm,
    QgsProcessingException,
    QgsProcessingParameterBand,
    QgsProcessingParameterNumber,
    QgsProcessingParameterRasterDestination,
    QgsProcessingParameterRasterLayer,
    QgsProcessingParameterString,
    QgsRasterFileWriter,
)
from qgis.PyQt.QtCore import QUrl

from ..core import _numba
from ..core.errors import NumbaUnavailableError
from ..core.geometry import GridGeometry, curvature_matters
from ..core.horizons import scene_statistics
from ..core.tiling import halo_cells, plan_tiles
from . import compat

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

OUTPUT_NODATA = -9999.0
DEFAULT_TILE = 1024
# working memory allowed for one tile before RADIUS is refused
MEMORY_LIMIT = 6e9

gdal.UseExceptions()


def add_dem_parameters(alg):
    p = QgsProcessingParameterRasterLayer(INPUT, "Elevation layer")
    p.setHelp("A DEM (DTM or lidar DSM), heights in metres, on a north-up grid. Projected "
              "rasters use their cell size in metres; geographic (degree) rasters get a "
              "metric cell size per row.")
    alg.addParameter(p)
    # Optional, so that an omitted BAND means its default everywhere: QGIS 3.22 refuses a
    # mandatory parameter left out of qgis_process or processing.run even when it has one.
    p = QgsProcessingParameterBand(BAND, "Band number", 1, INPUT, optional=True)
    p.setHelp("The band holding the heights, default 1.")
    alg.addParameter(p)
    z = QgsProcessingParameterNumber(
        Z_FACTOR, "Z factor (vertical exaggeration)", compat.NUMBER_DOUBLE, 1.0,
        minValue=0.0)
    z.setHelp("Multiplies heights before anything else; > 0, default 1 (heights as they are). "
              "The paper used 5 for a mountain range.")
    alg.addParameter(z)


def add_output_parameters(alg, description):
    # no default rather than "": QGIS 3.40 reads a saved "" default back as none
    opts = QgsProcessingParameterString(CREATION_OPTIONS, "Creation options", defaultValue=None,
                                        optional=True)
    opts.setMetadata(compat.creation_options_widget())
    opts.setHelp("GDAL creation options separated by |, e.g. COMPRESS=DEFLATE|PREDICTOR=3. "
                 "Default for GeoTIFF: COMPRESS=DEFLATE|PREDICTOR=3|TILED=YES.")
    alg.addParameter(compat.set_advanced(opts))
    out = QgsProcessingParameterRasterDestination(OUTPUT, description)
    out.setHelp("Float32 raster on the input's grid; nodata where the input is nodata. Loads "
                "with a fixed grayscale stretch, the same in every run (V: black 0.5 to white "
                "1; a .qml beside a GeoTIFF keeps it).")
    alg.addParameter(out)


def add_tile_parameter(alg):
    p = QgsProcessingParameterNumber(
        TILE_SIZE, "Tile size (cells; 0 = whole raster)", compat.NUMBER_INTEGER,
        DEFAULT_TILE, minValue=0)
    p.setHelp("Rows and columns of a tile, default 1024; each tile is read with a halo as wide "
              "as the search radius, so tiles reproduce an untiled run. Smaller tiles use less "
              "memory; 0 processes the raster in one piece.")
    alg.addParameter(compat.set_advanced(p))


def add_point_shadow_parameters(alg):
    """The paper's Figure 7(b)/8(b) combination: a diffuse rendering with point shadows.

    Off by default, so the three knobs sit in the dialog's Advanced section."""
    p = QgsProcessingParameterNumber(
        SHADOW_WEIGHT, "Point-shadow weight (0 = off; 0.2 = the paper's 4:1)",
        compat.NUMBER_DOUBLE, 0.0, minValue=0.0, maxValue=1.0)
    p.setHelp("Darkens the point source's cast shadows: out = V (1 - w (1 - S)), S = 1 lit, "
              "0 in shadow. 0..1, default 0 (off); 0.2 is the paper's 4 : 1 (Figures 7(b), "
              "8(b)).")
    alg.addParameter(compat.set_advanced(p))
    p = QgsProcessingParameterNumber(
        SHADOW_AZIMUTH, "Point-shadow azimuth (degrees clockwise from north)",
        compat.NUMBER_DOUBLE, 315.0, minValue=0.0, maxValue=360.0)
    p.setHelp("Direction of the point source, degrees clockwise from north, 0..360, "
              "default 315 (north-west). Used only when the weight is above 0.")
    alg.addParameter(compat.set_advanced(p))
    p = QgsProcessingParameterNumber(
        SHADOW_ALTITUDE, "Point-shadow altitude (degrees above the horizon)",
        compat.NUMBER_DOUBLE, 45.0, minValue=0.0, maxValue=90.0)
    p.setHelp("Height of the point source above the horizon, degrees, above 0 and at most 90, "
              "default 45. Lower sources cast longer shadows.")
    alg.addParameter(compat.set_advanced(p))


def require(ok, param, problem, fix):
    """A parameter rule: raise :func:`fail` (naming ``param``) unless ``ok``."""
    if not ok:
        raise fail(param, problem, fix)


def read_point_shadow(alg, parameters, context):
    """(azimuth, altitude) in radians and the weight; weight 0 means off.

    The one rule of SHADOW_WEIGHT, SHADOW_ALTITUDE and SHADOW_AZIMUTH."""
    w = alg.parameterAsDouble(parameters, SHADOW_WEIGHT, context)
    require(0.0 <= w <= 1.0, SHADOW_WEIGHT, f"{w} is outside 0..1",
            "Give 0 (off), 0.2 (the paper's 4:1) or another fraction.")
    alt = alg.parameterAsDouble(parameters, SHADOW_ALTITUDE, context)
    require(not w > 0 or 0.0 < alt <= 90.0, SHADOW_ALTITUDE, f"{alt} deg casts no usable shadow",
            "Give an altitude above 0 and at most 90 degrees (the paper used 45-50).")
    az = alg.parameterAsDouble(parameters, SHADOW_AZIMUTH, context)
    require(0.0 <= az <= 360.0, SHADOW_AZIMUTH, f"{az} is outside 0..360",
            "Give degrees from north.")
    return math.radians(az % 360.0), math.radians(alt), w


def read_radius(alg, parameters, context):
    """RADIUS in metres (0 = automatic): its one rule."""
    radius = alg.parameterAsDouble(parameters, RADIUS, context)
    require(math.isfinite(radius) and radius >= 0, RADIUS, f"{radius} m is negative",
            "Give 0 for the automatic radius or a distance in metres.")
    return radius


def fail(param, problem, fix):
    """A QgsProcessingException naming the parameter, the problem and the fix."""
    return QgsProcessingException(f"{param}: {problem}. {fix}")


def require_kernels(name="_horizon_kernels"):
    """Import the Numba kernels or raise an actionable QgsProcessingException."""
    try:
        return _numba.kernels(name)
    except NumbaUnavailableError as exc:
        raise QgsProcessingException(str(exc)) from exc


def configure_threads(context, feedback):
    n = compat.context_max_threads(context)
    if n > 0:
        _numba.set_threads(n)


def check_dem_parameters(alg, parameters, context):
    """Shared checks for checkParameterValues: (ok, message)."""
    layer = alg.parameterAsRasterLayer(parameters, INPUT, context)
    if layer is None or not layer.isValid():
        return False, f"{INPUT}: the elevation layer could not be opened. Choose a readable raster."
    band = alg.parameterAsInt(parameters, BAND, context)
    if band < 1 or band > layer.bandCount():
        return False, (f"{BAND}: band {band} does not exist; the layer has {layer.bandCount()} "
                       f"band(s). Choose a band from 1 to {layer.bandCount()}.")
    zf = alg.parameterAsDouble(parameters, Z_FACTOR, context)
    if not math.isfinite(zf) or zf <= 0:
        return False, (f"{Z_FACTOR}: {zf} is not a usable vertical exaggeration. "
                       "Give a positive number (1 = heights as they are).")
    source = layer.source().split("|")[0]
    try:
        ds = gdal.Open(source, gdal.GA_ReadOnly)
    except RuntimeError as exc:
        return False, (f"{INPUT}: GDAL cannot read '{source}' ({exc}). Save the layer as a "
                       "GeoTIFF and try again.")
    crs = layer.crs()
    problem = grid_problem(raster_geotransform(ds), ds.RasterYSize,
                           crs.isValid() and crs.isGeographic())
    ds = None
    if problem:
        return False, f"{INPUT}: {problem[0]}. {problem[1]}"
    return True, ""


#: QGIS's (and GDAL's pixel) convention for a raster without georeferencing: row 0 on top,
#: one unit per cell; GDAL itself reports (0, 1, 0, 0, 0, 1), which would read as south-up.
UNGEOREFERENCED = (0.0, 1.0, 0.0, 0.0, 0.0, -1.0)
_WARP = "Warp it to a north-up grid first (Raster > Projections > Warp)."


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
        return "the geotransform holds non-finite numbers", "Check the raster's georeferencing."
    if gt[2] != 0 or gt[4] != 0:
        return "the raster has a rotated or sheared geotransform", _WARP
    if gt[1] == 0 or gt[5] == 0:
        return "the raster's cell size is 0", "Check the raster's georeferencing."
    if gt[1] < 0:
        return "the raster runs east to west (negative pixel width)", _WARP
    if gt[5] > 0:
        return "the raster is south-up (positive pixel height)", _WARP
    if geographic:
        lat_top = gt[3]
        lat_bottom = gt[3] + gt[5] * rows
        if lat_top > 90.0001 or lat_bottom < -90.0001:
            return ("latitudes beyond +-90 degrees in a geographic raster",
                    "Check the raster's georeferencing.")
        g = GridGeometry.geographic(rows, lat_top, gt[1], gt[5])
        if np.min(g.dx_rows) < 1e-3 * g.dy:
            return ("the raster reaches a pole, where east-west cells shrink to 0 m",
                    "Reproject it to a polar projection (e.g. EPSG:3413 or 3031).")
    return None


def check_output_path(alg, parameters, context, name=OUTPUT):
    """Refuse to overwrite the input with an output, and outputs that cannot be written."""
    layer = alg.parameterAsRasterLayer(parameters, INPUT, context)
    out = alg.parameterAsOutputLayer(parameters, name, context)
    if out and not out.startswith(("memory:", "ogr:", "postgres", "/vsi")):
        directory = os.path.dirname(os.path.abspath(out))
        if os.path.isdir(out):
            return False, (f"{name}: '{out}' is a folder. Give a file name, e.g. "
                           f"{os.path.join(out, 'skyshade.tif')}.")
        if not os.path.isdir(directory):
            what = "is a file, not a folder" if os.path.exists(directory) else "does not exist"
            return False, (f"{name}: the folder '{directory}' {what}. Create the folder or "
                           "choose another one.")
        if not os.access(directory, os.W_OK):
            return False, (f"{name}: the folder '{directory}' is not writable. Choose a "
                           "folder you can write to.")
        if os.path.exists(out) and not os.access(out, os.W_OK):
            return False, (f"{name}: '{out}' exists and cannot be overwritten. Choose "
                           "another file name.")
    if layer is not None and out and os.path.exists(out):
        src = layer.source().split("|")[0]
        try:
            if os.path.samefile(src, out):
                return False, (f"{name}: the output path is the input raster itself. "
                               "Choose another file name; SkyShade never modifies its input.")
        except OSError:
            pass
    return True, ""


def read_scene_statistics(src, feedback, block=1024):
    """(lowest, highest, steepest facet, has nodata) of the whole raster, in row blocks.

    The steepest facet bounds every line of sight only where the sweeps do
    not bridge nodata (a cliff behind a gap); with nodata it is taken as 90 deg.
    """
    lo, hi, steep, holes = math.inf, -math.inf, 0.0, False
    for r0 in range(0, src.rows, block):
        r1 = min(src.rows, r0 + block + 1)  # one row of overlap for facet slopes
        z = src.read(r0, r1, 0, src.cols)
        holes = holes or bool(np.isnan(z).any())
        a, b, s = scene_statistics(z, src.geometry.rows(r0, r1))
        if math.isfinite(a):
            lo, hi, steep = min(lo, a), max(hi, b), max(steep, s)
        if feedback.isCanceled():
            raise QgsProcessingException("Cancelled.")
    if not math.isfinite(lo):
        raise fail(INPUT, "the band holds no valid height (all nodata)",
                   "Choose another band or fix the raster's nodata value.")
    return lo, hi, (0.5 * math.pi if holes else steep), holes


def plan_run(src, radius, tile_size, bytes_per_cell, feedback, what="search"):
    """Tiles for a sweep radius (metres, 0 = none needed): (tiles, sweep radius, curvature).

    A radius reaching across the raster means one tile and an unlimited sweep.
    Refuses, naming RADIUS, a plan whose tiles would not fit in memory.
    """
    g = src.geometry
    extent = math.hypot(src.cols * float(g.dx_rows.max()), src.rows * g.dy)
    if not radius > 0:
        # nothing can rise above the cells (flat raster): one cell keeps tiles exact
        radius = g.min_cell
    if radius >= extent:
        tiles = plan_tiles(src.rows, src.cols, 0, 0, 0)
        radius = 0.0
    else:
        hr, hc = halo_cells(radius, float(g.dx_rows.min()), g.dy)
        tiles = plan_tiles(src.rows, src.cols, tile_size, hr, hc)
    curvature = curvature_matters(radius if radius > 0 else extent)
    biggest = max(t.read_shape[0] * t.read_shape[1] for t in tiles)
    if biggest * bytes_per_cell > MEMORY_LIMIT:
        shown = f"{radius:.0f} m" if radius > 0 else "the whole raster"
        raise fail(RADIUS, f"a {what} radius of {shown} needs tiles of {biggest:,} cells "
                   f"(~{biggest * bytes_per_cell / 1e9:.0f} GB)",
                   "Give a smaller radius in metres.")
    feedback.pushInfo(f"{len(tiles)} tile(s) of at most {biggest:,} cells (halo included); "
                      f"earth curvature {'on' if curvature else 'off'}.")
    return tiles, radius, curvature


def cancelled(*outputs):
    """The exception of a cancelled run; deletes the given (partial) OutputRasters first,
    so that nothing half-written is left at the destination."""
    for o in outputs:
        if o is not None:
            o.discard()
    if any(o is not None for o in outputs):
        return QgsProcessingException(
            "Cancelled: the incomplete output was deleted and nothing was loaded.")
    return QgsProcessingException("Cancelled: the output is incomplete and was not loaded.")


class DemSource:
    """The input DEM band, opened read-only through GDAL, read in windows."""

    def __init__(self, alg, parameters, context, feedback):
        layer = alg.parameterAsRasterLayer(parameters, INPUT, context)
        if layer is None:
            raise fail(INPUT, "no elevation layer", "Choose a raster layer.")
        self.layer = layer
        self.band_index = alg.parameterAsInt(parameters, BAND, context)
        self.z_factor = alg.parameterAsDouble(parameters, Z_FACTOR, context)
        source = layer.source().split("|")[0]
        try:
            self.ds = gdal.Open(source, gdal.GA_ReadOnly)
        except RuntimeError as exc:
            raise fail(INPUT, f"GDAL cannot read '{source}' ({exc})",
                       "Save the layer as a GeoTIFF and try again.") from exc
        if self.band_index < 1 or self.band_index > self.ds.RasterCount:
            raise fail(BAND, f"band {self.band_index} does not exist",
                       f"Choose a band from 1 to {self.ds.RasterCount}.")
        self.band = self.ds.GetRasterBand(self.band_index)
        self.nodata = self.band.GetNoDataValue()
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
                f"{INPUT}: the raster has no georeferencing; cells are taken as 1 m squares, "
                "row 0 north.")
        elif not self.crs.isValid():
            feedback.pushWarning(
                f"{INPUT}: the layer has no CRS; cell sizes are taken as metres.")
        if self.geographic:
            self.geometry = GridGeometry.geographic(self.rows, gt[3], gt[1], gt[5])
        else:
            self.geometry = GridGeometry.projected(self.rows, gt[1], gt[5])

    def read(self, r0, r1, c0, c1):
        """Heights x Z_FACTOR as float64, NaN where nodata or not finite."""
        a = self.band.ReadAsArray(c0, r0, c1 - c0, r1 - r0).astype(np.float64)
        bad = ~np.isfinite(a)
        if self.nodata is not None:
            if math.isnan(self.nodata):
                pass
            else:
                bad |= a == self.nodata
        a[bad] = np.nan
        a *= self.z_factor
        return a

    @property
    def output_nodata(self):
        nd = self.nodata
        if nd is None or not math.isfinite(nd) or abs(nd) > 3e38:
            return OUTPUT_NODATA
        return float(np.float32(nd))


class OutputRaster:
    """A float32 raster on the input's grid, written tile by tile through GDAL."""

    def __init__(self, path, src, n_bands, creation_options, context, descriptions=None):
        ext = os.path.splitext(path)[1].lstrip(".")
        driver_name = QgsRasterFileWriter.driverForExtension(ext) or "GTiff"
        driver = gdal.GetDriverByName(driver_name)
        if driver is None:
            raise fail(OUTPUT, f"no GDAL driver for '.{ext}'", "Save as .tif.")
        opts = [o for o in (creation_options or "").split("|") if o.strip()]
        if driver_name == "GTiff" and not any(o.upper().startswith("COMPRESS") for o in opts):
            opts += ["COMPRESS=DEFLATE", "PREDICTOR=3"]
        if driver_name == "GTiff" and not any(o.upper().startswith("TILED") for o in opts):
            opts += ["TILED=YES"]
        if driver_name == "GTiff" and n_bands * src.rows * src.cols * 4 > 3.5e9:
            opts += ["BIGTIFF=IF_SAFER"]
        directory = os.path.dirname(os.path.abspath(path))
        if not os.path.isdir(directory) or not os.access(directory, os.W_OK):
            raise fail(OUTPUT, f"cannot write into '{directory}'",
                       "Choose a folder you can write to.")
        try:
            self.ds = driver.Create(path, src.cols, src.rows, n_bands, gdal.GDT_Float32, opts)
        except RuntimeError as exc:
            raise fail(OUTPUT, f"cannot create '{path}' ({exc})",
                       "Check the path and the creation options.") from exc
        self.ds.SetGeoTransform(src.geotransform)
        wkt = src.ds.GetProjection()
        if wkt:
            self.ds.SetProjection(wkt)
        self.nodata = src.output_nodata
        for i in range(n_bands):
            b = self.ds.GetRasterBand(i + 1)
            b.SetNoDataValue(self.nodata)
            if descriptions:
                b.SetDescription(descriptions[i])
        self.path = path

    def write(self, band, array, r0, c0):
        a = np.asarray(array, dtype=np.float32)
        a = np.where(np.isfinite(a), a, np.float32(self.nodata)).astype(np.float32)
        self.ds.GetRasterBand(band).WriteArray(a, c0, r0)

    def close(self):
        if self.ds is not None:
            self.ds.FlushCache()
            self.ds = None

    def discard(self):
        """Close and delete the file (a cancelled or failed run leaves nothing behind)."""
        self.close()
        for path in (self.path, self.path + ".aux.xml"):
            with contextlib.suppress(OSError):
                os.remove(path)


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
    if not _numba.is_compiled(kernel_module.sweep):
        feedback.pushInfo("First run in this QGIS session: loading the Numba kernels "
                          "(compiling them takes up to a minute the very first time; "
                          "they are cached afterwards).")


class SkyShadeAlgorithm(QgsProcessingAlgorithm):
    """Common base: group, icon, help URL, and flags."""

    def group(self):
        return "Terrain shading"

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
            kernels = require_kernels()
            configure_threads(context, feedback)
            announce_compile(feedback, kernels)
            src = DemSource(self, parameters, context, feedback)
            return self.process_dem(src, parameters, context, feedback)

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
            if isinstance(d, QgsProcessingParameterRasterDestination):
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
