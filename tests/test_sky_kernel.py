"""The table kernel of non-uniform skies through the sweep (core/kernels/sky_tables.py, method §2).

* the kernel reproduces the NumPy reference ``sector_term`` of tests/sky_reference.py (to
  1e-12) for every band, equal and refined sectors, nodata;
* the uniform sky keeps the closed-form kernel: its output is unchanged bit for bit;
* each sky through ``sky_radiance`` on the closed-form rasters (plane, canyon, pit of
  tests/synthetic.py) is within 2e-3 of equation 1 integrated by brute force over the hemisphere
  above the raster's analytic horizon (tests/test_skies.py's integrator).
No QGIS.
"""
import math

import numpy as np
import pytest

import _pkg  # noqa: F401  (registers the checkout as package 'skyshade')
import synthetic as syn
from skyshade.core.geometry import GridGeometry
from skyshade.core.horizon.horizons import SECTOR_MAX, SECTOR_MEAN, HorizonSweep, sky_radiance
from skyshade.core.sky.sky_model import parse_sky
from skyshade.core.sky.sky_tables import sweep_tables
from sky_reference import sky_radiance_from_horizons
from test_skies import SKIES, brute_v, sky

COLOURED = "spot:100,30,400,1;spot:200,70,50,0.5,rgb=0.2/0.5/1;overcast:0.3"


def rough(n=70, m=80, seed=3):
    z = syn.spectral_fractal(n, m, seed=seed, relief=60.0)
    z[30:33, 40:42] = np.nan
    return z, GridGeometry.projected(n, 2.0, 2.0)


@pytest.mark.parametrize("spec", ["overcast", "spot:315,45,400,1", COLOURED])
def test_kernel_reproduces_the_reference(spec):
    z, g = rough()
    tb = sweep_tables(spec, 16)
    H = {}
    V, SVF = sky_radiance(z, g, 16, sky=tb, horizon_sink=lambda i, h: H.__setitem__(i, h.copy()))
    assert sorted(H) == list(range(tb.n_sectors))
    P = HorizonSweep(z, g).P
    Q = HorizonSweep(z, g).Q
    ref = sky_radiance_from_horizons(np.stack([H[i] for i in range(tb.n_sectors)]), P, Q,
                                     None, tb)
    V = V.reshape(ref.shape)
    assert np.array_equal(np.isnan(V), np.isnan(ref))
    assert np.isnan(V[..., 31, 40]).all()
    assert np.nanmax(np.abs(V - ref)) < 1e-12
    assert V.shape[0] == (3 if "rgb" in spec else 1)
    # refined sectors where a narrow spot needs them; the overcast sky keeps the 16
    assert (tb.n_sectors > 16) == ("spot" in spec)


def test_uniform_sky_unchanged_bit_for_bit():
    z, g = rough()
    for sv in (0, SECTOR_MEAN, SECTOR_MAX):
        V0, S0 = sky_radiance(z, g, 16, sv)
        for spec in ("uniform", "uniform:3", parse_sky("uniform:0.5,rgb=1/0.5/0.2")):
            assert sweep_tables(spec, 16) is None
            V1, S1 = sky_radiance(z, g, 16, sv, sky=spec)
            assert V1.shape == V0.shape
            assert np.array_equal(V0, V1, equal_nan=True) and np.array_equal(S0, S1,
                                                                            equal_nan=True)


def test_sky_view_factor_does_not_depend_on_the_sky():
    z, g = rough()
    _, S0 = sky_radiance(z, g, 16)
    _, S1 = sky_radiance(z, g, 16, sky="overcast")
    assert np.nanmax(np.abs(S0 - S1)) < 1e-12


@pytest.mark.parametrize("mode", [SECTOR_MEAN, SECTOR_MAX])
def test_sub_ray_modes_take_a_sky(mode):
    case = syn.tilted_plane(30, 37)
    z, g, pts = case
    p, q = case.normal(*pts[0][:2])
    want = {s: brute_v(sky(s), p, q, lambda f: case.horizon(0, 0, f))
            for s in ("overcast", "spot:315,45,50,1")}
    for spec, v in want.items():
        V, _ = sky_radiance(z, g, 16, mode, sky=spec)
        for r, c, _ in pts:
            assert abs(V[r, c] - v[0]) < 2e-3, (spec, mode, V[r, c], v)


CASES = {
    "plane 30 toward 37": lambda: syn.tilted_plane(30, 37),
    "plane 45 toward 200": lambda: syn.tilted_plane(45, 200),
    "smooth canyon east-west": lambda: syn.smooth_canyon(orientation="ew",
                                                         min_ray_angle=math.pi / 48),
    "pit": lambda: syn.cylindrical_pit(),
}


@pytest.fixture(scope="module")
def built():
    return {k: f() for k, f in CASES.items()}


@pytest.mark.slow
@pytest.mark.parametrize("spec", SKIES)
@pytest.mark.parametrize("name", list(CASES))
def test_each_sky_on_closed_form_rasters(built, spec, name):
    """sky_radiance at the default 48 sectors (refined for spots) vs the hemisphere integral.

    The smooth canyon (tests/synthetic.py) rather than the one-cell-ramp one: there the
    raster's horizon differs from the analytic wall by up to 1.2 deg at oblique azimuths (a
    10-cell canyon), which averages out under the uniform sky (6.6e-4) but not under a narrow
    spot whose light grazes the wall (3.4e-3 for n = 50 at 48 and at 96 sectors alike).
    """
    case = built[name]
    z, g, pts = case
    V, _ = sky_radiance(z, g, 48, sky=spec)
    V = V.reshape((-1,) + z.shape)
    worst = 0.0
    for r, c, _ in pts[::2]:
        p, q = case.normal(r, c)
        want = brute_v(sky(spec), p, q, lambda f: case.horizon(r, c, f), n_phi=1024)
        worst = max(worst, float(np.abs(V[:, r, c] - want).max()))
    assert worst < 2e-3, (spec, name, worst)
