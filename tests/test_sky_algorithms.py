"""SKY in skyshade:horizon and skyshade:multihillshade (issue 17; method §2, §7).

* each sky through skyshade:horizon, at sampled cells of crops of two shipped DEMs, against
  equation 1 integrated by brute force over the hemisphere above the exact per-cell horizons
  (tests/reference.py's ray march at 720 azimuths; tests/test_skies.py's integrator);
* the uniform sky bit for bit as without SKY; a coloured sky gives 3 bands named red, green,
  blue, styled in colour; a bad spec names SKY and the fix;
* the two techniques agree under an overcast sky and a soft spot as closely as under the
  uniform sky.
"""
import math

import numpy as np
import pytest
from osgeo import gdal

from conftest import BIG_TUJUNGA, DELFT
from reference import dense_horizons, horn_gradient, sector_centres
from skyshade.core.geometry import GridGeometry  # noqa: F401
from test_skies import brute, sky

N_AZ = 720
DEM_SKIES = ["overcast", "spot:315,45,10,1", "spot:322,41,50,1", "spot:300,35,400,1",
             "overcast:0.3;spot:315,45,50,1,rgb=1/0.9/0.7;spot:135,30,20,0.5,rgb=0.6/0.7/1"]
CROPS = {"delft": (DELFT, (0, 0, 120, 120)), "bigtujunga": (BIG_TUJUNGA, (500, 200, 120, 120))}


def crop(name, tmp):
    src, win = CROPS[name]
    path = tmp / f"{name}.tif"
    if not path.exists():
        gdal.Translate(str(path), str(src), srcWin=list(win))
    return path


def read_bands(path):
    ds = gdal.Open(str(path))
    out = []
    for b in range(1, ds.RasterCount + 1):
        band = ds.GetRasterBand(b)
        a = band.ReadAsArray().astype(np.float64)
        a[a == band.GetNoDataValue()] = np.nan
        out.append(a)
    return np.stack(out), [ds.GetRasterBand(b).GetDescription() for b in range(1, ds.RasterCount + 1)]


def run(alg, dem, out, **extra):
    import processing

    processing.run(f"skyshade:{alg}", {"INPUT": str(dem), "OUTPUT": str(out), **extra})
    return read_bands(out)


@pytest.fixture(scope="module")
def truth(tmp_path_factory):
    """Per crop: heights, sampled cells, their Horn (p, q) and exact horizons at 720 azimuths."""
    tmp = tmp_path_factory.mktemp("skies")
    out = {}
    for name in CROPS:
        path = crop(name, tmp)
        ds = gdal.Open(str(path))
        band = ds.GetRasterBand(1)
        z = band.ReadAsArray().astype(np.float64)
        z[z == band.GetNoDataValue()] = np.nan
        gt = ds.GetGeoTransform()
        g = GridGeometry.projected(z.shape[0], gt[1], -gt[5])
        rng = np.random.default_rng(17)
        cells = np.argwhere(np.isfinite(z[2:-2, 2:-2])) + 2
        rows, cols = cells[rng.choice(len(cells), 40, replace=False)].T
        P, Q = horn_gradient(z, g.dx_rows, g.dy)
        # the surface the method adopts (method §3): straight between grid-line crossings
        H = dense_horizons(z, g, rows, cols, n_az=N_AZ, grid_lines_only=True)
        out[name] = (path, rows, cols, P[rows, cols], Q[rows, cols], np.arctan(H))
    return out


def brute_cells(spec, p, q, theta):
    """Equation 1 by brute force at each cell, per band: (bands, cells)."""
    phis = sector_centres(N_AZ)
    s = sky(spec)
    plain = brute(s, 0.0, 0.0, lambda f: np.full_like(f, -np.inf), n_phi=N_AZ)
    cols = []
    for k in range(len(p)):
        lookup = dict(zip(phis.round(12), theta[k]))
        cols.append(brute(s, p[k], q[k], lambda f, k=k: np.array([lookup[v] for v in f.round(12)]),
                          n_phi=N_AZ) / plain)
    return np.array(cols).T


@pytest.mark.slow
@pytest.mark.parametrize("name", list(CROPS))
@pytest.mark.parametrize("spec", ["uniform"] + DEM_SKIES)
def test_each_sky_on_shipped_dems_against_the_hemisphere_integral(skyshade_provider, truth,
                                                                 tmp_path, name, spec):
    """At the default 48 sectors (refined across spots), the sectors' own criterion.

    Measured |dV| mean / p99 / max at 40 cells: Big Tujunga (SRTM 30 m) uniform 1.9e-4 / 6.9e-4
    / 7.6e-4, every other sky below that (the n = 400 spot 7e-7 / 1.3e-5 / 1.8e-5); Delft (1 m
    lidar DSM) uniform 1.6e-3 / 5.9e-3 / 6.1e-3, overcast 1.1e-3 / 4.7e-3 / 5.0e-3, spots n = 10,
    50, 400 mean 1.1e-3, 5.5e-4, 3.7e-4, p99 up to 6.0e-3, max up to 8.7e-3 (n = 400), the
    coloured mix 4.5e-4 / 2.3e-3 / 2.4e-3.  At 192 sectors Delft's uniform max is still 4.6e-3
    (the azimuth quadrature of a courtyard's walls), so the per-cell 2e-3 holds on Big Tujunga
    and the mean 2e-3 (with p99 0.01, the rule DEFAULT_SECTORS was chosen by) on Delft.
    """
    path, rows, cols, p, q, theta = truth[name]
    want = brute_cells(spec, p, q, theta)
    V, _ = run("horizon", path, tmp_path / "v.tif", SKY=spec, RADIUS=1e6)
    assert V.shape[0] == want.shape[0]
    d = np.abs(V[:, rows, cols] - want)
    assert d.mean() < 2e-3, (name, spec, d.mean())
    if name == "bigtujunga":
        assert d.max() < 2e-3, (name, spec, d.max())
    else:
        assert np.percentile(d, 99) < 1e-2, (name, spec, np.percentile(d, 99))


def test_uniform_sky_output_bit_for_bit(skyshade_provider, tmp_path):
    dem = crop("bigtujunga", tmp_path)
    base, _ = run("horizon", dem, tmp_path / "a.tif", SECTORS=16)
    for spec in ("uniform", "uniform:2", " ", "Uniform"):
        V, _ = run("horizon", dem, tmp_path / "b.tif", SECTORS=16, SKY=spec)
        assert np.array_equal(V, base, equal_nan=True), spec
    base, _ = run("multihillshade", dem, tmp_path / "c.tif", SAMPLES=25)
    V, _ = run("multihillshade", dem, tmp_path / "d.tif", SAMPLES=25, SKY="uniform")
    assert np.array_equal(V, base, equal_nan=True)


@pytest.mark.parametrize("alg", ["horizon", "multihillshade"])
def test_coloured_sky_gives_three_styled_bands(skyshade_provider, tmp_path, alg):
    import xml.etree.ElementTree as ET

    dem = crop("bigtujunga", tmp_path)
    spec = "overcast:0.3;spot:315,45,50,1,rgb=1/0.8/0.5;spot:135,30,20,0.5,rgb=0.5/0.7/1"
    extra = {"SECTORS": 16} if alg == "horizon" else {"SAMPLES": 25}
    V, names = run(alg, dem, tmp_path / "rgb.tif", SKY=spec, **extra)
    assert V.shape[0] == 3
    assert [n.split("(")[-1].rstrip(")") for n in names] == ["red", "green", "blue"]
    # warm light from the north-west, cool from the south-east: facing slopes differ in colour
    warm = V[0] - V[2]
    assert np.nanmax(warm) > 0.02 and np.nanmin(warm) < -0.02
    root = ET.parse(str(tmp_path / "rgb.qml")).getroot()
    assert root.find(".//rasterrenderer").get("type") == "multibandcolor"
    grey, names = run(alg, dem, tmp_path / "grey.tif", SKY="overcast", **extra)
    assert grey.shape[0] == 1 and not names[0].endswith(("(red)", "(green)", "(blue)"))


@pytest.mark.parametrize("alg", ["horizon", "multihillshade"])
@pytest.mark.parametrize("spec,what", [("spot:315,45", "AZIMUTH,ALTITUDE,N"),
                                       ("sunny", "unknown kind"),
                                       ("spot:315,95,50", "altitude"),
                                       ("overcast,rgb=1/2", "rgb=R/G/B")])
def test_bad_sky_names_sky_and_the_fix(skyshade_provider, tmp_path, alg, spec, what):
    from qgis.core import QgsProcessingException

    with pytest.raises(QgsProcessingException, match="SKY") as e:
        run(alg, crop("bigtujunga", tmp_path), tmp_path / "x.tif", SKY=spec)
    assert what in str(e.value) and "e.g." in str(e.value)
    assert not (tmp_path / "x.tif").exists()


@pytest.mark.slow
def test_the_two_techniques_agree_under_every_sky(skyshade_provider, tmp_path):
    """multi-hillshade (121 sources) vs horizon under a sky no worse than under the uniform one."""
    dem = crop("bigtujunga", tmp_path)
    diff = {}
    for spec in ("uniform", "overcast", "spot:315,45,10,1", "spot:200,40,30,1;overcast:0.5"):
        Vh, _ = run("horizon", dem, tmp_path / "h.tif", SKY=spec)
        Vm, _ = run("multihillshade", dem, tmp_path / "m.tif", SKY=spec)
        d = np.abs(Vh - Vm)[:, 5:-5, 5:-5]
        diff[spec] = (float(np.nanmean(d)), float(np.nanpercentile(d, 99)))
    print(diff)
    mean0, p990 = diff["uniform"]
    for spec, (mean, p99) in diff.items():
        assert mean <= 1.25 * mean0 and p99 <= 1.25 * p990, (spec, diff)


def test_sky_with_point_shadow_horizons_and_sky_view(skyshade_provider, tmp_path):
    """A refined spot sky: HORIZONS has the terrain's SECTORS bands (issue 25: not one per
    swept sector), SKY_VIEW is the sky's alone, the point shadow and the albedo apply to every
    band."""
    from skyshade.core.sky.sky_tables import sweep_tables

    dem = crop("bigtujunga", tmp_path)
    spec = "spot:300,35,400,1;overcast:0.5,rgb=0.7/0.8/1"
    tables = sweep_tables(spec, 16)
    assert tables.n_sectors > 16
    V, _ = run("horizon", dem, tmp_path / "v.tif", SECTORS=16, SKY=spec, ALBEDO=0.5,
               SHADOW_WEIGHT=0.2, SHADOW_ALTITUDE=15, SKY_VIEW=str(tmp_path / "svf.tif"),
               HORIZONS=str(tmp_path / "hz.tif"))
    H, names = read_bands(tmp_path / "hz.tif")
    assert H.shape[0] == 16
    assert names == [f"horizon at azimuth {(i + 0.5) * 360.0 / 16:.2f} deg" for i in range(16)]
    svf, _ = read_bands(tmp_path / "svf.tif")
    svf0, _ = read_bands(run("horizon", dem, tmp_path / "u.tif", SECTORS=16,
                             SKY_VIEW=str(tmp_path / "svf0.tif")) and tmp_path / "svf0.tif")
    # the sky-view factor of the sectors swept: the refined ones sample the azimuths more
    # finely across the spot (measured 7.2e-3 at most at 16 sectors)
    assert np.nanmax(np.abs(svf - svf0)) < 1e-2
    plain, _ = run("horizon", dem, tmp_path / "p.tif", SECTORS=16, SKY=spec)
    assert V.shape == plain.shape == (3,) + plain.shape[1:]
    ratio = V / plain
    assert np.nanmax(ratio) <= 0.5 + 1e-6 and np.nanmin(ratio) >= 0.4 - 1e-6
    assert np.nanmin(ratio) < 0.45                    # some cells in the point's shadow
