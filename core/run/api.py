"""The Python API: SkyShade's algorithms on NumPy arrays and on raster files, without QGIS.

The functions are named after the Processing algorithms and take their parameters as
lower-case keywords (``SECTORS`` -> ``sectors``, ``SKY_VIEW`` -> ``sky_view``), with the
same defaults, the same rules and the same automatic settings (scene statistics, the
automatic radius and the far field, method §5 and §5.1), so that an array or a file gives
the numbers the QGIS algorithm writes for it::

    import skyshade
    r = skyshade.horizon(z, cell_size=1.0, sky_view=True)        # r.v, r.sky_view
    skyshade.horizon_file("dem.tif", "v.tif", sky_view="svf.tif")

Arrays: ``cell_size`` (metres, one number or (dx, dy)) or ``geotransform`` (GDAL's six
numbers) with ``crs`` (a geographic CRS gives metric cell sizes per row, method §1);
``nodata`` (a raw value; NaN is always nodata), ``scale`` and ``offset`` (heights = scale x
value + offset), ``z_factor``.  Results are float32, NaN where the DEM is nodata.
A bad parameter raises :class:`InputProblem` (a ValueError) naming it and the fix.
``progress(fraction)`` is called as the run advances; returning True cancels
(InterruptedError; a file run then leaves no output).

xarray DataArrays (``horizon``, ``multihillshade``, ``pointshade``; xarray is imported only
when one is given).  The grid comes from rioxarray's ``.rio`` accessor (transform, CRS,
nodata) where rioxarray is imported, else from regular ``x``/``y`` cell-centre coordinates
(``lat``/``lon`` dims without a CRS: WGS 84 degrees) and the ``spatial_ref`` coordinate's
``crs_wkt``; nodata from ``.rio.nodata`` or the ``_FillValue`` attribute, scale and offset
from ``scale_factor`` / ``add_offset`` (undecoded values); keywords given win.  One band
of rioxarray's (band, y, x) is taken as (y, x); a south-up array (``y`` ascending) is
computed north-up and returned in its own order.  The results are DataArrays on the
input's dims and coords (``spatial_ref`` and so ``.rio.crs`` carry over), float32, NaN at
nodata, ``attrs["long_name"]`` saying what they hold (the DEM's own attrs, such as units or
``_FillValue``, would be wrong for V); ``horizon`` returns the same :class:`HorizonResult`
with DataArray fields, ``horizons`` on an ``azimuth`` dim (degrees), ``horizons_grass`` on a ``direction`` dim
(degrees counter-clockwise from east).  A Dask-backed
DataArray gives Dask-backed results, computed lazily: one chunk per tile of the run's
plan, whose task reads the tile's window with the plan's halo (the far field's near
radius) from the input's graph, so ``.compute()`` runs tile by tile; the scene's
statistics and the far field's coarse pyramid are read from the data once, when the
function is called.  The outputs of one call share their tiles' tasks: compute them
together (``dask.compute(r.v, r.sky_view)``) to run each tile once.  ``progress`` is not
called for lazy results (use Dask's progress bar).  The numbers are those of the same
array as NumPy (tests/test_api_xarray.py)::

    import rioxarray
    dem = rioxarray.open_rasterio("dem.tif", chunks={"x": 2048, "y": 2048})
    r = skyshade.horizon(dem, sky_view=True)              # lazy: planned, not computed
    v, svf = dask.compute(r.v, r.sky_view)                # tile by tile
    v.rio.to_raster("v.tif")
"""
import os
from typing import NamedTuple, Optional

import numpy as np

from . import dataarrays, jobs, outputs, parameters
from ..horizon import grass_horizons
from .jobs import run_in_memory, run_tiles
from .planning import InputProblem
from .rasters import (MAX_CELL_SIZE, AlbedoSource, ArraySource, GdalSource, RasterWriter,
                      albedo_problem, check_destination, grid_for)  # noqa: F401

__all__ = ["horizon", "multihillshade", "pointshade", "horizon_file", "multihillshade_file",
           "pointshade_file", "HorizonResult", "InputProblem", "grid_for"]


class _HorizonFields(NamedTuple):
    v: np.ndarray
    sky_view: Optional[np.ndarray]
    horizons: Optional[np.ndarray]
    log: str


class HorizonResult(_HorizonFields):
    """Outputs of :func:`horizon`: ``v`` (rows, cols; (3, rows, cols) under a coloured
    sky), ``sky_view`` (rows, cols) or None, ``horizons`` (sectors, rows, cols, degrees;
    band i at azimuth (i + 1/2) 360 / sectors) or None, and ``log``: the run's plan in
    words (radius, far field, tiles).  ``positive_openness`` and ``negative_openness``
    (rows, cols, degrees) and ``sky_view_cosine`` (rows, cols: the cosine-weighted sky-view
    factor of a horizontal surface) or None are attributes beside the four fields (a result
    still unpacks into v, sky_view, horizons, log), and ``horizons_grass`` (directions,
    rows, cols: r.horizon's horizon heights in radians, direction k at k x horizon_step
    degrees counter-clockwise from east; core/horizon/grass_horizons.py) or None."""

    def __new__(cls, v, sky_view, horizons, log, positive_openness=None,
                negative_openness=None, sky_view_cosine=None, horizons_grass=None):
        self = super().__new__(cls, v, sky_view, horizons, log)
        self.positive_openness = positive_openness
        self.negative_openness = negative_openness
        self.sky_view_cosine = sky_view_cosine
        self.horizons_grass = horizons_grass
        return self


#: the API's keyword defaults, QGIS's (core/run/parameters.py)
_H, _M, _P = (parameters.defaults(a) for a in ("horizon", "multihillshade", "pointshade"))


def _heights_array(dem):
    """The DEM as a 2-D numeric array; a masked array's mask taken as nodata (NaN)."""
    if np.ma.isMaskedArray(dem):
        dem = np.ma.filled(np.ma.asarray(dem).astype(np.float64), np.nan)
    try:
        z = np.asarray(dem)
    except (TypeError, ValueError) as exc:
        raise InputProblem("INPUT", f"the DEM is not an array of numbers ({exc})",
                           "Give a 2-D array of heights (rows, columns)") from None
    if z.ndim != 2 or min(z.shape) < 1:
        raise InputProblem("INPUT", f"the DEM is an array of shape {z.shape}",
                           "Give a 2-D array of heights (rows, columns)")
    if not (np.issubdtype(z.dtype, np.number) or z.dtype == bool) or \
            np.issubdtype(z.dtype, np.complexfloating):
        raise InputProblem("INPUT", f"the DEM's values are of type {z.dtype}",
                           "Give heights as numbers (float or integer)")
    return z


def _array_source(dem, cell_size, geotransform, crs, nodata, scale, offset, z_factor):
    problem = parameters.z_factor_problem(float(z_factor))
    if problem:
        raise problem
    z = _heights_array(dem)
    g = grid_for(z.shape, cell_size, geotransform, crs)
    return ArraySource(z, g, nodata, scale, offset, z_factor)


def horizon(dem, cell_size=None, geotransform=None, crs=None, *, nodata=None, scale=None,
            offset=None, z_factor=1.0, sectors=_H["sectors"], sky=_H["sky"],
            sector_value=_H["sector_value"], radius=_H["radius"], albedo=_H["albedo"],
            interreflection=_H["interreflection"], tolerance=_H["tolerance"],
            shadow_weight=_H["shadow_weight"], shadow_azimuth=_H["shadow_azimuth"],
            shadow_altitude=_H["shadow_altitude"], sky_view=False, horizons=False,
            positive_openness=False, negative_openness=False, tile_size=_H["tile_size"],
            albedo_raster=None, progress=None, sky_view_cosine=False, horizons_grass=False,
            horizon_step=_H["horizon_step"], horizon_basename=_H["horizon_basename"]):
    """Diffuse sky shade by the horizon technique (skyshade:horizon; method §2-§5).

    dem: 2-D heights (a NumPy array or an xarray DataArray); sectors: azimuth sectors
    4..1024 (48); sky: SKY's text ('uniform', 'overcast', spots, colours: a coloured sky
    gives a 3-band v); sector_value: 0 centre ray, 1 mean / 2 maximum of 4 sub-rays;
    radius: metres, 0 = automatic (far field beyond the full-resolution window), > 0 a
    hard cut; albedo: 0..1 or an array on the DEM's grid (ALBEDO_RASTER); interreflection:
    Stewart and Langer; tolerance: V units (0.002); shadow_*: the point shadow (weight 0 =
    off, azimuth and altitude in degrees); sky_view, horizons, positive_openness,
    negative_openness: also return those outputs; tile_size: cells (1024, 0 = one);
    albedo_raster: reflectances on the DEM's grid (an array; the same as an array albedo);
    sky_view_cosine: also return the cosine-weighted sky-view factor of a horizontal
    surface (method §2.2); horizons_grass: also return the horizons of r.horizon's
    directions every ``horizon_step`` degrees (radians; ``horizon_basename`` names them
    only in files: :func:`horizon_file`).
    Returns a :class:`HorizonResult` (its fields DataArrays for a DataArray).
    """
    parameters.arguments("horizon", locals())
    if albedo_raster is not None:
        albedo = albedo_raster
    s = jobs.horizon_settings(sectors=sectors, sector_value=sector_value, radius=radius,
                              albedo=1.0 if np.ndim(albedo) else albedo,
                              interreflection=interreflection, tolerance=tolerance,
                              shadow_weight=shadow_weight, shadow_azimuth=shadow_azimuth,
                              shadow_altitude=shadow_altitude, tile_size=tile_size, sky=sky,
                              sky_view=sky_view, horizons=horizons,
                              positive_openness=positive_openness,
                              negative_openness=negative_openness,
                              sky_view_cosine=sky_view_cosine, horizons_grass=horizons_grass,
                              horizon_step=horizon_step, horizon_basename=horizon_basename)
    out, job = _outputs("horizon", dem, _grid_args(**locals()), s, progress,
                        albedo if np.ndim(albedo) else None)

    def one(name, wanted=True):
        return out[name][0] if wanted else None
    return HorizonResult(_bands(out["v"]), one("sky_view", sky_view),
                         out["horizons"] if horizons else None, job.log(),
                         one("positive_openness", positive_openness),
                         one("negative_openness", negative_openness),
                         one("sky_view_cosine", sky_view_cosine),
                         out["horizons_grass"] if horizons_grass else None)


def _bands(a):
    """A one-band output as (rows, cols), a coloured sky's as (3, rows, cols)."""
    return a[0] if a.shape[0] == 1 else a


def _grid_args(*, cell_size, geotransform, crs, nodata, scale, offset, z_factor, **_):
    return dict(cell_size=cell_size, geotransform=geotransform, crs=crs, nodata=nodata,
                scale=scale, offset=offset, z_factor=z_factor)


def _outputs(algorithm, dem, grid, settings, progress, albedo=None):
    """({name: float32 (bands, rows, cols)}, job) of a run in this process; for a DataArray
    ({name: DataArray}, job), lazy where it is Dask-backed (core/run/dataarrays.py)."""
    if dataarrays.is_dataarray(dem):
        return dataarrays.run(algorithm, dem, grid, settings, progress, albedo)
    grid = dict(grid, scale=1.0 if grid["scale"] is None else grid["scale"],
                offset=0.0 if grid["offset"] is None else grid["offset"])
    src = _array_source(dem, **grid)
    if albedo is not None:
        problem = albedo_problem(albedo)
        if problem:
            raise problem
        albedo = np.asarray(albedo, dtype=np.float64)
        if albedo.shape != (src.rows, src.cols):
            raise InputProblem("ALBEDO_RASTER", f"the albedo array is {albedo.shape}, the DEM "
                               f"{(src.rows, src.cols)}", "Give reflectances on the DEM's grid")
    job = jobs.plan_job(algorithm, src, settings)
    return run_in_memory(job, src, progress, albedo), job


def pointshade(dem, cell_size=None, geotransform=None, crs=None, *, nodata=None, scale=None,
               offset=None, z_factor=1.0, azimuth=_P["azimuth"], altitude=_P["altitude"],
               shadow_darkening=_P["shadow_darkening"], radius=_P["radius"],
               tile_size=_P["tile_size"], progress=None):
    """Hillshade with cast shadows (skyshade:pointshade; method §8): azimuth and altitude of
    the light in degrees (315, 45), shadow_darkening 0..1 (the paper's 0.2), radius metres
    (0 = automatic, exact: relief / tan(altitude)). Returns the float32 shade (a DataArray
    for a DataArray)."""
    parameters.arguments("pointshade", locals())
    s = jobs.pointshade_settings(azimuth=azimuth, altitude=altitude,
                                 shadow_darkening=shadow_darkening, radius=radius,
                                 tile_size=tile_size)
    return _outputs("pointshade", dem, _grid_args(**locals()), s, progress)[0]["v"][0]


def multihillshade(dem, cell_size=None, geotransform=None, crs=None, *, nodata=None,
                   scale=None, offset=None, z_factor=1.0, samples=_M["samples"], sky=_M["sky"],
                   shadows=_M["shadows"], shadow_weight=_M["shadow_weight"],
                   shadow_azimuth=_M["shadow_azimuth"], shadow_altitude=_M["shadow_altitude"],
                   radius=_M["radius"], tile_size=_M["tile_size"], progress=None):
    """Diffuse sky shade by the multi-hillshade technique (skyshade:multihillshade; method
    §7): samples (m - 1)^2 point sources (121), sky: SKY's text (a coloured sky gives 3
    bands), shadows: cast shadows of every source, shadow_*: the point shadow, radius
    metres (0 = automatic). Returns the float32 V2 (a DataArray for a DataArray)."""
    parameters.arguments("multihillshade", locals())
    s = jobs.multihillshade_settings(samples=samples, shadows=shadows, radius=radius,
                                     shadow_weight=shadow_weight, shadow_azimuth=shadow_azimuth,
                                     shadow_altitude=shadow_altitude, tile_size=tile_size,
                                     sky=sky)
    return _bands(_outputs("multihillshade", dem, _grid_args(**locals()), s, progress)[0]["v"])


# -- files -------------------------------------------------------------------------------

def _file_job(algorithm, src_path, band, z_factor, settings):
    problem = parameters.z_factor_problem(float(z_factor))
    if problem:
        raise problem
    src = GdalSource(src_path, band, z_factor)
    return src, jobs.plan_job(algorithm, src, settings)


def open_writers(job, src, paths, creation_options=()):
    """{name: RasterWriter} for the outputs given a path (the others are not made), once
    every output is checked against the input and the others (:func:`check_outputs`)."""
    wanted = {name: paths[name] for name, _ in job.outputs if paths.get(name)}
    folders = {name: folder_files(job, wanted[name]) for name in FOLDER_OUTPUTS
               if name in wanted}
    check_outputs(wanted, src.path, folders)
    writers = {}
    try:
        for name, descriptions in job.outputs:
            if name in folders:
                writers[name] = grass_horizons.open_folder(
                    wanted[name], [os.path.basename(f) for f in folders[name]],
                    lambda path, k, d=descriptions: RasterWriter(path, src, [d[k]],
                                                                 creation_options))
            elif name in wanted:
                writers[name] = RasterWriter(wanted[name], src, descriptions, creation_options)
    except BaseException:
        for w in writers.values():
            w.discard()
        raise
    return writers


#: The outputs' parameter names, as in QGIS (the CLI's options: --sky-view, --horizons)
OUTPUT_NAMES = {"v": "OUTPUT", "sky_view": "SKY_VIEW", "horizons": "HORIZONS"}
#: the outputs that are a folder of files (one GeoTIFF per direction)
FOLDER_OUTPUTS = ("horizons_grass",)


def folder_files(job, folder):
    """The files HORIZONS_GRASS writes in ``folder`` (its settings' step and basename)."""
    s = job.settings
    return [os.path.join(folder, n)
            for n in grass_horizons.file_names(s["horizon_basename"], s["horizon_step"])]


def check_folder(folder, name="HORIZONS_GRASS"):
    """Refuse (InputProblem naming it) a folder output that cannot be written."""
    why = grass_horizons.folder_problem(str(folder))
    if why is not None:
        raise InputProblem(name, why, "Give a folder you can write to (it is created if "
                           "missing, in a folder that exists)")


def check_outputs(paths, src_path, folders=None):
    """Refuse (InputProblem) outputs that would overwrite what the run reads or each other,
    as the QGIS algorithms do (core/run/outputs.py): each of ``paths`` ({name: path}) with its
    .aux.xml against the input and every file GDAL reads for it (a VRT's sources; links
    resolved), and against the other outputs; then each one's folder and format.
    ``folders``: {name: [files]} of the outputs that are folders (their ``paths`` entry the
    folder), each file checked as a raster output's."""
    folders = folders or {}
    reads = [("INPUT", f) for f in outputs.gdal_file_list(str(src_path))]

    def written(name, path):
        if name in folders:
            return [w for f in folders[name] for w in (f, f + ".aux.xml")]
        return [path, path + ".aux.xml"]
    for name, path in paths.items():
        if name in folders:
            check_folder(path, OUTPUT_NAMES.get(name, name.upper()))
        else:
            check_output(path, src_path, OUTPUT_NAMES.get(name, name.upper()))
    for name, path in paths.items():
        param = OUTPUT_NAMES.get(name, name.upper())
        mine = written(name, path)
        hit = outputs.input_collision(mine, reads)
        if hit:
            w, read, _ = hit
            what = ("the output path is the input raster itself" if w == path and
                    outputs.same_file(read, src_path) else
                    f"writing '{os.path.basename(w)}' would overwrite '{read}'")
            raise InputProblem(param, f"{what}, which the run reads as INPUT",
                               "Choose another file name; SkyShade never modifies its input")
        others = [(OUTPUT_NAMES.get(n, n.upper()), written(n, p))
                  for n, p in paths.items() if n != name]
        hit = outputs.output_collision(mine, others)
        if hit:
            raise InputProblem(param, f"{param} and {hit[2]} would both write the same file "
                               f"'{hit[1]}'", "Give each output its own file name")
        if name not in folders:
            check_destination(path)


def check_output(path, src_path, name="OUTPUT"):
    if os.path.isdir(path):
        raise InputProblem(name, f"'{path}' is a folder",
                           f"Give a file name, e.g. {os.path.join(path, 'skyshade.tif')}")
    ext = os.path.splitext(path)[1].lower()
    if ext not in (".tif", ".tiff"):
        raise InputProblem(name, f"SkyShade writes GeoTIFF tile by tile, not '{ext}'",
                           "Save as .tif (GeoTIFF; COG: gdal_translate -of COG afterwards)")
    if outputs.same_file(path, src_path):
        raise InputProblem(name, "the output would overwrite the input DEM",
                           "Choose another file name")


def write_run(job, writers, run):
    """Run ``run(deliver)``, writing each tile's cores; rename every output at the end,
    delete them all on any failure or cancel."""
    written = set()

    def deliver(t, outputs):
        if (t.wr0, t.wc0) in written:   # a tile recomputed elsewhere: written once
            return
        for name, bands in outputs.items():
            if name in writers:
                for band, a in bands:
                    writers[name].write(band, a, t.wr0, t.wc0)
        written.add((t.wr0, t.wc0))
    try:
        run(deliver)
        if len(written) != len(job.plan.tiles):
            raise RuntimeError(f"{len(job.plan.tiles) - len(written)} tile(s) missing")
        for w in writers.values():   # every file complete (a full disk fails here) ...
            w.finish()
    except BaseException:
        for w in writers.values():
            w.discard()
        raise
    with outputs.UNFINISHED.deferred():   # ... before any is renamed onto its destination,
        for w in writers.values():          # a SIGTERM answered after the last
            w.commit()


def horizon_file(src_path, dst_path, *, sky_view=None, horizons=None, positive_openness=None,
                 negative_openness=None, sky_view_cosine=None, horizons_grass=None,
                 albedo_raster=None, band=1, z_factor=1.0,
                 creation_options=(), progress=None, executor=None, **settings):
    """skyshade:horizon from a raster file to GeoTIFF(s), tile by tile (each window read
    with the far field's halo, the pyramid read once in bands): ``dst_path`` V (None: not
    written, when another output is given), ``sky_view`` / ``horizons`` /
    ``positive_openness`` / ``negative_openness`` / ``sky_view_cosine`` optional paths,
    ``horizons_grass`` an optional folder (created if missing) of r.horizon's maps,
    ``<horizon_basename>_<angle>.tif`` every ``horizon_step`` degrees, ``albedo_raster`` a
    reflectance raster on the DEM's grid (overrides ``albedo``), the other keywords as
    :func:`horizon` (albedo a number). Written under temporary names, renamed when the run
    succeeds: an existing file at a destination is then replaced (a failed or cancelled run
    leaves it as it was). Refused (InputProblem): a destination that is a file the run reads
    (the DEM, a VRT's source, through links) or that another output writes. ``executor``: a
    :class:`skyshade.cluster.DaskExecutor` (None: this process). Returns the run's log."""
    parameters.arguments("horizon", dict(settings, band=band, z_factor=z_factor))
    paths = {"v": dst_path, "sky_view": sky_view, "horizons": horizons,
             "positive_openness": positive_openness, "negative_openness": negative_openness,
             "sky_view_cosine": sky_view_cosine, "horizons_grass": horizons_grass}
    s = jobs.horizon_settings(**{k: bool(p) for k, p in paths.items()}, **settings)
    src, job = _file_job("horizon", src_path, band, z_factor, s)
    albedo = AlbedoSource(albedo_raster, src) if albedo_raster else None
    return _run_file(job, src, paths, creation_options, progress, executor, albedo)


def pointshade_file(src_path, dst_path, *, band=1, z_factor=1.0, creation_options=(),
                    progress=None, executor=None, **settings):
    """skyshade:pointshade from a raster file to a GeoTIFF (keywords as :func:`pointshade`;
    an existing file at ``dst_path`` is replaced, as by :func:`horizon_file`)."""
    parameters.arguments("pointshade", dict(settings, band=band, z_factor=z_factor))
    src, job = _file_job("pointshade", src_path, band, z_factor,
                         jobs.pointshade_settings(**settings))
    return _run_file(job, src, {"v": dst_path}, creation_options, progress, executor)


def multihillshade_file(src_path, dst_path, *, band=1, z_factor=1.0, creation_options=(),
                        progress=None, executor=None, **settings):
    """skyshade:multihillshade from a raster file to a GeoTIFF (keywords as
    :func:`multihillshade`; an existing file at ``dst_path`` is replaced, as by
    :func:`horizon_file`)."""
    parameters.arguments("multihillshade", dict(settings, band=band, z_factor=z_factor))
    src, job = _file_job("multihillshade", src_path, band, z_factor,
                         jobs.multihillshade_settings(**settings))
    return _run_file(job, src, {"v": dst_path}, creation_options, progress, executor)


def _run_file(job, src, paths, creation_options, progress, executor, albedo=None):
    writers = open_writers(job, src, paths, creation_options)
    if executor is None:
        write_run(job, writers, lambda deliver: run_tiles(job, src, deliver, progress, albedo))
    else:
        write_run(job, writers, lambda deliver: executor.run(job, src, deliver, progress,
                                                             albedo))
    return job.log()
