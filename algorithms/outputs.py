"""A run's output files in QGIS: their paths checked before anything is computed (the
folder, the format, no output on an input or on another output), the float32 rasters
written tile by tile under a temporary name (:class:`OutputRaster`), and text files written
whole (:func:`write_text_safely`).  The rules are core/run/outputs.py's, every face's.
"""
import contextlib
import os
import secrets
import sys

import numpy as np
from osgeo import gdal
from qgis.core import (
    QgsProcessingException,
    QgsProcessingParameterFileDestination,
    QgsProcessingParameterRasterDestination,
    QgsProcessingParameterRasterLayer,
)

from ..core.gdal_errors import raising
from ..core.run.outputs import (UNFINISHED, can_create_in, creation_problem, gdal_errors_quiet,
                                gdal_file_list, input_collision, output_collision,
                                remove_stale_temporaries, suppress_flush, temporary_files,
                                temporary_path, written_paths)
from .gdal_utils import writable_driver, writable_raster_extensions
from .i18n import tr
from .qgis_parameters import CREATION_OPTIONS, OUTPUT, fail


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


def check_output_path(alg, parameters, context, name=OUTPUT):
    """(ok, message) for one destination parameter, checked before anything is computed.

    Refused: a folder that is missing, not writable or not a folder; a file that cannot be
    overwritten; a format that cannot be written; and any file the output writes (the
    raster, its .qml, its .aux.xml) that is a file the run reads (INPUT, ALBEDO_RASTER) or
    a file another output of the same run writes.
    """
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
    if raster and writable_driver(ext) is None:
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
        driver = writable_driver(ext.lower())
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
