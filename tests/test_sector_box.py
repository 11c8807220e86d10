"""The per-sector sums over a tile's core only (core/kernels/radiance.py radiance_from_tan,
sky_tables.radiance_from_tables, horizon_sums.sine_from_tan, openness_from_tan and
cosine_from_tan; method.html sections 2, 2.1, 2.2): inside the box the same bits as over the
whole tile, outside it nothing added; and a tile's V, and its negative openness, in its core
the same whether the sweep was told its core or not."""
import math

import numpy as np
import pytest

import _pkg  # noqa: F401
from skyshade.core.geometry import GridGeometry
from skyshade.core.horizon.horizons import HorizonSweep, sky_radiance
from skyshade.core.sky.radiance import Normals, SkySums
from skyshade.core.sky.openness import negative_openness_tile
from skyshade.core.sky.sky_model import parse_sky
from skyshade.core.sky.sky_tables import sweep_tables
from synthetic import spectral_fractal

numba_runtime = pytest.importorskip("skyshade.core.numba_runtime")

SHAPE = (37, 53)
BOX = (5, 30, 7, 44)


def _inputs(seed=3):
    rng = np.random.default_rng(seed)
    H = rng.normal(0.2, 0.5, SHAPE)
    H[0, :4] = -np.inf   # nothing ahead
    H[9, 9] = np.nan     # nodata
    P, Q = rng.normal(0.0, 0.4, SHAPE), rng.normal(0.0, 0.4, SHAPE)
    return H, Normals(P, Q)


def _inside(box):
    r0, r1, c0, c1 = box
    return (slice(r0, r1), slice(c0, c1))


def _outside(a, box):
    rest = np.ones(a.shape[-2:], dtype=bool)
    rest[_inside(box)] = False
    return a[..., rest]


def test_radiance_from_tan_sums_only_the_box():
    K = numba_runtime.kernels("kernels.horizon_entry")
    H, normals = _inputs()
    full = SkySums(np.zeros(SHAPE), np.zeros(SHAPE))
    part = SkySums(np.zeros(SHAPE), np.zeros(SHAPE))
    K.radiance_from_tan(H, normals, math.sin(1.1), math.cos(1.1), 0.25, full, (0, 37, 0, 53))
    K.radiance_from_tan(H, normals, math.sin(1.1), math.cos(1.1), 0.25, part, BOX)
    for a, b in zip(part, full):
        np.testing.assert_array_equal(a[_inside(BOX)], b[_inside(BOX)])
        assert not np.any(_outside(a, BOX))
        assert np.count_nonzero(b[_inside(BOX)]) > 0.5 * b[_inside(BOX)].size


def test_sine_from_tan_sums_only_the_box():
    K = numba_runtime.kernels("kernels.horizon_entry")
    H, _ = _inputs(4)
    full, part = np.zeros(SHAPE), np.zeros(SHAPE)
    K.sine_from_tan(H, 0.5, full, (0, 37, 0, 53))
    K.sine_from_tan(H, 0.5, part, BOX)
    np.testing.assert_array_equal(part[_inside(BOX)], full[_inside(BOX)])
    assert not np.any(_outside(part, BOX))
    assert np.count_nonzero(full[_inside(BOX)]) > 0


def test_openness_and_cosine_sums_only_the_box():
    K = numba_runtime.kernels("kernels.horizon_entry")
    H, _ = _inputs(6)
    full = (np.zeros(SHAPE), np.zeros(SHAPE), np.zeros(SHAPE))   # angle, unknown, cos^2
    part = (np.zeros(SHAPE), np.zeros(SHAPE), np.zeros(SHAPE))
    for sums, box in ((full, (0, 37, 0, 53)), (part, BOX)):
        K.openness_from_tan(H, 0.5, sums[:2], box)
        K.cosine_from_tan(H, 0.5, sums[2], box)
    for a, b in zip(part, full):
        np.testing.assert_array_equal(a[_inside(BOX)], b[_inside(BOX)])
        assert not np.any(_outside(a, BOX))
    assert np.count_nonzero(full[0][_inside(BOX)]) > 0.5 * full[0][_inside(BOX)].size
    # the unknown directions counted: the NaN inside the box, not the -inf outside it
    assert part[1][9, 9] == 0.5 and part[1].sum() == 0.5 and full[1].sum() == 2.5


def test_radiance_from_tables_sums_only_the_box():
    K = numba_runtime.kernels("kernels.horizon_entry")
    tables = sweep_tables(parse_sky("overcast:0.7;spot:315,45,50,0.3,rgb=1/0.9/0.7"), 8)
    H, normals = _inputs(5)
    bands = tables.bands
    full = SkySums(np.zeros((bands,) + SHAPE), np.zeros(SHAPE))
    part = SkySums(np.zeros((bands,) + SHAPE), np.zeros(SHAPE))
    for sums, box in ((full, (0, 37, 0, 53)), (part, BOX)):
        K.radiance_from_tables(H, normals, math.sin(0.4), math.cos(0.4), 0.125,
                               tables.sector(2), sums, box)
    for a, b in zip(part, full):
        np.testing.assert_array_equal(a[(Ellipsis,) + _inside(BOX)], b[(Ellipsis,) + _inside(BOX)])
        assert not np.any(_outside(a, BOX))
        assert np.count_nonzero(b[(Ellipsis,) + _inside(BOX)]) > 0


def test_a_tiles_core_is_the_same_told_its_core_or_not():
    """The sweep told its core sums V and the sky-view factor there alone; the core's values
    are those of the sweep that sums every cell (radius 0: no crop, the same horizons)."""
    z = spectral_fractal(60, 70, seed=2, relief=300.0)
    g = GridGeometry.projected(60, 10.0, 10.0)
    core = (12, 47, 9, 61)
    told = sky_radiance(z, g, 16, sweep=HorizonSweep(z, g, core=core))
    whole = sky_radiance(z, g, 16, sweep=HorizonSweep(z, g))
    for a, b in zip(told, whole):
        np.testing.assert_array_equal(a[_inside(core)], b[_inside(core)])
        assert np.isfinite(b[_inside(core)]).all()


@pytest.mark.parametrize("radius", [0.0, 150.0])
def test_negative_openness_of_a_core_is_the_same_told_its_core_or_not(radius):
    """The sweep of -z told the tile's core (a crop with a window, the sums over the core):
    the core's negative openness is that of the sweep over every cell."""
    z = spectral_fractal(60, 70, seed=7, relief=300.0)
    g = GridGeometry.projected(60, 10.0, 10.0)
    core = (12, 47, 9, 61)
    told = negative_openness_tile(z, g, 16, radius=radius, core=core)
    whole = negative_openness_tile(z, g, 16, radius=radius)
    np.testing.assert_array_equal(told[_inside(core)], whole[_inside(core)])
    assert np.isfinite(whole[_inside(core)]).all()
