"""GDAL's hillshade (the ``gdaldem`` code), run in-process on one tile.

The multi-hillshade technique (method.html section 7, paper 3.1) renders the terrain
under each point source with the GIS's own hillshade.  Here that is
``gdal.DEMProcessing(..., 'hillshade')`` on an in-memory (MEM) copy of the
tile, with Horn's gradient (the same normals as the core's ``horn_gradient``).

Encoding (GDAL 3.6; pinned by tests/test_multihillshade.py so that a GDAL
change is caught): the Byte output is ``round(1 + 254 cos(gamma))`` where
``cos(gamma) > 0``, 1 where ``cos(gamma) <= 0`` (self-shadowed), and 0 at
nodata.  :data:`DECODE` maps it back to ``max(0, cos gamma)``, i.e.
``(B - 1) / 254``, NaN at 0.  The rounding leaves +-1/508 per source.

Heights: the tile is shifted by the raster's lowest height (``offset``; the
tile's own where none is given) before the float32 copy (GDAL's 3x3 kernels
read float32; shading only depends on differences), so high terrain keeps its
centimetres and a cell's copy is the same in every tile (tiles exact).

Edges and nodata: where a cell's 3x3 window is incomplete (raster edge, next
to nodata) GDAL's ``computeEdges`` substitutes the centre height for the
missing neighbours (one-sided slopes shrunk by a quarter or a half), while
the core's Horn gradient extrapolates them linearly (planes stay exact).  So
that both algorithms shade the same normals, those cells -- and only those --
take the core's normals (``P``, ``Q`` of :class:`core.horizon.horizons.HorizonSweep`)
encoded exactly as GDAL encodes its own; every complete window is GDAL's.
The copy is padded with one ring of nodata so that GDAL never applies its
separate outer-row rule.

Geographic rasters: GDAL's hillshade takes one cell size per dataset, but the
metric east-west size ``R cos(lat) dlon`` changes with the row.  The tile is
therefore split into row bands over which ``dx`` varies by at most
``band_tolerance`` (relative; default 0.5 %, well under one grey level of
shading even at 60 deg slopes), each shaded with the metric ``dx`` of its
central row and the metric ``dy``; the bands overlap by the one row Horn's
kernel needs, so every row sees its true neighbours.  Projected rasters are a
single band.
"""
import math

import numpy as np
from osgeo import gdal

from ..gdal_errors import raising

#: Byte -> max(0, cos gamma); NaN for the nodata byte 0.
DECODE = np.concatenate([[np.nan], np.maximum((np.arange(1, 256) - 1.0) / 254.0, 0.0)])
#: Largest decoding error of one source (the rounding of 1 + 254 cos gamma).
QUANTUM = 0.5 / 254.0
DEFAULT_BAND_TOLERANCE = 0.005
#: GDAL 3.10 and later refuse a light at altitude 0 ("Argument(s) are not valid with any
#: processing mode"); a millionth of a degree changes cos(gamma) by < 2e-8, far below QUANTUM.
MIN_ALTITUDE = 1e-6


def encode_expected(cos_gamma):
    """What GDAL 3.6's hillshade Byte should hold for a given cos(gamma) (tests)."""
    c = np.clip(np.asarray(cos_gamma, dtype=np.float64), 0.0, 1.0)
    return np.where(c <= 0, 1, np.floor(1.0 + 254.0 * c + 0.5)).astype(np.uint8)


def row_bands(dx_rows, tolerance=DEFAULT_BAND_TOLERANCE):
    """Split rows into [r0, r1) bands over which dx varies by at most ``tolerance``."""
    n = len(dx_rows)
    bands = []
    r0 = 0
    while r0 < n:
        lo = hi = float(dx_rows[r0])
        r1 = r0 + 1
        while r1 < n:
            v = float(dx_rows[r1])
            nlo, nhi = min(lo, v), max(hi, v)
            if nhi / nlo - 1.0 > tolerance:
                break
            lo, hi = nlo, nhi
            r1 += 1
        bands.append((r0, r1))
        r0 = r1
    return bands


class TileHillshader:
    """GDAL hillshade of one tile, for as many (azimuth, altitude) as asked.

    z        : 2-D heights in metres, Z_FACTOR applied, NaN = nodata
    geometry : the tile's GridGeometry (``dx_rows`` are the tile's rows)
    """

    def __init__(self, z, geometry, P=None, Q=None, band_tolerance=DEFAULT_BAND_TOLERANCE,
                 offset=None):
        z = np.asarray(z, dtype=np.float64)
        self.shape = z.shape
        finite = np.isfinite(z)
        self.valid = finite
        # ``offset``: the raster's lowest height, the same for every tile, so that the float32
        # copy (and so every Byte) of a cell does not depend on the tile it is read in
        if offset is None:
            offset = float(np.min(z[finite])) if finite.any() else 0.0
        rows, cols = z.shape
        padded = np.full((rows + 2, cols + 2), np.nan, dtype=np.float32)
        padded[1:-1, 1:-1] = np.where(finite, z - offset, np.nan)
        dx_rows = np.asarray(geometry.dx_rows, dtype=np.float64)
        if len(dx_rows) != rows:
            raise ValueError(f"geometry has {len(dx_rows)} rows, the tile {rows}")
        self.bands = []
        with raising():
            driver = gdal.GetDriverByName("MEM")
            for r0, r1 in row_bands(dx_rows, band_tolerance):
                # padded rows r0 .. r1 + 1 hold tile rows r0 - 1 .. r1 (one each side)
                block = padded[r0:r1 + 2]
                ds = driver.Create("", cols + 2, block.shape[0], 1, gdal.GDT_Float32)
                # metric cell sizes: the band's central-row dx, and dy (north-up)
                dx = float(dx_rows[(r0 + r1 - 1) // 2])
                ds.SetGeoTransform((0.0, dx, 0.0, 0.0, 0.0, -float(geometry.dy)))
                band = ds.GetRasterBand(1)
                band.SetNoDataValue(float("nan"))
                band.WriteArray(block)
                self.bands.append((r0, r1, ds))
        # cells with an incomplete 3x3 window: shaded from the core's normals
        self._fix = None
        if P is not None and Q is not None:
            known = np.isfinite(padded)
            complete = np.ones((rows, cols), dtype=bool)
            for dr in (0, 1, 2):
                for dc in (0, 1, 2):
                    complete &= known[dr:dr + rows, dc:dc + cols]
            idx = np.nonzero(finite & ~complete)
            if len(idx[0]):
                p = np.asarray(P, dtype=np.float64)[idx]
                q = np.asarray(Q, dtype=np.float64)[idx]
                self._fix = (idx, p, q, 1.0 / np.sqrt(1.0 + p * p + q * q))

    def shade_bytes(self, azimuth_deg, altitude_deg):
        """GDAL's Byte hillshade of the tile (shape of z): 1 + 254 cos(gamma), 0 = nodata."""
        rows, cols = self.shape
        out = np.empty((rows, cols), dtype=np.uint8)
        with raising():
            opts = gdal.DEMProcessingOptions(
                format="MEM", azimuth=float(azimuth_deg),
                altitude=max(float(altitude_deg), MIN_ALTITUDE),
                zFactor=1.0,  # heights already carry Z_FACTOR
                computeEdges=True, alg="Horn")
            for r0, r1, ds in self.bands:
                res = gdal.DEMProcessing("", ds, "hillshade", options=opts)
                if res is None:
                    raise RuntimeError(gdal.GetLastErrorMsg() or "gdal.DEMProcessing failed")
                b = res.GetRasterBand(1).ReadAsArray()
                out[r0:r1] = b[1:-1, 1:-1]
                res = None
        if self._fix is not None:
            idx, p, q, inv = self._fix
            phi = math.radians(azimuth_deg)
            th = math.radians(altitude_deg)
            ca = math.cos(th)
            cos_gamma = (math.sin(th) - (p * math.sin(phi) + q * math.cos(phi)) * ca) * inv
            out[idx] = encode_expected(cos_gamma)
        return out

    def shade(self, azimuth_deg, altitude_deg):
        """Decoded shading max(0, cos gamma) as float64, NaN at nodata."""
        return DECODE[self.shade_bytes(azimuth_deg, altitude_deg)]

