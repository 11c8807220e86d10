"""GDAL in the QGIS glue: a run's block cache, a dataset's geotransform, and the drivers that
can write a run's outputs tile by tile (GDAL's error mode is set around each call:
core/gdal_errors.py).
"""
import contextlib

from osgeo import gdal
from qgis.core import QgsRasterFileWriter


#: QGIS's (and GDAL's pixel) convention for a raster without georeferencing: row 0 on top,
#: one unit per cell; GDAL itself reports (0, 1, 0, 0, 0, 1), which would read as south-up.
UNGEOREFERENCED = (0.0, 1.0, 0.0, 0.0, 0.0, -1.0)


def raster_geotransform(ds):
    """The dataset's geotransform, or :data:`UNGEOREFERENCED` where it has none."""
    gt = ds.GetGeoTransform(can_return_null=True)
    return UNGEOREFERENCED if gt is None else tuple(gt)


def writable_raster_extensions():
    """Extensions of the raster formats a run can write: GDAL drivers that create a Float32
    raster band by band (CreateCopy-only formats such as PNG, and VRT, whose Create keeps no
    pixels, are left out)."""
    exts = []
    for ext in QgsRasterFileWriter.supportedFormatExtensions():
        if writable_driver(ext) is not None and ext not in exts:
            exts.append(ext)
    return exts or ["tif"]


def writable_driver(ext):
    """The GDAL driver that writes rasters of extension ``ext`` (GeoTIFF for none), or None
    where it cannot create a Float32 raster band by band."""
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
