"""The Python API on xarray DataArrays (core/run/dataarrays.py): the grid read from the
coordinates or rioxarray's accessor, results on the input's coords, and a Dask-backed
DataArray computed lazily tile by tile (the plan's halo, the far field's pyramid made once)
with the numbers of the NumPy path."""
import numpy as np
import pytest

from conftest import DELFT
from skyshade.core.run import api
from skyshade.core.run.planning import InputProblem

xr = pytest.importorskip("xarray")

GT = (1000.0, 2.0, 0.0, 5000.0, 0.0, -2.0)


def _dem(n=200, m=180, seed=1):
    rng = np.random.default_rng(seed)
    return rng.normal(size=(n, m)).cumsum(0).cumsum(1) * 0.5


def _da(z, gt=GT, **attrs):
    rows, cols = z.shape
    x = gt[0] + gt[1] * (np.arange(cols) + 0.5)
    y = gt[3] + gt[5] * (np.arange(rows) + 0.5)
    return xr.DataArray(z, dims=("y", "x"), coords=dict(x=x, y=y), attrs=attrs)


def _equal(a, b):
    np.testing.assert_array_equal(np.asarray(a), np.asarray(b))


def test_coordinates_give_the_grid_and_the_results_keep_them():
    z = _dem()
    z[5:9, 7:12] = -9999.0
    da = _da(z, _FillValue=-9999.0, units="m")
    kw = dict(sectors=8, radius=30.0, sky_view=True, horizons=True)
    r = api.horizon(da, **kw)
    ref = api.horizon(z, geotransform=GT, nodata=-9999.0, **kw)
    assert isinstance(r.v, xr.DataArray) and r.v.dims == ("y", "x")
    _equal(r.v.x, da.x) and _equal(r.v.y, da.y)
    assert r.horizons.dims == ("azimuth", "y", "x") and float(r.horizons.azimuth[0]) == 22.5
    assert r.v.attrs == {"long_name": "diffuse sky shade V"}  # not the DEM's units/_FillValue
    assert np.isnan(r.v.values[5:9, 7:12]).all()
    for a, b in ((r.v, ref.v), (r.sky_view, ref.sky_view), (r.horizons, ref.horizons)):
        _equal(a, b)
    assert r.log == ref.log


def test_south_up_and_lat_lon_dims():
    z = _dem(60, 70)
    gt = (5.0, 0.001, 0.0, 50.0, 0.0, -0.001)
    ref = api.horizon(z, geotransform=gt, crs="EPSG:4326", sectors=8)
    da = _da(z, gt).rename(x="lon", y="lat")
    _equal(api.horizon(da, sectors=8).v, ref.v)          # degrees: metric cells per row
    up = da.isel(lat=slice(None, None, -1))               # y ascending
    r = api.horizon(up, sectors=8).v
    _equal(r.lat, up.lat)
    _equal(r.values[::-1], ref.v)


def test_without_coordinates_cell_size_is_needed():
    z = _dem(30, 30)
    with pytest.raises(InputProblem, match="CELL_SIZE"):
        api.horizon(xr.DataArray(z, dims=("y", "x")))
    _equal(api.horizon(xr.DataArray(z, dims=("y", "x")), cell_size=2.0, sectors=8).v,
           api.horizon(z, cell_size=2.0, sectors=8).v)
    with pytest.raises(InputProblem, match=r"transpose\('y', 'x'\)"):
        api.horizon(_da(z).T)
    with pytest.raises(InputProblem, match="evenly spaced"):
        api.horizon(_da(z).assign_coords(x=np.r_[0.0, np.cumsum(np.arange(1, 30))]))


@pytest.mark.parametrize("alg, kw", [
    ("horizon", dict(sectors=8, radius=30.0, sky_view=True, horizons=True, albedo=0.7)),
    ("pointshade", dict(altitude=20.0, radius=40.0)),
    ("multihillshade", dict(samples=9, radius=40.0))])
def test_dask_is_lazy_tile_by_tile_and_equals_numpy(alg, kw):
    pytest.importorskip("dask.array")
    import dask
    z = _dem()
    ref = getattr(api, alg)(z, geotransform=GT, tile_size=20, **kw)
    lazy = getattr(api, alg)(_da(z).chunk({"x": 64, "y": 64}), tile_size=20, **kw)
    parts = lazy[:3] if alg == "horizon" else (lazy,)
    refs = ref[:3] if alg == "horizon" else (ref,)
    v = parts[0].data
    assert isinstance(v, dask.array.Array)
    assert len(v.chunks[0]) > 1 and len(v.chunks[1]) > 1, v.chunks    # one chunk per tile
    assert max(v.chunks[0]) < z.shape[0]
    for a, b in zip(dask.compute(*parts), refs):
        assert np.nanmax(np.abs(np.asarray(a, dtype=np.float64) - b)) <= 1e-6
        assert np.array_equal(np.isnan(np.asarray(a)), np.isnan(b))


@pytest.mark.slow
def test_dask_with_the_far_field(monkeypatch):
    """600 x 600 cells of 10 m with the far field forced (core.horizon.far_field.MIN_CELLS 0,
    TOLERANCE 0.01): the pyramid made once at the call, 2 x 2 tiles with the near radius's
    halo, the lazy result equal to the NumPy path."""
    pytest.importorskip("dask.array")
    from synthetic import fractal_dem
    from skyshade.core.horizon import far_field
    monkeypatch.setattr(far_field, "MIN_CELLS", 0)
    z = fractal_dem(600, 600, relief=150.0, cell=10.0, seed=4)[0]
    gt = (0.0, 10.0, 0.0, 6000.0, 0.0, -10.0)
    kw = dict(sectors=8, tolerance=0.01, tile_size=300, sky_view=True)
    ref = api.horizon(z, geotransform=gt, **kw)
    r = api.horizon(_da(z, gt).chunk({"x": 200, "y": 200}), **kw)
    assert "Far field" in r.log and "4 tile(s)" in r.log, r.log
    assert r.v.data.numblocks == (2, 2)
    import dask
    v, s = dask.compute(r.v, r.sky_view)
    for a, b in ((v, ref.v), (s, ref.sky_view)):
        assert np.nanmax(np.abs(a.values - b)) <= 1e-6


def test_rioxarray_file_equals_the_file_run(tmp_path):
    rioxarray = pytest.importorskip("rioxarray")
    from osgeo import gdal
    # closed here, not by the garbage collector (Debian 13: a rasterio dataset closed during
    # a later collection crashed the test process)
    with rioxarray.open_rasterio(DELFT) as da:   # (band, y, x), _FillValue in attrs
        r = api.horizon(da, sectors=16, sky_view=True)
        crs, transform = da.rio.crs, da.rio.transform()
    api.horizon_file(str(DELFT), str(tmp_path / "v.tif"), sectors=16)
    v = gdal.Open(str(tmp_path / "v.tif")).ReadAsArray().astype(np.float64)
    v[v == -9999.0] = np.nan
    _equal(r.v.values.astype(np.float64), v)
    assert r.v.rio.crs == crs and r.v.rio.transform() == transform


def test_readme_xarray_example_runs(tmp_path):
    pytest.importorskip("rioxarray")
    pytest.importorskip("dask.array")
    from conftest import run_readme_example
    p = run_readme_example("api-xarray-example", tmp_path)
    assert p.returncode == 0, p.stderr
    assert "(3, 3) chunks; mean sky-view factor" in p.stdout, p.stdout
    assert (tmp_path / "delft_v_xarray.tif").exists()


def test_the_api_imports_no_xarray():
    """xarray is imported only when a DataArray is given (the API works without it)."""
    import subprocess
    import sys
    from conftest import ROOT
    code = ("import sys; sys.path.insert(0, 'tests'); import _pkg\n"
            "sys.modules['xarray'] = None  # not installed\n"
            "import numpy as np; from skyshade.core.run import api\n"
            "r = api.horizon(np.arange(400.0).reshape(20, 20) % 7, cell_size=1.0, sectors=8)\n"
            "print(r.v.dtype, type(r.v).__name__)\n")
    p = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True,
                       timeout=600)
    assert p.returncode == 0, p.stderr
    assert p.stdout.split() == ["float32", "ndarray"]
