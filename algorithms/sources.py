"""The input DEM of a run in QGIS: the layer's band read through GDAL in windows, as heights
(scale and offset, nodata, Z_FACTOR), on a checked grid.
"""
import math

import numpy as np
from osgeo import gdal
from qgis.core import QgsProcessingException

from ..core.gdal_errors import raising
from ..core.geometry import GridGeometry
#: nodata of every output (core/run/rasters.py's, the command line's and the API's too): no output
#: value can take it (V, sky-view factor and shading lie in [0, 1], horizons in [-90, 90]
#: degrees), whatever the input's nodata was
from ..core.run.rasters import OUTPUT_NODATA, band_scaling
from .checks import grid_problem, z_factor_problem
from .gdal_utils import UNGEOREFERENCED, raster_geotransform
from .i18n import tr
from .qgis_parameters import BAND, INPUT, Z_FACTOR, fail


@raising()
def open_layer_source(source, parameter, fix):
    """The GDAL dataset of a layer's ``source``, opened read-only; the QGIS message naming
    ``parameter`` with ``fix`` where GDAL cannot read it."""
    try:
        return gdal.Open(source, gdal.GA_ReadOnly)
    except RuntimeError as exc:
        raise fail(parameter, tr("GDAL cannot read '{source}' ({exc})").format(
            source=source, exc=exc), fix) from exc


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
        self.ds = open_layer_source(source, INPUT, tr("Save the layer as a GeoTIFF and try "
                                                      "again."))
        if self.band_index < 1 or self.band_index > self.ds.RasterCount:
            raise fail(BAND, tr("band {band} does not exist").format(band=self.band_index),
                       tr("Choose a band from 1 to {band_count}.").format(
                           band_count=self.ds.RasterCount))
        self.band = self.ds.GetRasterBand(self.band_index)
        # GDAL's scale and offset (QGIS shows scaled values: decimetres as metres)
        self.nodata, self.scale, self.offset = band_scaling(self.band)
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
