"""The checks of a run's DEM and numbers before it starts (checkParameterValues): the
elevation layer, its band, Z_FACTOR and grid (north-up, no pole), and every number and
choice within its range, each refusal naming the parameter and the fix.
"""
import math

import numpy as np
from osgeo import gdal
from qgis.core import QgsProcessingParameterEnum, QgsProcessingParameterNumber

from ..core.run import parameters as parameters_
from ..core.gdal_errors import raising
from ..core.geometry import GridGeometry
from .gdal_utils import raster_geotransform
from .i18n import tr, tr_noop
from .qgis_parameters import BAND, INPUT, Z_FACTOR, words


def z_factor_problem(zf):
    """None, or the message for an unusable Z_FACTOR (not positive, not finite, too large)."""
    problem = parameters_.z_factor_problem(zf)
    return None if problem is None else str(words(problem))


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


_WARP = tr_noop("Warp it to a north-up grid first (Raster > Projections > Warp).")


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


def _plain(value):
    return f"{value:g}" if isinstance(value, float) else str(value)


def parameter_range_problem(alg, parameters, context):
    """None, or a message for the first number or enum parameter outside its range."""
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
