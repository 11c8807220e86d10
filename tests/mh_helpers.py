"""Helpers of the multi-hillshade and point-shade tests: small GeoTIFFs, runs, GDAL references."""
import math
import pathlib
import sys

import numpy as np
from osgeo import gdal, osr

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import _pkg  # noqa: E402,F401  (registers the repository root as package "skyshade")

from skyshade.core.hillshade.gdal_hillshade import DECODE  # noqa: E402

gdal.UseExceptions()

ROOT = _pkg.ROOT
DATA = ROOT / "data"
DELFT = DATA / "delft_ahn3_dsm_1m.tif"
BIG_TUJUNGA = DATA / "bigtujunga_srtm1_utm11n_30m.tif"
COLORADO = DATA / "colorado_gtopo30_wgs84.tif"
NODATA = -9999.0


def write_tif(path, z, dx=10.0, dy=None, epsg=32611, origin=(400000.0, 3800000.0), nodata=NODATA):
    """A float32 GeoTIFF of ``z`` (NaN -> nodata), north-up, cell dx x dy."""
    dy = dx if dy is None else dy
    z = np.asarray(z, dtype=np.float64)
    rows, cols = z.shape
    ds = gdal.GetDriverByName("GTiff").Create(str(path), cols, rows, 1, gdal.GDT_Float32)
    ds.SetGeoTransform((origin[0], dx, 0.0, origin[1], 0.0, -dy))
    srs = osr.SpatialReference()
    srs.ImportFromEPSG(epsg)
    ds.SetProjection(srs.ExportToWkt())
    b = ds.GetRasterBand(1)
    b.SetNoDataValue(nodata)
    b.WriteArray(np.where(np.isfinite(z), z, nodata).astype(np.float32))
    ds.FlushCache()
    ds = None
    return str(path)


def crop(src, path, col0, row0, cols, rows):
    """A GeoTIFF window of ``src`` (gdal.Translate srcWin)."""
    gdal.Translate(str(path), str(src), srcWin=[col0, row0, cols, rows])
    return str(path)


def read(path):
    """Band 1 as float64 with NaN at nodata."""
    ds = gdal.Open(str(path))
    b = ds.GetRasterBand(1)
    a = b.ReadAsArray().astype(np.float64)
    nd = b.GetNoDataValue()
    if nd is not None:
        a[a == nd] = np.nan
    return a


def run(alg, output, **params):
    """processing.run('skyshade:<alg>') with BAND 1 and OUTPUT; returns the output array."""
    import processing

    p = {"BAND": 1, "OUTPUT": str(output)}
    p.update(params)
    res = processing.run(f"skyshade:{alg}", p)
    return read(res["OUTPUT"])


def gdal_hillshade_file(path, azimuth_deg, altitude_deg):
    """GDAL's own hillshade of a file (gdaldem's code, Horn), decoded to max(0, cos gamma)."""
    out = gdal.DEMProcessing("", str(path), "hillshade", format="MEM", azimuth=azimuth_deg,
                             altitude=altitude_deg, zFactor=1.0, computeEdges=True, alg="Horn")
    return DECODE[out.GetRasterBand(1).ReadAsArray()]


def complete_windows(z):
    """Cells whose 3x3 window is inside the raster and free of nodata."""
    known = np.isfinite(z)
    rows, cols = z.shape
    pad = np.zeros((rows + 2, cols + 2), dtype=bool)
    pad[1:-1, 1:-1] = known
    ok = np.ones((rows, cols), dtype=bool)
    for dr in range(3):
        for dc in range(3):
            ok &= pad[dr:dr + rows, dc:dc + cols]
    return ok


def rms(a):
    a = np.asarray(a, dtype=np.float64)
    a = a[np.isfinite(a)]
    return float(math.sqrt(np.mean(a * a)))
