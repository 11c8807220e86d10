"""HORIZONS_GRASS (core/horizon/grass_horizons.py): horizons as GRASS's r.horizon writes them, for
r.sun.  r.horizon's names (G_generate_basename), its directions (counter-clockwise from
east), radians, never below 0; against a closed form on a strip of high ground; the file
run's folder (complete or nothing); every bad input named; the same numbers through
processing.run; and (slow) r.sun fed with r.horizon's maps and with SkyShade's.
"""
import math
import os

import numpy as np
import pytest

from skyshade.core.run import api
from skyshade.core.horizon import grass_horizons
from skyshade.core.run.planning import InputProblem
from test_cli import skyshade

H, DY, TOP = 30.0, 10.0, 9   # the strip: rows 0..TOP, H metres high, on a level plain
ROW, COL = 50, 100           # the cell looked from, 41 rows south of the strip's top row


def strip():
    z = np.zeros((70, 200))
    z[:TOP + 1] = H
    return z


def strip_horizon(angle):
    """The horizon height (radians) at (ROW, COL) in direction ``angle`` (degrees
    counter-clockwise from east) on the grid-line surface: the strip's top edge (row TOP,
    height H) at ``(ROW - TOP) DY / sin(angle)`` metres along the ray northward, 0 southward
    (level ground, and nothing ahead at the edges is 0 too)."""
    s = math.sin(math.radians(angle))
    if s <= 1e-9:
        return 0.0
    return math.atan(H * s / ((ROW - TOP) * DY))


def test_names_are_r_horizons():
    """G_generate_basename(basename, angle, 3, decimals of the step's text), the angle
    summed step by step as r.sun sums it."""
    assert grass_horizons.file_names("horangle", 15)[:3] == [
        "horangle_000.tif", "horangle_015.tif", "horangle_030.tif"]
    assert grass_horizons.file_names("horangle", 15)[-1] == "horangle_345.tif"
    assert len(grass_horizons.file_names("horangle", 15)) == 24
    assert grass_horizons.map_names("h", 7.5)[:3] == ["h_000_0", "h_007_5", "h_015_0"]
    # where r.horizon 8.2 and r.sun 8.2 spell a name differently, r.sun's (the reader's):
    # r.horizon adds 0.0001 before naming (h_002_8126), r.sun sums the step (h_037_7)
    assert grass_horizons.map_names("h", 2.8125)[1] == "h_002_8125"
    assert grass_horizons.map_names("h", 1.8)[21] == "h_037_7"
    assert grass_horizons.step_text(15.0) == "15" and grass_horizons.step_text(7.5) == "7.5"


def test_directions_are_counter_clockwise_from_east():
    az = np.degrees(grass_horizons.azimuths(15))
    assert az[0] == pytest.approx(90.0)     # east
    assert az[6] == pytest.approx(0.0)      # north
    assert az[12] == pytest.approx(270.0)   # west
    assert az[18] == pytest.approx(180.0)   # south


def test_strip_to_the_north_against_its_closed_form():
    hg = api.horizon(strip(), cell_size=DY, horizons_grass=True, horizon_step=15).horizons_grass
    assert hg.shape == (24, 70, 200)
    for k, angle in enumerate(grass_horizons.angles(15)):
        if 30 <= angle <= 150 or angle >= 180:   # (rays nearer east or west leave the raster)
            assert hg[k, ROW, COL] == pytest.approx(strip_horizon(angle), abs=2e-4), angle
    assert hg[6, ROW, COL] > 0.07 and hg[18, ROW, COL] == 0.0   # north high, south level
    # nothing ahead (the east edge looking east) is 0, not nodata
    assert hg[0, ROW, -1] == 0.0 and np.isfinite(hg).all() and hg.min() >= 0.0


def test_file_run_writes_the_folder_and_nothing_else(tmp_path):
    from osgeo import gdal
    dem = tmp_path / "strip.tif"
    ds = gdal.GetDriverByName("GTiff").Create(str(dem), 200, 70, 1, gdal.GDT_Float32)
    ds.SetGeoTransform((500000.0, DY, 0.0, 4000000.0, 0.0, -DY))
    ds.GetRasterBand(1).WriteArray(strip())
    ds = None
    folder = tmp_path / "grass"
    api.horizon_file(str(dem), None, horizons_grass=str(folder), horizon_step=30,
                     horizon_basename="hz")
    names = sorted(os.listdir(folder))
    assert names == sorted(grass_horizons.file_names("hz", 30))   # no temporaries left
    north = gdal.Open(str(folder / "hz_090.tif"))
    assert north.RasterCount == 1
    a = north.GetRasterBand(1).ReadAsArray()
    assert a[ROW, COL] == pytest.approx(strip_horizon(90), abs=2e-4)
    assert north.GetGeoTransform() == (500000.0, DY, 0.0, 4000000.0, 0.0, -DY)
    # a cancelled run leaves no file and not the folder it made
    with pytest.raises(InterruptedError):
        api.horizon_file(str(dem), None, horizons_grass=str(tmp_path / "new"),
                         horizon_step=30, progress=lambda f: True)
    assert not (tmp_path / "new").exists()


@pytest.mark.parametrize("kw, name", [
    (dict(horizon_step=7), "HORIZON_STEP"),          # 360 / 7 is not whole
    (dict(horizon_step=0.5), "HORIZON_STEP"),        # below 1 degree
    (dict(horizon_step=float("nan")), "HORIZON_STEP"),
    (dict(horizon_basename="1abc"), "HORIZON_BASENAME"),
    (dict(horizon_basename="a b"), "HORIZON_BASENAME"),
])
def test_bad_settings_are_named(kw, name):
    with pytest.raises(InputProblem) as e:
        api.horizon(strip(), cell_size=DY, horizons_grass=True, **kw)
    assert e.value.param == name


def test_bad_folders_are_named(tmp_path):
    from osgeo import gdal
    dem = tmp_path / "d.tif"
    ds = gdal.GetDriverByName("GTiff").Create(str(dem), 20, 20, 1, gdal.GDT_Float32)
    ds.SetGeoTransform((0.0, 10.0, 0.0, 0.0, 0.0, -10.0))
    ds = None
    a_file = tmp_path / "file.txt"
    a_file.write_text("x")
    for folder in (a_file, tmp_path / "missing" / "deeper"):
        with pytest.raises(InputProblem) as e:
            api.horizon_file(str(dem), None, horizons_grass=str(folder))
        assert e.value.param == "HORIZONS_GRASS", folder
    # a map that would be the input itself
    os.replace(dem, tmp_path / "d_000.tif")
    with pytest.raises(InputProblem) as e:
        api.horizon_file(str(tmp_path / "d_000.tif"), None, horizons_grass=str(tmp_path),
                         horizon_basename="d", horizon_step=90)
    assert e.value.param == "HORIZONS_GRASS" and "INPUT" in str(e.value)


def test_command_line_exit_2_names_the_step(tmp_path):
    p = skyshade("horizon", tmp_path / "none.tif", "--horizons-grass", tmp_path / "g",
                 "--horizon-step", "7")
    assert p.returncode == 2 and "HORIZON_STEP" in p.stderr, p.stderr


def test_processing_run_writes_the_same_maps(skyshade_provider, tmp_path):
    import processing
    from osgeo import gdal
    from conftest import DELFT
    folder = tmp_path / "qgis"
    processing.run("skyshade:horizon", {"INPUT": str(DELFT), "HORIZONS_GRASS": str(folder),
                                        "HORIZON_STEP": 45, "RADIUS": 100})
    names = grass_horizons.file_names("horangle", 45)
    assert sorted(os.listdir(folder)) == sorted(names)
    folder2 = tmp_path / "api"
    api.horizon_file(str(DELFT), None, horizons_grass=str(folder2), horizon_step=45,
                     radius=100)
    for n in names:
        a = gdal.Open(str(folder / n)).ReadAsArray()
        b = gdal.Open(str(folder2 / n)).ReadAsArray()
        assert np.array_equal(a, b), n


def test_processing_refuses_a_bad_step(skyshade_provider, tmp_path):
    from qgis.core import QgsProcessingException
    import processing
    from conftest import DELFT
    with pytest.raises(QgsProcessingException) as e:
        processing.run("skyshade:horizon", {"INPUT": str(DELFT), "HORIZON_STEP": 7,
                                            "HORIZONS_GRASS": str(tmp_path / "g")})
    assert "HORIZON_STEP" in str(e.value)
    assert not (tmp_path / "g").exists()


@pytest.mark.slow
def test_rsun_beam_with_skyshades_horizons_matches_r_horizons(tmp_path):
    """r.sun (day 172, beam irradiation) on a 120 x 120 crop of Big Tujunga with r.horizon's
    maps (step 15, its defaults, clamped at 0: see help/horizon.html) and with SkyShade's:
    mean within 0.5 %, nine cells in ten within 1 %.  r.sun finding SkyShade's maps and the
    export of r.horizon's under file_names' names are the names' test."""
    import grass_rsun
    if not grass_rsun.grass_available():
        pytest.skip("GRASS is not installed (Debian package grass-core: the 'grass' command)")
    import bench
    dem = bench.crop(bench.BIG_TUJUNGA, 120)
    c = grass_rsun.compare(grass_rsun.run_rsun(dem, str(tmp_path), 15))
    print(f"\nr.sun beam: mean {c['mean_rel']:+.4f}, cells within 1 % {c['within_1pct']:.3f}, "
          f"p99 {c['cell_p99_rel']:.4f}; raw r.horizon {c['raw_mean_rel']:+.3f}")
    assert abs(c["mean_rel"]) <= 0.005 and c["within_1pct"] >= 0.9, c
    # r.horizon's maps as written (negative heights) darken r.sun's beam: the clamp matters
    assert c["negative_share"] > 0.01 and c["raw_mean_rel"] < -0.05, c


def test_the_help_shows_what_the_script_measured():
    """help/horizon.html's r.sun block is scripts/rsun_compare.py's rendering of its
    measurement (help/rsun_compare.json), and that measurement meets the target: the mean
    beam within 1 %, SkyShade's horizons nearer the exact ones than r.horizon's where the
    beams differ."""
    import importlib.util
    import json
    from conftest import ROOT
    spec = importlib.util.spec_from_file_location("rsun_compare",
                                                  ROOT / "scripts" / "rsun_compare.py")
    rc = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(rc)
    m = json.loads((ROOT / "help" / "rsun_compare.json").read_text())
    page = (ROOT / "help" / "horizon.html").read_text(encoding="utf-8")
    assert rc.current(page) == rc.render(m), "run scripts/rsun_compare.py --render"
    assert abs(m["mean_rel"]) <= 0.01 and m["within_1pct"] >= 0.95
    e = m["exact"]["beyond_1pct"]
    assert e["skyshade_err"] < 0.1 * e["grass_err"]


def test_dataarray_gets_r_horizons_directions():
    xr = pytest.importorskip("xarray")
    z = strip()
    da = xr.DataArray(z, dims=("y", "x"),
                      coords={"y": 1e6 - (np.arange(z.shape[0]) + 0.5) * DY,
                              "x": (np.arange(z.shape[1]) + 0.5) * DY})
    hg = api.horizon(da, horizons_grass=True, horizon_step=90).horizons_grass
    assert hg.dims == ("direction", "y", "x")
    assert list(hg["direction"].values) == [0.0, 90.0, 180.0, 270.0]
    assert float(hg.sel(direction=90.0)[ROW, COL]) == pytest.approx(strip_horizon(90), abs=2e-4)
    assert float(hg.sel(direction=270.0)[ROW, COL]) == 0.0
