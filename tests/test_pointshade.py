"""skyshade:pointshade (paper Figures 7(c,d), 8(c,d)) and core.hillshade.shadows."""
import math

import numpy as np
import pytest
from qgis.core import QgsProcessingException

from mh_helpers import (
    BIG_TUJUNGA, complete_windows, crop, gdal_hillshade_file, read, run, write_tif)
from skyshade.core.hillshade.gdal_hillshade import DECODE, QUANTUM, encode_expected
from skyshade.core.geometry import GridGeometry
from skyshade.core.horizon.horizons import HorizonSweep, scene_statistics
from skyshade.core.hillshade.shadows import (PAPER_SHADOW_WEIGHT, apply_point_shadow, lit_mask,
                                             point_lit_mask, ring_lit_masks, shadow_radius)

provider = pytest.mark.usefixtures("skyshade_provider")


# -- core.hillshade.shadows (no QGIS) --------------------------------------------------------------------


def test_apply_point_shadow_is_the_papers_four_to_one():
    """(4 B + 1 B S) / 5: lit cells unaffected, shadowed cells reduced by 20 %."""
    base = np.array([0.5, 0.5, np.nan, 1.0])
    lit = np.array([True, False, False, False])
    out = apply_point_shadow(base, lit, PAPER_SHADOW_WEIGHT)
    assert PAPER_SHADOW_WEIGHT == 0.2
    assert out[0] == 0.5 and abs(out[1] - 0.4) < 1e-15
    assert np.isnan(out[2]) and abs(out[3] - 0.8) < 1e-15
    assert np.allclose(out[:2], (4 * base[:2] + base[:2] * lit[:2]) / 5)
    assert np.array_equal(apply_point_shadow(base, lit, 0.0)[[0, 1, 3]], base[[0, 1, 3]])
    assert apply_point_shadow(base, lit, 1.0)[1] == 0.0
    with pytest.raises(ValueError):
        apply_point_shadow(base, lit, 1.5)


def test_lit_masks_and_bounds():
    H = np.array([-np.inf, 0.0, 0.5, 2.0, np.nan])
    assert lit_mask(H, math.radians(30)).tolist() == [True, True, True, False, False]
    # the highest horizon is tan 2 (63.4 deg): the 80 deg ring has nothing to mask
    masks = ring_lit_masks(H, np.radians([10.0, 40.0, 80.0]))
    assert masks[2] is None
    assert masks[0].tolist() == [True, True, False, False, False]
    assert masks[1].tolist() == [True, True, True, False, False]
    assert abs(shadow_radius(100.0, math.radians(45)) - 100.0) < 1e-9
    assert shadow_radius(0.0, 0.1) == 0.0


def test_nodata_gaps_can_exceed_the_steepest_facet():
    """Sweeps bridge nodata: a cliff behind a one-cell gap has facets 0 but horizon 50,
    so the steepest facet bounds no horizon (ring masks are skipped by horizon instead)."""
    z = np.zeros((20, 30))
    z[:, 16:] = 100.0
    z[:, 15] = np.nan
    g = GridGeometry.projected(20, 1, 1)
    steep = scene_statistics(z, g)[2]
    assert steep == 0.0
    H = HorizonSweep(z, g).horizon_tan(0.5 * math.pi)
    assert np.nanmax(H) > 10
    lit = point_lit_mask(z, g, 0.5 * math.pi, math.radians(60))
    assert not lit[10, 13]  # in the cliff's shadow although every facet is flat


# -- the algorithm ---------------------------------------------------------------------------------


@provider
def test_open_plane_is_decoded_cos_gamma(tmp_path):
    delta, aspect = math.radians(25), math.radians(200)
    yy, xx = np.mgrid[0:12, 0:12]
    dx = 5.0
    z = -math.tan(delta) * (xx * dx * math.sin(aspect) - yy * dx * math.cos(aspect)) + 300
    path = write_tif(tmp_path / "plane.tif", z, dx=dx)
    for az, alt in [(315, 45), (200, 20), (20, 10), (90, 60)]:
        G = run("pointshade", tmp_path / f"p{az}.tif", INPUT=path, AZIMUTH=az, ALTITUDE=alt)
        n = np.array([math.sin(delta) * math.sin(aspect), math.sin(delta) * math.cos(aspect),
                      math.cos(delta)])
        phi, th = math.radians(az), math.radians(alt)
        light = np.array([math.sin(phi) * math.cos(th), math.cos(phi) * math.cos(th), math.sin(th)])
        cg = float(light @ n)
        assert np.abs(G - max(cg, 0.0)).max() <= QUANTUM + 1e-6, (az, alt)
        assert np.allclose(G, DECODE[encode_expected(cg)], atol=1e-6)


@provider
def test_block_casts_a_shadow_of_height_over_tan_altitude(tmp_path):
    """A 10 m block lit from the west at 45 deg: cells up to 10 m east are reduced by 20 %."""
    z = np.zeros((30, 60))
    z[10:20, 10:20] = 10.0
    path = write_tif(tmp_path / "block.tif", z + 50.0, dx=1.0)
    G = run("pointshade", tmp_path / "ps.tif", INPUT=path, AZIMUTH=270.0, ALTITUDE=45.0)
    flat = DECODE[encode_expected(math.sin(math.radians(45)))]
    row = 15
    east = G[row, 19:]  # col 19 is the block's east edge
    for k in range(3, 9):
        assert abs(east[k] - 0.8 * flat) < 1e-6, k  # in shadow: 80 %
    for k in range(12, 30):
        assert abs(east[k] - flat) < 1e-6, k  # lit: unaffected
    assert abs(G[row, 5] - flat) < 1e-6  # west of the block: lit
    # darkening 0 is GDAL's plain hillshade
    G0 = run("pointshade", tmp_path / "ps0.tif", INPUT=path, AZIMUTH=270.0, ALTITUDE=45.0,
             SHADOW_DARKENING=0.0)
    ref = gdal_hillshade_file(path, 270.0, 45.0)
    ok = complete_windows(read(path))
    assert np.abs(G0 - ref)[ok].max() < 1e-6


@provider
def test_tiles_equal_one_tile_and_gdal_without_shadows(tmp_path):
    path = crop(BIG_TUJUNGA, tmp_path / "bt.tif", 100, 100, 140, 120)
    a = run("pointshade", tmp_path / "a.tif", INPUT=path, AZIMUTH=45.0, ALTITUDE=20.0, TILE_SIZE=0)
    b = run("pointshade", tmp_path / "b.tif", INPUT=path, AZIMUTH=45.0, ALTITUDE=20.0, TILE_SIZE=40)
    assert np.abs(a - b).max() < 1e-6
    plain = run("pointshade", tmp_path / "c.tif", INPUT=path, AZIMUTH=45.0, ALTITUDE=20.0,
                SHADOW_DARKENING=0.0)
    ok = complete_windows(read(path))
    assert np.abs(plain - gdal_hillshade_file(path, 45.0, 20.0))[ok].max() < 1e-6
    shadowed = (a < plain - 1e-9)
    assert shadowed.sum() > 50
    assert np.allclose(a[shadowed], 0.8 * plain[shadowed], atol=1e-6)


@provider
def test_light_above_every_horizon_casts_no_shadow(tmp_path):
    yy, xx = np.mgrid[0:20, 0:20]
    z = 0.2 * xx * 10.0 + 0.1 * np.sin(yy) * 10  # gentle: steepest facet well under 60 deg
    path = write_tif(tmp_path / "gentle.tif", z, dx=10.0)
    a = run("pointshade", tmp_path / "a.tif", INPUT=path, AZIMUTH=90.0, ALTITUDE=60.0)
    b = run("pointshade", tmp_path / "b.tif", INPUT=path, AZIMUTH=90.0, ALTITUDE=60.0,
            SHADOW_DARKENING=0.0)
    assert np.array_equal(a, b)


@provider
@pytest.mark.parametrize("params", [dict(ALTITUDE=0.0), dict(SHADOW_DARKENING=1.5),
                                    dict(AZIMUTH=400.0)])
def test_bad_parameters_are_refused(tmp_path, params):
    import processing
    p = {"INPUT": str(BIG_TUJUNGA), "BAND": 1, "OUTPUT": str(tmp_path / "x.tif")}
    p.update(params)
    with pytest.raises(QgsProcessingException):
        processing.run("skyshade:pointshade", p)


@provider
def test_z_factor_scales_heights_before_shading(tmp_path):
    yy, xx = np.mgrid[0:15, 0:15]
    z = 0.3 * xx * 10.0 + 0.1 * yy * 10.0 + 10 * np.exp(-((xx - 7) ** 2 + (yy - 7) ** 2) / 8.0)
    one = write_tif(tmp_path / "one.tif", 2 * z, dx=10.0)
    half = write_tif(tmp_path / "half.tif", z, dx=10.0)
    a = run("pointshade", tmp_path / "a.tif", INPUT=one, AZIMUTH=100.0, ALTITUDE=15.0)
    b = run("pointshade", tmp_path / "b.tif", INPUT=half, AZIMUTH=100.0, ALTITUDE=15.0,
            Z_FACTOR=2.0)
    assert np.abs(a - b).max() < 1e-6
