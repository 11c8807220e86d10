"""The Python API on (rio)xarray DataArrays (method §1, §4.6, §5.1 and §6).

A DataArray says where its cells lie: rioxarray's ``.rio`` accessor (transform, CRS,
nodata) where rioxarray is imported, else regular ``x``/``y`` coordinates (cell centres),
and ``_FillValue`` / ``scale_factor`` / ``add_offset`` attributes; a south-up array
(``y`` ascending) is computed north-up and given back in its own order.  A NumPy-backed
DataArray runs as an array does; a Dask-backed one gives Dask-backed results, one chunk per
tile of the run's plan: each chunk's task reads its tile's window (core + the plan's halo)
from the input's graph and computes its core cells with the same core call as a run in one
process (core/run/jobs.py), so that ``.compute()`` runs tile by tile and gives the same numbers.
The scene's statistics and, with the far field, its coarse pyramid are read from the data
once, when the function is called (as core/run/api.py and cluster.py do).

xarray and Dask are imported only when a DataArray is given: the API works without them.
"""
import secrets
import sys
from dataclasses import dataclass

import numpy as np

from . import jobs, parameters
from .planning import InputProblem
from .rasters import albedo_problem, grid_for, to_heights


#: dims taken as degrees of latitude and longitude (WGS 84) where no CRS is given
LATLON_DIMS = (("lat", "lon"), ("latitude", "longitude"))
X_DIMS, Y_DIMS = ("x", "lon", "longitude"), ("y", "lat", "latitude")


def is_dataarray(obj):
    """Whether ``obj`` is an xarray.DataArray (False, without importing it, where xarray is
    not imported: then no DataArray exists)."""
    xr = sys.modules.get("xarray")
    return xr is not None and isinstance(obj, xr.DataArray)


@dataclass
class Grid:
    """A DataArray's raster: ``z`` its 2-D data north-up (NumPy or Dask), the GDAL
    ``geotransform`` and ``crs`` (or None: ``cell_size`` given), ``nodata``, ``scale``,
    ``offset``, ``flipped`` (the input is south-up) and ``template`` (its 2-D DataArray,
    whose dims and coords the results take)."""
    z: object
    geotransform: object
    crs: object
    nodata: object
    scale: float
    offset: float
    flipped: bool
    template: object

    @property
    def lazy(self):
        return _is_dask(self.z)


def _is_dask(a):
    d = sys.modules.get("dask.array")
    return d is not None and isinstance(a, d.Array)


def _two_d(da):
    if da.ndim == 3 and da.shape[0] == 1:
        da = da.isel({da.dims[0]: 0}, drop=True)   # rioxarray's (band, y, x) of one band
    if da.ndim != 2 or min(da.shape) < 1:
        raise InputProblem("INPUT", f"the DataArray has dims {da.dims} and shape {da.shape}",
                           "Give a 2-D array of heights (y, x), e.g. da.sel(band=1)")
    if da.dims[0] in X_DIMS or da.dims[1] in Y_DIMS:
        raise InputProblem("INPUT", f"the DataArray's dims are {da.dims}: rows must be y",
                           f"Give it as (y, x): da.transpose{da.dims[::-1]}")
    return da


def _coords_transform(da):
    """GDAL geotransform from regular cell-centre coordinates of the two dims, or None."""
    ydim, xdim = da.dims
    if xdim not in da.coords or ydim not in da.coords:
        return None
    x, y = (np.asarray(da.coords[d].values, dtype=np.float64) for d in (xdim, ydim))
    if x.size < 2 or y.size < 2:
        return None
    dx, dy = np.diff(x), np.diff(y)
    for d, name in ((dx, xdim), (dy, ydim)):
        if not np.allclose(d, d[0], rtol=1e-6, atol=0):
            raise InputProblem("INPUT", f"the '{name}' coordinates are not evenly spaced",
                               "Give a regular grid (resample it first, e.g. rioxarray's "
                               "reproject) or a geotransform")
    dx, dy = (float(x[-1] - x[0]) / (x.size - 1), float(y[-1] - y[0]) / (y.size - 1))
    return (float(x[0]) - dx / 2, dx, 0.0, float(y[0]) - dy / 2, 0.0, dy)


def _rio(da):
    try:
        return da.rio   # registered by `import rioxarray`
    except AttributeError:
        return None


def _georeferencing(da):
    """(geotransform or None, crs or None) of a 2-D DataArray: rioxarray's where it has
    coordinates or a GeoTransform to read, else the coordinates' and the attributes'."""
    rio = _rio(da)
    ref = da.coords.get("spatial_ref")
    has_gt = ref is not None and "GeoTransform" in ref.attrs
    gt = _coords_transform(da)
    crs = None
    if rio is not None:
        if gt is not None or has_gt:
            gt = tuple(rio.transform().to_gdal())
        crs = rio.crs.to_wkt() if rio.crs is not None else None
    if crs is None:
        attrs = dict(ref.attrs) if ref is not None else {}
        crs = attrs.get("crs_wkt") or attrs.get("spatial_ref") or da.attrs.get("crs")
    if crs is None and gt is not None and tuple(da.dims) in LATLON_DIMS:
        crs = "EPSG:4326"   # CF's latitude/longitude in degrees
    return gt, crs


def _nodata(da):
    rio = _rio(da)
    if rio is not None and rio.nodata is not None:
        return float(rio.nodata)
    for key in ("_FillValue", "nodata", "missing_value"):
        if key in da.attrs:
            return float(np.asarray(da.attrs[key]).ravel()[0])
    return None


def describe(dem, cell_size, geotransform, crs, nodata, scale, offset):
    """The :class:`Grid` of a DataArray; the keywords given (not None) win over what the
    DataArray says."""
    da = _two_d(dem)
    gt, found_crs = (None, None) if cell_size is not None else _georeferencing(da)
    gt = geotransform if geotransform is not None else gt
    crs = crs if crs is not None else found_crs
    if cell_size is None and gt is None:
        raise InputProblem("CELL_SIZE", "the DataArray has no regular x/y coordinates and "
                           "neither cell_size nor geotransform is given",
                           "Give cell_size in metres, a geotransform and crs, or x/y "
                           "coordinates (rioxarray: da.rio.write_transform)")
    z, flipped = da.data, False
    if gt is not None and float(gt[5]) > 0:   # south-up: computed north-up, given back
        gt = (gt[0], gt[1], gt[2], gt[3] + gt[5] * da.shape[0], gt[4], -gt[5])
        z, flipped = z[::-1], True
    scale = float(da.attrs.get("scale_factor", 1.0)) if scale is None else float(scale)
    offset = float(da.attrs.get("add_offset", 0.0)) if offset is None else float(offset)
    return Grid(z, gt, crs, _nodata(da) if nodata is None else nodata, scale, offset, flipped,
                da)


class WindowSource:
    """A 2-D NumPy or Dask array read in windows as QGIS reads a band (a Dask window is
    computed when read: the scene's statistics and the pyramid, once per run)."""

    def __init__(self, z, geometry, nodata, scale, offset, z_factor):
        self.z, self.geometry = z, geometry
        self.rows, self.cols = z.shape
        self.decode = (nodata, float(scale), float(offset), float(z_factor))

    def read(self, r0, r1, c0, c1):
        return to_heights(np.asarray(self.z[r0:r1, c0:c1]), *self.decode)


def tile_task(job, tile, window, decode, pyramid, albedo):
    """One chunk of every output: ``window`` (the tile's raw cells, core + halo) decoded and
    computed; {(name, band): float32 core cells}."""
    z = to_heights(np.asarray(window), *decode)
    rho = None if albedo is None else np.clip(np.asarray(albedo, dtype=np.float64), 0, 1)
    out = jobs.compute_tile(job, tile, z, pyramid, None, rho)
    return {(name, band): np.asarray(a, dtype=np.float32)
            for name, bands in out.items() for band, a in bands}


def lazy_outputs(job, src, albedo=None):
    """{name: Dask array (bands, rows, cols) float32}, one chunk per tile of ``job``; the
    pyramid (far field) is made now, from the data, and shared by every chunk's task."""
    import dask
    import dask.array as darr
    token = secrets.token_hex(4)
    # held whole (the tasks then never read the source array outside their chunk's window)
    pyramid = jobs.make_pyramid(job, src.read, hold_first=True)
    shared = [dask.delayed(x, name=f"skyshade-{what}-{token}") if x is not None else None
              for what, x in (("job", job), ("pyramid", pyramid))]
    rows = {}
    for i, t in enumerate(job.plan.tiles):
        rho = None if albedo is None else albedo[t.wr0:t.wr1, t.wc0:t.wc1]
        res = dask.delayed(tile_task, pure=True)(
            shared[0], t, src.z[t.r0:t.r1, t.c0:t.c1], src.decode, shared[1], rho,
            dask_key_name=f"skyshade-tile-{token}-{i}")
        rows.setdefault(t.wr0, []).append((t, res))
    out = {}
    for name, descriptions in job.outputs:
        bands = [darr.block([[darr.from_delayed(res[(name, b)], (t.wr1 - t.wr0, t.wc1 - t.wc0),
                                                dtype=np.float32) for t, res in row]
                             for row in rows.values()])
                 for b in range(1, len(descriptions) + 1)]
        out[name] = darr.stack(bands)
    return out


def run(algorithm, dem, grid_args, settings, progress=None, albedo=None):
    """({name: DataArray (bands, y, x)}, job) of an API function on a DataArray."""
    problem = parameters.z_factor_problem(float(grid_args["z_factor"]))
    if problem:
        raise problem
    g = describe(dem, **{k: v for k, v in grid_args.items() if k != "z_factor"})
    geometry = grid_for(g.z.shape, grid_args["cell_size"], g.geotransform, g.crs)
    src = WindowSource(g.z, geometry, g.nodata, g.scale, g.offset, grid_args["z_factor"])
    albedo = _albedo(albedo, g, src)
    job = jobs.plan_job(algorithm, src, settings)
    out = (lazy_outputs(job, src, albedo) if g.lazy
           else jobs.run_in_memory(job, src, progress, albedo))
    return {name: _wrap(g, out[name][:, ::-1] if g.flipped else out[name], name, d, settings)
            for name, d in job.outputs}, job


def _albedo(albedo, g, src):
    if albedo is None:
        return None
    a = albedo.data if is_dataarray(albedo) else albedo
    a = a if _is_dask(a) else np.asarray(a, dtype=np.float64)
    if not _is_dask(a):
        problem = albedo_problem(a)
        if problem:
            raise problem
    if tuple(a.shape) != (src.rows, src.cols):
        raise InputProblem("ALBEDO_RASTER", f"the albedo array is {tuple(a.shape)}, the DEM "
                           f"{(src.rows, src.cols)}", "Give reflectances on the DEM's grid")
    return a[::-1] if g.flipped else a


def _wrap(g, a, name, descriptions, settings):
    """A (bands, y, x) result as a DataArray on the input's dims and coords; horizons get
    an ``azimuth`` coordinate (degrees, band i at (i + 1/2) 360 / sectors), the GRASS
    horizons a ``direction`` one (degrees counter-clockwise from east)."""
    import xarray as xr
    t = g.template
    lead = {"horizons": "azimuth", "horizons_grass": "direction"}.get(name, "band")
    coords = dict(t.coords)
    if name == "horizons_grass":   # r.horizon's: degrees counter-clockwise from east
        from ..horizon.grass_horizons import angles
        coords["direction"] = angles(settings["horizon_step"])
    if name == "horizons":
        n, tables = settings["sectors"], settings.get("tables")
        coords["azimuth"] = ([(i + 0.5) * 360.0 / n for i in range(n)] if tables is None
                             else [float(np.degrees(a)) for a in tables.azimuths])
    attrs = {"long_name": descriptions[0] if len(descriptions) == 1 else name}
    if "grid_mapping" in t.attrs:
        attrs["grid_mapping"] = t.attrs["grid_mapping"]
    return xr.DataArray(a, dims=(lead,) + tuple(t.dims), coords=coords, attrs=attrs, name=name)

