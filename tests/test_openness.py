"""Topographic openness from sector horizons (core/sky/openness.py; Yokoyama et al. 2002). No QGIS.

Horizons here come from closed forms or from an independent ray march over an analytic height
function (``ray_horizon``: the largest and the smallest elevation tangent of samples every
``step`` out to the radius), never from the code under test.
"""
import math

import numpy as np
import pytest

import _pkg  # noqa: F401  (registers the checkout as package 'skyshade')
from skyshade.core.sky.openness import openness


def positive_openness(H, unknown="exclude", weights=None):
    """Positive openness (degrees) from the horizons of the surface z itself."""
    return openness(H, unknown, weights)


def negative_openness(H_inverted, unknown="exclude", weights=None):
    """Negative openness (degrees) from the horizons of the inverted surface ``-z``.

    The same formula: ``90 - beta'`` with ``beta'`` the horizon of ``-z``, i.e.
    ``90 +`` the lowest elevation angle of z (negative below the horizontal).
    Pass the sweep of ``-z``.
    """
    return openness(H_inverted, unknown, weights)


def centres(ns):
    return (np.arange(ns) + 0.5) * (2.0 * math.pi / ns)


def ray_horizon(zfun, x0, y0, phis, radius, step, lowest=False):
    """Horizon tangents (or, with lowest, the lowest elevation tangents) along each azimuth."""
    s = np.arange(1, int(radius / step) + 1) * step
    x = x0 + np.sin(phis)[:, None] * s[None, :]
    y = y0 + np.cos(phis)[:, None] * s[None, :]
    t = (zfun(x, y) - zfun(np.array(x0), np.array(y0))) / s[None, :]
    return (t.min(axis=1) if lowest else t.max(axis=1))[:, None, None]


def test_flat_plain_is_90():
    H = np.zeros((48, 3, 4))
    assert np.array_equal(positive_openness(H), np.full((3, 4), 90.0))
    assert np.array_equal(negative_openness(H), np.full((3, 4), 90.0))


@pytest.mark.parametrize("slope, aspect", [(10, 0), (30, 37), (60, 200)])
def test_tilted_plane_is_90_both_ways(slope, aspect):
    """Along phi the plane's horizon is atan(G cos(phi - a)); opposite sectors cancel."""
    G = math.tan(math.radians(slope))
    a = math.radians(aspect)
    phi = centres(48)
    H = (G * np.cos(phi - a))[:, None, None]
    assert abs(positive_openness(H)[0, 0] - 90.0) < 1e-12
    # from a ray march of the plane and of the inverted plane
    z = lambda x, y: G * (x * math.sin(a) + y * math.cos(a))          # noqa: E731
    Hp = ray_horizon(z, 0.0, 0.0, phi, 50.0, 1.0)
    Hn = ray_horizon(lambda x, y: -z(x, y), 0.0, 0.0, phi, 50.0, 1.0)
    assert abs(positive_openness(Hp)[0, 0] - 90.0) < 1e-9
    assert abs(negative_openness(Hn)[0, 0] - 90.0) < 1e-9
    # not the sky-view convention: the downhill half is not clamped to the horizontal
    assert np.degrees(np.arctan(H.min())) < -0.99 * slope


def test_pit_axis_closed_form():
    D, R = 3.0, 2.0
    H = np.full((32, 1, 1), D / R)
    assert abs(positive_openness(H)[0, 0] - (90.0 - math.degrees(math.atan(D / R)))) < 1e-12
    # its negative openness: the inverted pit is a mesa whose flat top runs out to R
    z = lambda x, y: np.where(np.hypot(x, y) < R, -D, 0.0)              # noqa: E731
    Hn = ray_horizon(lambda x, y: -z(x, y), 0.0, 0.0, centres(32), 20.0, 0.01)
    assert abs(negative_openness(Hn)[0, 0] - 90.0) < 1e-12
    Hp = ray_horizon(z, 0.0, 0.0, centres(32), 20.0, 0.001)
    assert abs(positive_openness(Hp)[0, 0] - (90.0 - math.degrees(math.atan(D / R)))) < 0.05


def mean_atan_abs_sin(k, n=200001):
    """(1/2pi) int_0^2pi atan(k |sin phi|) dphi, in degrees, by the midpoint rule."""
    phi = (np.arange(n) + 0.5) * (0.5 * math.pi / n)
    return float(np.degrees(np.arctan(k * np.sin(phi))).mean())


@pytest.mark.parametrize("depth, width", [(1.0, 1.0), (3.0, 1.0), (0.5, 2.0)])
def test_canyon_floor(depth, width):
    """Midpoint of an infinite canyon: 90 - mean atan(2H/W |sin phi|), the integral; 720 sectors."""
    k = 2.0 * depth / width
    phi = centres(720)
    H = (k * np.abs(np.sin(phi)))[:, None, None]
    expect = 90.0 - mean_atan_abs_sin(k)
    assert abs(positive_openness(H)[0, 0] - expect) < 2e-3       # the kinks at sin = 0
    # a ray march over the canyon (walls as steep ramps of 1e-4 W) agrees
    z = lambda x, y: depth * np.clip((np.abs(x) - width / 2) / (1e-4 * width), 0.0, 1.0)  # noqa
    # 48 sectors: the wall nearest the axis is 7.7 W away, inside the 10 W radius
    Hr = ray_horizon(z, 0.0, 0.0, centres(48), 10.0 * width, 1e-4 * width)
    Hc = (k * np.abs(np.sin(centres(48))))[:, None, None]
    assert abs(positive_openness(Hr)[0, 0] - positive_openness(Hc)[0, 0]) < 0.05
    # the inverted canyon is a ridge of flat top: nothing rises above the cell's level
    Hn = ray_horizon(lambda x, y: -z(x, y), 0.0, 0.0, centres(48), 10.0 * width, 1e-4 * width)
    assert abs(negative_openness(Hn)[0, 0] - 90.0) < 1e-12


@pytest.mark.parametrize("x0", [0.0, 0.3, 1.1])
def test_negative_openness_is_the_lowest_angle_definition(x0):
    """Negative openness from the sweep of -z equals Yokoyama's mean(90 + lowest angle of z)."""
    z = lambda x, y: 2.0 * np.exp(-(x / 1.5) ** 2) * np.cos(0.3 * y)   # noqa: E731  a bump
    phi = centres(64)
    Hn = ray_horizon(lambda x, y: -z(x, y), x0, 0.2, phi, 12.0, 0.01)
    low = ray_horizon(z, x0, 0.2, phi, 12.0, 0.01, lowest=True)
    direct = 90.0 + np.degrees(np.arctan(low)).mean()
    assert abs(negative_openness(Hn)[0, 0] - direct) < 1e-9
    # the bump's crest is more than 90 open above, less below; away from it the slope dominates
    if x0 == 0.0:
        assert positive_openness(ray_horizon(z, x0, 0.2, phi, 12.0, 0.01))[0, 0] > 90.0
        assert negative_openness(Hn)[0, 0] < 90.0


@pytest.mark.parametrize("x0", [0.0, 0.7])
def test_symmetry_z_to_minus_z(x0):
    """A profile and its mirror image -z swap positive and negative openness.

    Each side by its own definition: positive openness from the highest angles (the sweep's
    horizons), negative openness of the mirror image from its lowest angles (90 + mean delta).
    """
    z = lambda x, y: np.abs(x) ** 1.5 - 0.2 * x * x                      # noqa: E731
    mz = lambda x, y: -z(x, y)                                          # noqa: E731
    phi = centres(48)
    pos_valley = positive_openness(ray_horizon(z, x0, 0.0, phi, 5.0, 0.005))[0, 0]
    pos_ridge = positive_openness(ray_horizon(mz, x0, 0.0, phi, 5.0, 0.005))[0, 0]
    neg_by_lowest = lambda f: 90.0 + np.degrees(np.arctan(                # noqa: E731
        ray_horizon(f, x0, 0.0, phi, 5.0, 0.005, lowest=True))).mean()
    assert abs(pos_valley - neg_by_lowest(mz)) < 1e-12
    assert abs(pos_ridge - neg_by_lowest(z)) < 1e-12
    assert pos_valley < 90.0 < pos_ridge
    if x0 == 0.0:
        # positive + negative = 180 only where each ray's highest and lowest angles coincide
        # (planes, straight V's); a curved profile breaks it
        assert abs(pos_valley + neg_by_lowest(z) - 180.0) > 0.1


def test_minus_inf_and_nan():
    H = np.zeros((4, 2, 3))
    H[:2, 0, 0] = -np.inf          # half the directions run off the raster
    H[:, 0, 1] = -np.inf           # all of them
    H[:, 0, 2] = 1.0               # 45 deg everywhere
    H[0, 0, 2] = -np.inf
    H[1, 1, 0] = np.nan            # nodata
    H[:, 1, 1] = -1.0
    H[:, 1, 2] = np.inf            # a vertical wall
    ex = openness(H)
    hz = openness(H, unknown="horizontal")
    assert ex[0, 0] == 90.0 and hz[0, 0] == 90.0
    # no direction known (a one-row raster's cells): the open plane V sees there (issue 25)
    assert ex[0, 1] == 90.0 and hz[0, 1] == 90.0
    assert ex[0, 2] == 45.0 and abs(hz[0, 2] - (90.0 - 3 * 45.0 / 4)) < 1e-12
    assert np.isnan(ex[1, 0]) and np.isnan(hz[1, 0])
    assert ex[1, 1] == 135.0
    assert ex[1, 2] == 0.0
    with pytest.raises(ValueError, match="unknown must be one of"):
        openness(H, unknown="zero")


def test_unequal_sector_weights():
    """Unequal sectors (a sky's refined sectors) weigh each direction by its width."""
    H = np.array([1.0, 0.0, 0.0, -1.0])[:, None, None]        # 45, 0, 0, -45 degrees
    assert openness(H)[0, 0] == 90.0
    w = np.array([0.5, 0.25, 0.125, 0.125])
    assert abs(openness(H, weights=w)[0, 0] - (90.0 - (0.5 * 45 - 0.125 * 45))) < 1e-12
    H2 = H.copy()
    H2[0] = -np.inf
    assert abs(openness(H2, weights=w)[0, 0] - (90.0 + 0.125 * 45 / 0.5)) < 1e-12
    assert abs(openness(H2, "horizontal", w)[0, 0] - (90.0 + 0.125 * 45)) < 1e-12
    with pytest.raises(ValueError, match="one per sector"):
        openness(H, weights=w[:3])


# -- per-sector accumulation on the sweep (core/sky/openness.py, core/kernels/horizon_sums.py) --------
# These run the sweep; the truth is openness() of the stacked sector horizons above, or a closed
# form.


def _sweep_stack(sweep, n_sectors):
    from skyshade.core.horizon.direction import sector_azimuths

    return np.stack([sweep.horizon_tan(phi) for phi in sector_azimuths(n_sectors)])


def _fractal_with_holes():
    from synthetic import fractal_dem

    z, g = fractal_dem(70, 90, relief=400.0, cell=10.0, seed=5)
    z[20:26, 30:41] = np.nan
    return z, g


def test_sums_equal_openness_of_the_stacked_sectors():
    from skyshade.core.horizon.horizons import HorizonSweep, sky_radiance
    from skyshade.core.sky.openness import OpennessSums, inverted_sweep, negative_openness_tile

    z, g = _fractal_with_holes()
    ns = 16
    sums = OpennessSums(z.shape)
    sky_radiance(z, g, ns, radius=250.0, horizon_sink=lambda i, H: sums.add(H))
    stack = _sweep_stack(HorizonSweep(z, g, radius=250.0), ns)
    ref = openness(stack)
    assert np.array_equal(np.isnan(sums.degrees()), np.isnan(ref))
    assert np.nanmax(np.abs(sums.degrees() - ref)) < 1e-9
    neg = negative_openness_tile(z, g, ns, radius=250.0)
    ref_n = negative_openness(_sweep_stack(inverted_sweep(z, g, radius=250.0), ns))
    assert np.array_equal(np.isnan(neg), np.isnan(ref_n))
    assert np.nanmax(np.abs(neg - ref_n)) < 1e-9
    # and they are not the same thing: the fractal's ridges and valleys differ
    assert np.nanmax(np.abs(neg - ref)) > 10.0


def test_sky_view_only_is_the_same_bits_without_v():
    from skyshade.core.horizon.horizons import sky_radiance

    z, g = _fractal_with_holes()
    V, S = sky_radiance(z, g, 16, radius=300.0)
    V2, S2 = sky_radiance(z, g, 16, radius=300.0, radiance=False)
    assert V2 is None and np.array_equal(S, S2, equal_nan=True)
    assert sky_radiance(z, g, 8, radiance=False, sky_view=False) == (None, None)


def test_negative_openness_with_curvature_on_a_plain():
    """A level plain on a curved earth falls away ahead: tan(beta) = -d / 2R at distance d.
    Positive openness: 90 + the nearest sample's tiny drop; negative: 90 - atan(L / 2R) at the
    radius L (the sweep of -z sees the far plain rising)."""
    from skyshade.core.geometry import EARTH_RADIUS, GridGeometry
    from skyshade.core.horizon.horizons import sky_radiance
    from skyshade.core.sky.openness import OpennessSums, negative_openness_tile

    n, cell, L = 321, 100.0, 12000.0
    z = np.zeros((n, n))
    g = GridGeometry.projected(n, cell, cell)
    sums = OpennessSums(z.shape)
    sky_radiance(z, g, 16, radius=L, curvature=True, horizon_sink=lambda i, H: sums.add(H))
    c = n // 2
    assert abs(sums.degrees()[c, c] - 90.0) < 0.01
    neg = negative_openness_tile(z, g, 16, radius=L, curvature=True)[c, c]
    expect = 90.0 - math.degrees(math.atan(L / (2.0 * EARTH_RADIUS)))     # 89.946
    assert abs(neg - expect) < 0.1 * (90.0 - expect), (neg, expect)
