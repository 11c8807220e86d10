"""Rasters in and out without QGIS (method §1 and §6): a DEM band read in windows as QGIS
reads it (scale and offset, nodata, Z factor), and a float32 output written tile by tile
under a temporary name and renamed onto its destination only when the run succeeds.
Also the grid of an array (:func:`grid_for`) and the check of a reflectance array.  GDAL's
calls run inside core.gdal_errors.raising (quiet where the code reads GDAL's errors itself),
which leave GDAL's error mode as the caller had it.
"""
import contextlib
import math
import os
import secrets

import numpy as np

from . import outputs
from ..gdal_errors import quiet, raising
from ..geometry import GridGeometry
from .planning import InputProblem, is_number, short

#: The outputs' nodata, which no output value can take (the QGIS glue's too).
OUTPUT_NODATA = -9999.0
#: QGIS's convention for a raster without georeferencing: row 0 on top, 1 unit per cell.
UNGEOREFERENCED = (0.0, 1.0, 0.0, 0.0, 0.0, -1.0)
#: Marks temporary outputs, as QGIS's runs do (".name.skyshade-tmp-PID-TOKEN.tif").
TEMP_MARK = outputs.TEMP_MARK


def to_heights(raw, nodata, scale, offset, z_factor):
    """float64 heights = (scale x raw + offset) x z_factor, NaN where raw is nodata (a raw
    value, compared before scaling) or not finite (method §6)."""
    a = np.asarray(raw).astype(np.float64)
    bad = ~np.isfinite(a)
    if nodata is not None and not math.isnan(nodata):
        bad |= a == nodata
    if (scale, offset) != (1.0, 0.0):
        a *= scale
        a += offset
    a[bad] = np.nan
    a *= z_factor
    return a


def to_albedo(raw, nodata, scale, offset):
    """Reflectances of ALBEDO_RASTER from raw band values: scale x raw + offset clipped to
    0..1, NaN where raw is nodata or not finite (so that V is nodata there: a -9999 block is
    missing reflectance, never black)."""
    return np.clip(to_heights(raw, nodata, scale, offset, 1.0), 0.0, 1.0)


def albedo_problem(albedo):
    """InputProblem for a reflectance array with a value outside 0..1 (NaN: none there)."""
    a = np.asarray(albedo, dtype=np.float64)
    bad = np.isfinite(a) & ((a < 0) | (a > 1)) | np.isinf(a)
    if bad.any():
        return InputProblem("ALBEDO_RASTER", f"the albedo array holds {np.nanmin(a):g}.."
                            f"{np.nanmax(a):g}, outside 0..1",
                            "Give reflectances from 0 to 1 (NaN where unknown)")
    return None


def grid_geometry(geotransform, rows, geographic):
    """GridGeometry of a north-up grid (refused otherwise, naming INPUT)."""
    gt = tuple(float(v) for v in geotransform)
    if not all(math.isfinite(v) for v in gt) or gt[1] == 0 or gt[5] == 0:
        raise InputProblem("INPUT", "the raster's cell size is 0 or not finite",
                           "Check the raster's georeferencing")
    if gt[2] != 0 or gt[4] != 0 or gt[1] < 0 or gt[5] > 0:
        raise InputProblem("INPUT", "the raster is not north-up (rotated, sheared, east to west "
                           "or south-up)", "Warp it to a north-up grid first (gdalwarp)")
    if geographic:
        if gt[3] > 90.0001 or gt[3] + gt[5] * rows < -90.0001:
            raise InputProblem("INPUT", "latitudes beyond +-90 degrees in a geographic raster",
                               "Check the raster's georeferencing")
        g = GridGeometry.geographic(rows, gt[3], gt[1], gt[5])
        if np.min(g.dx_rows) < 1e-3 * g.dy:
            raise InputProblem("INPUT", "the raster reaches a pole, where east-west cells shrink "
                               "to 0 m", "Reproject it to a polar projection (e.g. EPSG:3413)")
        return g
    return GridGeometry.projected(rows, gt[1], gt[5])


def is_geographic(crs):
    """Whether a CRS (WKT, "EPSG:4326", PROJ string or osr.SpatialReference) is geographic;
    one GDAL cannot parse (a code it does not know, a typo) is refused, naming CRS."""
    if crs is None or crs == "":
        return False
    from osgeo import osr
    if isinstance(crs, osr.SpatialReference):
        return bool(crs.IsGeographic())
    srs = osr.SpatialReference()
    text = crs if isinstance(crs, str) else str(crs)
    try:
        failed = srs.SetFromUserInput(text) != 0
        detail = "not understood"
    except RuntimeError as exc:
        failed, detail = True, " ".join(str(exc).split())[:200]
    if failed or not (srs.IsGeographic() or srs.IsProjected() or srs.IsLocal()):
        shown = text if len(text) <= 80 else text[:76] + " ..."
        raise InputProblem("CRS", f"'{shown}' is not a CRS GDAL knows ({detail})",
                           "Give an EPSG code such as 'EPSG:25832' or a WKT string")
    return bool(srs.IsGeographic())


#: The largest cell size the API takes, metres (the Earth's diameter: beyond it no terrain)
MAX_CELL_SIZE = 1.3e7


def grid_for(shape, cell_size=None, geotransform=None, crs=None):
    """The GridGeometry of an array: from ``cell_size`` (metres; a number or (dx, dy)) or
    from ``geotransform`` and ``crs`` (geographic: degrees, metric sizes per row); a CRS
    GDAL cannot parse is refused, not taken as metres."""
    rows = int(shape[0])
    geographic = is_geographic(crs)   # parsed (or refused) whichever grid is given
    if geotransform is not None:
        gt = _numbers("GEOTRANSFORM", geotransform, 6, "GDAL's six numbers (x0, dx, 0, y0, 0, "
                      "-dy)")
        g = grid_geometry(gt, rows, geographic)
        if not geographic and max(abs(gt[1]), abs(gt[5])) > MAX_CELL_SIZE:
            raise InputProblem("GEOTRANSFORM", f"cells of {max(abs(gt[1]), abs(gt[5])):g} m",
                               f"Give cell sizes in metres, at most {MAX_CELL_SIZE:g}")
        return g
    if cell_size is None:
        raise InputProblem("CELL_SIZE", "neither cell_size nor geotransform is given",
                           "Give cell_size in metres (e.g. 1.0 or (dx, dy)) or a GDAL "
                           "geotransform with its crs")
    sizes = (cell_size, cell_size) if np.ndim(cell_size) == 0 else cell_size
    dx, dy = _numbers("CELL_SIZE", sizes, 2, "one number or (dx, dy), metres", cell_size)
    if not (dx > 0 and dy > 0 and max(dx, dy) <= MAX_CELL_SIZE):
        raise InputProblem("CELL_SIZE", f"{cell_size} is not a positive cell size up to "
                           f"{MAX_CELL_SIZE:g} m", "Give the cell size in metres, > 0")
    return GridGeometry.projected(rows, dx, dy)


def _numbers(name, values, count, what, shown=None):
    """``values`` as ``count`` finite floats, else InputProblem naming ``name``."""
    try:
        items = list(values) if not isinstance(values, (str, bytes)) else None
    except TypeError:
        items = None
    if items is None or len(items) != count or not all(is_number(v) for v in items) or \
            not all(np.isfinite(float(v)) for v in items):
        raise InputProblem(name, f"{short(values if shown is None else shown)} is not {what}",
                           f"Give {count} finite number{'s' if count > 1 else ''}")
    return tuple(float(v) for v in items)


class ArraySource:
    """A DEM held in memory: ``read(r0, r1, c0, c1)`` gives heights as QGIS reads a band."""

    def __init__(self, z, geometry, nodata=None, scale=1.0, offset=0.0, z_factor=1.0):
        self.z = np.asarray(z)
        if self.z.ndim != 2 or min(self.z.shape) < 1:
            raise InputProblem("INPUT", f"the DEM is an array of shape {self.z.shape}",
                               "Give a 2-D array of heights (rows, columns)")
        self.rows, self.cols = self.z.shape
        self.geometry = geometry
        self.nodata, self.scale, self.offset = nodata, float(scale), float(offset)
        self.z_factor = float(z_factor)

    def read(self, r0, r1, c0, c1):
        return to_heights(self.z[r0:r1, c0:c1], self.nodata, self.scale, self.offset,
                          self.z_factor)


def absolute_source(path):
    """``path`` made absolute where it names a local file (a GDAL connection string, a
    /vsi path or a URL is kept as given)."""
    path = os.fspath(path) if isinstance(path, os.PathLike) else str(path)
    if not os.path.isabs(path) and os.path.exists(path):
        return os.path.abspath(path)
    return path


@raising()
def open_read_only(path, parameter, fix):
    """The GDAL dataset of ``path``, opened read-only; an InputProblem naming ``parameter``
    with ``fix`` where GDAL cannot read it."""
    from osgeo import gdal
    try:
        return gdal.Open(path, gdal.GA_ReadOnly)
    except RuntimeError as exc:
        raise InputProblem(parameter, f"GDAL cannot read '{path}' ({exc})", fix) from exc


def band_scaling(band):
    """(nodata, scale, offset) of a GDAL band as every face reads it (QGIS shows scaled
    values): no scale, or 0, is 1; no offset is 0."""
    scale, offset = band.GetScale(), band.GetOffset()
    return (band.GetNoDataValue(), 1.0 if scale in (None, 0) else float(scale),
            0.0 if offset is None else float(offset))


class LazyBand:
    """A band of a file GDAL reads, opened on first use (``_open`` sets ``_ds`` and
    ``_band``), so that its source pickles: a Dask worker opens its own copy and reads its
    own windows.  ``unreadable(exc, r0, r1)`` is the InputProblem of a failed read."""

    def __getstate__(self):
        state = dict(self.__dict__)
        state["_band"] = state["_ds"] = None
        return state

    def window(self, r0, r1, c0, c1):
        """The raw values of rows r0..r1 and columns c0..c1 (end exclusive)."""
        if self._band is None:
            self._open()
        with raising():
            try:
                a = self._band.ReadAsArray(c0, r0, c1 - c0, r1 - r0)
            except RuntimeError as exc:
                raise self.unreadable(exc, r0, r1) from exc
        if a is None:   # a GDAL whose array reads do not follow the mode set
            raise self.unreadable("GDAL returned no data", r0, r1)
        return a


class GdalSource(LazyBand):
    """A DEM band of a file GDAL reads, opened on first use (so that it pickles: a Dask
    worker opens its own copy and reads its own windows)."""

    def __init__(self, path, band=1, z_factor=1.0):
        # absolute: a Dask worker started in another folder opens the same file
        self.path, self.band_index, self.z_factor = absolute_source(path), int(band), float(
            z_factor)
        self._band = None
        with raising():
            ds = self._open()
            self.rows, self.cols = ds.RasterYSize, ds.RasterXSize
            gt = ds.GetGeoTransform(can_return_null=True)
            self.georeferenced = gt is not None
            self.geotransform = UNGEOREFERENCED if gt is None else tuple(gt)
            self.projection = ds.GetProjection() or ""
            srs = ds.GetSpatialRef()
        self.geometry = grid_geometry(self.geotransform, self.rows,
                                      srs is not None and bool(srs.IsGeographic()))

    def _open(self):
        ds = open_read_only(self.path, "INPUT", "Give a readable raster (a GeoTIFF, a VRT ...)")
        if not 1 <= self.band_index <= ds.RasterCount:
            raise InputProblem("BAND", f"band {self.band_index} does not exist",
                               f"Choose a band from 1 to {ds.RasterCount}")
        self._ds, self._band = ds, ds.GetRasterBand(self.band_index)
        self.nodata, self.scale, self.offset = band_scaling(self._band)
        return ds

    def unreadable(self, exc, r0, r1):
        return InputProblem("INPUT", f"GDAL cannot read rows {r0}-{r1 - 1} of '{self.path}' "
                            f"({exc}); the file is truncated or damaged",
                            "Restore the file or export it again (gdal_translate)")

    def read(self, r0, r1, c0, c1):
        return to_heights(self.window(r0, r1, c0, c1), self.nodata, self.scale, self.offset,
                          self.z_factor)


def _srs(wkt):
    from osgeo import osr
    srs = osr.SpatialReference()
    srs.ImportFromWkt(wkt)
    return srs


class AlbedoSource(LazyBand):
    """ALBEDO_RASTER from a file: band 1 read on the DEM's windows as QGIS reads it
    (algorithms/horizon.py AlbedoRaster): scale and offset, clipped to 0..1, NaN where the
    band is nodata or not finite; on exactly the DEM's grid (size, geotransform, CRS).
    Opened on first use, so that it pickles to a Dask worker."""

    def __init__(self, path, dem):
        self.path = str(path)
        self._band = None
        with raising():
            ds = self._open()
            gt = ds.GetGeoTransform(can_return_null=True)
            size, mine = (ds.RasterYSize, ds.RasterXSize), ds.GetSpatialRef()
        gt = UNGEOREFERENCED if gt is None else tuple(gt)
        fix = "Resample it onto the DEM (gdalwarp -te ... -tr ... or Raster > Align rasters)"
        if size != (dem.rows, dem.cols):
            raise InputProblem("ALBEDO_RASTER", f"the albedo raster is {size[1]} x "
                               f"{size[0]} cells, the DEM {dem.cols} x {dem.rows}; they "
                               "must share one grid", fix)
        theirs = getattr(dem, "geotransform", UNGEOREFERENCED)
        if not np.allclose(gt, theirs, rtol=1e-9, atol=0):
            raise InputProblem("ALBEDO_RASTER", f"the albedo raster's geotransform {gt} is not "
                               f"the DEM's {tuple(theirs)} (another place or cell size); a "
                               "reflectance applies only cell for cell", fix)
        wkt = getattr(dem, "projection", "")
        if mine is not None and wkt and not mine.IsSame(
                _srs(wkt), ["IGNORE_DATA_AXIS_TO_SRS_AXIS_MAPPING=YES"]):
            raise InputProblem("ALBEDO_RASTER", "the albedo raster is in another CRS than the "
                               "DEM; the same numbers in another CRS are another place",
                               "Reproject it onto the DEM's grid (gdalwarp)")

    def _open(self):
        ds = open_read_only(self.path, "ALBEDO_RASTER", "Save it as a GeoTIFF and try again")
        self._ds, self._band = ds, ds.GetRasterBand(1)
        self.nodata, self.scale, self.offset = band_scaling(self._band)
        return ds

    def unreadable(self, exc, r0, r1):
        return InputProblem("ALBEDO_RASTER", f"GDAL cannot read '{self.path}' ({exc}); the "
                            "file is truncated or damaged", "Restore it or export it again")

    def read(self, r0, r1, c0, c1):
        return to_albedo(self.window(r0, r1, c0, c1), self.nodata, self.scale, self.offset)


class RasterWriter:
    """A float32 GeoTIFF on the source's grid, written by windows into a temporary file
    beside ``path`` (core/run/outputs.py: removed on SIGTERM; a killed run's leftovers removed
    here first). The creation options are tried on a small raster before anything is
    computed. :meth:`finish` completes the temporary file, :meth:`commit` renames it onto
    ``path`` (an existing file there is replaced), :meth:`discard` deletes it (a failed or
    cancelled run leaves nothing). NaN and infinities are written as OUTPUT_NODATA."""

    @raising()
    def __init__(self, path, src, descriptions, creation_options=()):
        from osgeo import gdal
        check_destination(path)
        opts = list(creation_options)
        if not any(o.upper().startswith("COMPRESS") for o in opts):
            opts += ["COMPRESS=DEFLATE", "PREDICTOR=3"]
        if not any(o.upper().startswith("TILED") for o in opts):
            opts += ["TILED=YES"]
        if len(descriptions) * src.rows * src.cols * 4 > 3.5e9:
            opts += ["BIGTIFF=IF_SAFER"]
        driver = gdal.GetDriverByName("GTiff")
        self.path, self.ds, self.done, self.owner = path, None, False, None
        outputs.remove_stale_temporaries(path)
        self.token = secrets.token_hex(4)
        self.tmp_path = outputs.temporary_path(path, token=self.token)
        outputs.UNFINISHED.add(self)  # from here on a SIGTERM deletes this process's files
        try:
            problem = outputs.creation_problem(
                driver, opts, outputs.temporary_path(path, "-probe", self.token), src.rows,
                src.cols, len(descriptions), OUTPUT_NODATA)
            if problem is not None:
                raise InputProblem("CREATION_OPTIONS", f"GDAL's GTiff driver cannot write a "
                                   f"Float32 raster with '{'|'.join(opts)}' ({problem})",
                                   "Remove or correct the option (block sizes must be multiples "
                                   "of 16; JPEG holds only 8/12-bit bands: use COMPRESS=DEFLATE "
                                   "or LZW). Nothing was written")
            self.ds = driver.Create(self.tmp_path, src.cols, src.rows, len(descriptions),
                                    gdal.GDT_Float32, opts)
            self.ds.SetGeoTransform(getattr(src, "geotransform", UNGEOREFERENCED))
            if getattr(src, "projection", ""):
                self.ds.SetProjection(src.projection)
            for i, d in enumerate(descriptions):
                b = self.ds.GetRasterBand(i + 1)
                b.SetNoDataValue(OUTPUT_NODATA)
                b.SetDescription(d)
        except RuntimeError as exc:
            self.discard()
            raise OSError(f"cannot create '{path}' ({exc}). Check the folder, the free space "
                          "and the creation options") from None
        except BaseException:
            self.discard()
            raise

    def write(self, band, array, r0, c0):
        a = np.asarray(array, dtype=np.float32)
        a = np.where(np.isfinite(a), a, np.float32(OUTPUT_NODATA)).astype(np.float32)
        try:
            with raising():
                self.ds.GetRasterBand(band).WriteArray(a, c0, r0)
        except RuntimeError as exc:
            raise OSError(f"cannot write '{self.path}' ({exc}). Check the free space") from None

    def temporary_files(self):
        """This process's temporary files for the destination (the probe's included)."""
        return outputs.temporary_files(self.path, self.token) or [self.tmp_path]

    def finish(self):
        """Write the temporary file out and close it (a full disk raises OSError here)."""
        ds, self.ds = self.ds, None
        if ds is None:
            return
        with quiet() as gdal:
            gdal.ErrorReset()
            ds.FlushCache()
            failed = gdal.GetLastErrorType() >= gdal.CE_Failure
            message = gdal.GetLastErrorMsg()
            ds = None
            failed = failed or gdal.GetLastErrorType() >= gdal.CE_Failure
            message = message or gdal.GetLastErrorMsg()
        if failed:
            raise OSError(f"cannot write '{self.path}' ({message}). Check the free space")

    def commit(self):
        """Rename the finished temporary file onto the destination."""
        self.finish()
        os.replace(self.tmp_path, self.path)
        for leftover in (self.path + ".aux.xml",):
            if os.path.exists(leftover):
                os.remove(leftover)
        self.done = True
        outputs.UNFINISHED.remove(self)

    def discard(self):
        """Close and delete the temporary file; the destination keeps what it held."""
        if self.done:
            return
        ds, self.ds = self.ds, None
        if ds is not None:
            outputs.suppress_flush(ds)
            with quiet():
                ds = None
        for p in {self.tmp_path, self.tmp_path + ".aux.xml", *self.temporary_files()}:
            with contextlib.suppress(OSError):
                os.remove(p)
        self.done = True
        outputs.UNFINISHED.remove(self)


def check_destination(path):
    """An output path a file can be written to (the folder exists and takes files, the path
    is not a folder), else InputProblem naming OUTPUT."""
    directory = os.path.dirname(os.path.abspath(path))
    if os.path.isdir(path):
        raise InputProblem("OUTPUT", f"'{path}' is a folder",
                           f"Give a file name, e.g. {os.path.join(path, 'skyshade.tif')}")
    if not outputs.can_create_in(directory, path):
        raise InputProblem("OUTPUT", f"cannot write into '{directory}'",
                           "Choose a folder you can write to")
    if os.path.exists(path) and not os.access(path, os.W_OK):
        raise InputProblem("OUTPUT", f"'{path}' exists and cannot be overwritten",
                           "Choose another file name")
