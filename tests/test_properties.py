"""Properties over many random DEMs (Hypothesis; Debian's python3-hypothesis).

* output within [0, 1] (before albedo and interreflection), NaN exactly at nodata;
* raising terrain never brightens a cell's horizon term: raising cells outside a cell's
  3 x 3 neighbourhood (so that its Horn normal stays) never raises its V or SVF;
* rotation by 90 degrees and mirroring commute with every algorithm;
* the tile size does not change the result;
* results are deterministic across runs and Numba thread counts.

Settings: derandomize=True (the same examples every run, so CI is stable), deadline=None
(the first example compiles or loads the kernels), modest max_examples (the whole file
runs in about a minute on 2 cores).
"""
import math
from unittest import mock

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from skyshade.core.hillshade.gdal_hillshade import QUANTUM
from skyshade.core.hillshade.multihillshade import multihillshade_tile, pointshade_tile
from skyshade.core.geometry import GridGeometry
from skyshade.core.horizon import horizons
from skyshade.core.horizon.horizons import SECTOR_CENTRE, SECTOR_MAX, SECTOR_MEAN, sky_radiance
from skyshade.core.horizon.refine import sweep_needs
from skyshade.core.sky.sky_weights import sky_samples_for_count

SETTINGS = dict(deadline=None, derandomize=True, database=None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])


@st.composite
def dems(draw, min_side=1, max_side=14, holes=True):
    """A random DEM: white noise, random walk or smooth bumps, at any relief from 1 mm to
    10 km, any cell size from 0.1 to 100 m (not square), optionally with nodata cells."""
    n = draw(st.integers(min_side, max_side))
    m = draw(st.integers(min_side, max_side))
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    kind = draw(st.sampled_from(["noise", "walk", "bumps", "quantised"]))
    z = rng.normal(size=(n, m))
    if kind == "walk":
        z = np.cumsum(np.cumsum(z, 0), 1)
    elif kind == "bumps":
        r, c = np.mgrid[0:n, 0:m]
        z = np.sin(r / max(1, n) * 6 + rng.uniform(0, 6)) * np.cos(c / max(1, m) * 5)
    relief = 10 ** draw(st.floats(-3, 4))
    z = z * relief + draw(st.floats(-500, 5000))
    if kind == "quantised":
        z = np.round(z)
    if holes and draw(st.booleans()):
        z[rng.random((n, m)) < draw(st.floats(0.05, 0.6))] = np.nan
        if np.isnan(z).all():
            z[n // 2, m // 2] = 0.0
    dx = 10 ** draw(st.floats(-1, 2))
    dy = dx * draw(st.sampled_from([1.0, 1.0, 0.4, 2.5]))
    return z, GridGeometry.projected(n, dx, dy)


def dilate3(mask):
    """Cells within one cell (8-neighbourhood) of a True cell."""
    n, m = mask.shape
    pad = np.zeros((n + 2, m + 2), dtype=bool)
    pad[1:-1, 1:-1] = mask
    out = np.zeros_like(mask)
    for dr in range(3):
        for dc in range(3):
            out |= pad[dr:dr + n, dc:dc + m]
    return out


def _sane(V, z, hi=1.0):
    known = np.isfinite(z)
    assert np.array_equal(np.isnan(V), ~known)
    if known.any():
        assert np.isfinite(V[known]).all()
        assert V[known].min() >= 0.0 and V[known].max() <= hi, (V[known].min(), V[known].max())


# -- [0, 1] ---------------------------------------------------------------------------------


@settings(max_examples=60, **SETTINGS)
@given(dems(), st.sampled_from([4, 5, 7, 16, 32]), st.sampled_from(
    [SECTOR_CENTRE, SECTOR_MEAN, SECTOR_MAX]))
def test_horizon_within_0_1(dem, sectors, mode):
    z, g = dem
    V, svf = sky_radiance(z, g, sectors, mode)
    _sane(V, z, 1.0 + 1e-12)
    _sane(svf, z, 1.0 + 1e-12)


@settings(max_examples=25, **SETTINGS)
@given(dems(max_side=10), st.sampled_from([9, 25]), st.booleans())
def test_multihillshade_within_0_1(dem, samples, shadows):
    """Clipped to 1: GDAL's Byte rounding alone lifted open flats to 1 + 0.0039 at 25
    sources (reported; core.hillshade.multihillshade now clips, which only removes error: V never exceeds 1)."""
    z, g = dem
    V = multihillshade_tile(z, g, sky_samples_for_count(samples), shadows)
    _sane(V, z)


@settings(max_examples=25, **SETTINGS)
@given(dems(max_side=10), st.floats(0, 360), st.floats(1, 90), st.floats(0, 1))
def test_pointshade_within_0_1(dem, azimuth, altitude, darkening):
    z, g = dem
    G, _ = pointshade_tile(z, g, math.radians(azimuth), math.radians(altitude), darkening)
    _sane(G, z)


# -- raising terrain ------------------------------------------------------------------------


@settings(max_examples=60, **SETTINGS)
@given(dems(min_side=3, holes=False), st.integers(0, 2**32 - 1), st.floats(0.01, 100.0))
def test_raising_terrain_never_brightens(dem, seed, lift):
    """Raise random cells by up to ``lift`` x the relief; every cell outside the 3 x 3
    neighbourhood of a raised cell (same Horn normal) keeps or loses brightness: V and
    SVF never rise (1e-12 rounding)."""
    z, g = dem
    rng = np.random.default_rng(seed)
    raised = rng.random(z.shape) < 0.2
    relief = max(float(np.ptp(z)), 1e-3)
    z2 = z + raised * rng.uniform(0, lift * relief, size=z.shape)
    # at one sampling for both (a tile's rays and near field follow its walls, method.html
    # §4.8; raising cells can make a wall, and the finer sampling is then another quadrature)
    need = tuple(max(a, b) for a, b in zip(sweep_needs(z, g), sweep_needs(z2, g)))
    with mock.patch.object(horizons, "sweep_needs", lambda *a, **k: need):
        V1, S1 = sky_radiance(z, g, 8)
        V2, S2 = sky_radiance(z2, g, 8)
    far = ~dilate3(raised)
    assert (V2 - V1)[far].max(initial=0.0) <= 1e-12
    assert (S2 - S1)[far].max(initial=0.0) <= 1e-12


# -- symmetry -------------------------------------------------------------------------------


def _transforms(z):
    return [("rot90", np.rot90(z), lambda a: np.rot90(a)),
            ("mirror", np.fliplr(z), lambda a: np.fliplr(a)),
            ("flip", np.flipud(z), lambda a: np.flipud(a))]


@settings(max_examples=30, **SETTINGS)
@given(dems(min_side=2, max_side=12), st.sampled_from([4, 8, 16, 32]))
def test_horizon_commutes_with_rotation_and_mirroring(dem, sectors):
    """Square cells; sector counts divisible by 4 map onto themselves under a quarter
    turn and every mirror."""
    z, g0 = dem
    g = GridGeometry.projected(z.shape[0], g0.dy, g0.dy)
    V, _ = sky_radiance(z, g, sectors)
    for name, zt, f in _transforms(z):
        gt = GridGeometry.projected(zt.shape[0], g0.dy, g0.dy)
        Vt, _ = sky_radiance(np.ascontiguousarray(zt), gt, sectors)
        assert np.allclose(Vt, f(V), atol=1e-9, equal_nan=True), name


@settings(max_examples=15, **SETTINGS)
@given(dems(min_side=2, max_side=10))
def test_multihillshade_commutes_with_rotation_and_mirroring(dem):
    """The 2m azimuths j pi/m (m even) map onto themselves; GDAL's float32 rounding may
    flip a byte: within 2 Byte quanta of one source's weight... measured exact to 4e-3."""
    z, g0 = dem
    g = GridGeometry.projected(z.shape[0], g0.dy, g0.dy)
    s = sky_samples_for_count(25)
    V = multihillshade_tile(z, g, s)
    for name, zt, f in _transforms(z):
        gt = GridGeometry.projected(zt.shape[0], g0.dy, g0.dy)
        Vt = multihillshade_tile(np.ascontiguousarray(zt), gt, s)
        assert np.allclose(Vt, f(V), atol=0.01, equal_nan=True), name


@settings(max_examples=15, **SETTINGS)
@given(dems(min_side=2, max_side=10), st.sampled_from([0.0, 45.0, 90.0, 120.0, 315.0]),
       st.floats(5, 80))
def test_pointshade_commutes_with_rotation_and_mirroring(dem, azimuth, altitude):
    """A quarter turn counter-clockwise (np.rot90) turns the light by -90 deg, a mirror
    east-west maps azimuth a to 360 - a, north-south to 180 - a."""
    z, g0 = dem
    g = GridGeometry.projected(z.shape[0], g0.dy, g0.dy)
    G, _ = pointshade_tile(z, g, math.radians(azimuth), math.radians(altitude), 0.2)
    turned = {"rot90": azimuth - 90.0, "mirror": 360.0 - azimuth, "flip": 180.0 - azimuth}
    for name, zt, f in _transforms(z):
        gt = GridGeometry.projected(zt.shape[0], g0.dy, g0.dy)
        Gt, _ = pointshade_tile(np.ascontiguousarray(zt), gt,
                                math.radians(turned[name] % 360.0), math.radians(altitude), 0.2)
        assert np.allclose(Gt, f(G), atol=2 * QUANTUM + 1e-9, equal_nan=True), name


# -- tiles, runs, threads (through processing) ----------------------------------------------


@pytest.fixture(scope="module")
def provider(skyshade_provider):
    return skyshade_provider


def _run(tmp_path, alg, z, name, **params):
    from mh_helpers import read, write_tif
    import processing

    path = write_tif(tmp_path / f"{name}_in.tif", z, dx=10.0)
    p = {"INPUT": path, "BAND": 1, "OUTPUT": str(tmp_path / f"{name}.tif")}
    p.update(params)
    return read(processing.run(f"skyshade:{alg}", p)["OUTPUT"])


ALG_PARAMS = {"horizon": {"SECTORS": 16}, "multihillshade": {"SAMPLES": 9, "SHADOW_WEIGHT": 0.2},
              "pointshade": {"ALTITUDE": 20.0}}


@pytest.mark.parametrize("alg", ALG_PARAMS)
def test_tile_size_does_not_change_the_result(tmp_path, provider, alg):
    """Hypothesis draws DEMs with nodata and tile sizes down to 3 cells; every tiling
    equals the one-tile run (1e-6: float32 output)."""
    counter = [0]

    @settings(max_examples=6, **SETTINGS)
    @given(dems(min_side=12, max_side=40), st.integers(3, 30))
    def check(dem, tile):
        z, _ = dem
        counter[0] += 1
        k = counter[0]
        one = _run(tmp_path, alg, z, f"one{k}", TILE_SIZE=0, **ALG_PARAMS[alg])
        tiled = _run(tmp_path, alg, z, f"tiled{k}", TILE_SIZE=tile, **ALG_PARAMS[alg])
        assert np.array_equal(np.isnan(one), np.isnan(tiled))
        assert np.allclose(one, tiled, atol=1e-6, equal_nan=True), (tile, np.nanmax(np.abs(one - tiled)))

    check()


@pytest.mark.parametrize("alg", ALG_PARAMS)
def test_deterministic_across_runs_and_thread_counts(tmp_path, provider, alg):
    """Bit for bit: two runs, and one with a single Numba thread."""
    import numba

    from synthetic import fractal_dem

    z = fractal_dem(90, 70, relief=300.0, seed=8)[0]
    z[30:34, 20:25] = np.nan
    a = _run(tmp_path, alg, z, "a", TILE_SIZE=32, **ALG_PARAMS[alg])
    b = _run(tmp_path, alg, z, "b", TILE_SIZE=32, **ALG_PARAMS[alg])
    before = numba.get_num_threads()
    try:
        numba.set_num_threads(1)
        c = _run(tmp_path, alg, z, "c", TILE_SIZE=32, **ALG_PARAMS[alg])
    finally:
        numba.set_num_threads(before)
    assert np.array_equal(a, b, equal_nan=True)
    assert np.array_equal(a, c, equal_nan=True)
