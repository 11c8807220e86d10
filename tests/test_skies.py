"""Sky models, their sector tables and source weights (core/sky/sky_model.py, core/sky/sky_tables.py,
core/sky/sky_weights.py; method.html sections 2 and 7; paper 2.1, 2.2, 3.2.2).

The reference here is independent of the tables: equation 1 integrated by brute force over the
visible hemisphere, ``V = (1/pi) int L max(0, cos gamma) cos theta dtheta dphi`` for theta above
``max(Theta(phi), 0, atan g(phi))`` with the scene's exact horizon function, at 2048 azimuths and
600 Gauss points per azimuth, divided by the same integral over an open plain. No QGIS.
"""
import functools
import math

import numpy as np
import pytest

import _pkg  # noqa: F401  (registers the checkout as package 'skyshade')
from skyshade.core.sky import sky_model, sky_tables, sky_weights
from skyshade.core.sky.sky_model import parse_sky
from skyshade.core.sky.sky_tables import DEFAULT_TOL, refined_sector_bounds, sector_tables
from skyshade.core.sky.sky_weights import sky_samples_for_count, source_weights
from sky_reference import sky_radiance_from_horizons, uniform_closed_form

HP = 0.5 * math.pi
SKIES = [
    "uniform",
    "overcast",
    "spot:315,45,10,1",
    "spot:322,41,50,1",
    "spot:315,45,400,1",
    "spot:100,30,400,1;spot:200,70,50,0.5,rgb=0.2/0.5/1;overcast:0.3",
]


@functools.lru_cache(maxsize=None)
def tables(spec, n_sectors, n_angles=None):
    return sector_tables(spec, n_sectors, n_angles)


@functools.lru_cache(maxsize=None)
def sky(spec):
    return parse_sky(spec)


# --------------------------------------------------------------------------- brute force

def brute(sky_, p, q, horizon, n_phi=2048, n_sub=150):
    """Equation 1 on the hemisphere, unnormalised, per band (module docstring)."""
    phi = (np.arange(n_phi) + 0.5) * (2.0 * math.pi / n_phi)
    g = p * np.sin(phi) + q * np.cos(phi)
    lo = np.maximum(np.maximum(horizon(phi), 0.0), np.arctan(g))
    x, w = np.polynomial.legendre.leggauss(4)
    e = np.linspace(0.0, 1.0, n_sub + 1)
    h = np.diff(e)[:, None]
    xs = (e[:-1, None] + h * 0.5 * (x + 1.0)).ravel()
    ws = (h * 0.5 * w).ravel()
    th = lo[:, None] + (HP - lo)[:, None] * xs[None, :]
    wt = (HP - lo)[:, None] * ws[None, :]
    cg = (np.sin(th) - g[:, None] * np.cos(th)) / math.sqrt(1.0 + p * p + q * q)
    L = sky_.radiance(th, phi[:, None])
    return (L * cg * np.cos(th) * wt).sum(axis=(1, 2)) * (2.0 / n_phi)


def open_sky(phi):
    return np.full_like(phi, -np.inf)


@functools.lru_cache(maxsize=None)
def brute_plain(sky_, n_phi=2048):
    return brute(sky_, 0.0, 0.0, open_sky, n_phi=n_phi)


def brute_v(sky_, p, q, horizon, n_phi=2048):
    return brute(sky_, p, q, horizon, n_phi=n_phi) / brute_plain(sky_, n_phi)


def table_v(tb, p, q, horizon):
    H = np.tan(horizon(tb.azimuths))[:, None, None]
    return sky_radiance_from_horizons(H, np.array([[p]]), np.array([[q]]), None, tb)[:, 0, 0]


def pq(slope_deg, aspect_deg):
    """Gradient of a plane rising toward azimuth aspect_deg with the given slope."""
    t = math.tan(math.radians(slope_deg))
    a = math.radians(aspect_deg)
    return t * math.sin(a), t * math.cos(a)


def plane(p, q):
    """An open plane's own horizon: the plane itself, atan g(phi) (negative downhill)."""
    return lambda f: np.arctan(p * np.sin(f) + q * np.cos(f))


def canyon(depth, width, x, axis_deg=0.0):
    """Infinite canyon along axis_deg; the cell x across from its centre (toward axis + 90 deg)."""
    axis = math.radians(axis_deg)

    def h(f):
        s = np.sin(f - axis)
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(s > 0, np.arctan(depth * s / (width / 2 - x)),
                            np.where(s < 0, np.arctan(depth * -s / (width / 2 + x)), 0.0))
    return h


def pit(depth, radius, r=0.0, beta_deg=0.0):
    """Cylindrical pit; the cell r from the axis toward beta_deg. Its rim at d(phi) ahead."""
    beta = math.radians(beta_deg)

    def h(f):
        c, s = np.cos(f - beta), np.sin(f - beta)
        return np.arctan(depth / (-r * c + np.sqrt(radius * radius - (r * s) ** 2)))
    return h


SCENES = {
    "plane 30 toward 37": (*pq(30, 37), None),
    "plane 45 toward 200": (*pq(45, 200), None),
    "plane 10 toward 300": (*pq(10, 300), None),
    "canyon axis": (0.0, 0.0, canyon(1.0, 1.0, 0.0)),
    "canyon off-centre, axis 30": (0.0, 0.0, canyon(1.0, 1.0, 0.25, 30.0)),
    "pit axis": (0.0, 0.0, pit(1.0, 2.0)),
    "pit off-axis": (0.0, 0.0, pit(1.0, 2.0, 1.2, 60.0)),
    "slope inside a pit": (0.3, -0.2, pit(0.5, 2.0)),
}


# --------------------------------------------------------------------------- tables

@pytest.mark.parametrize("ns", [8, 48, 97])
def test_uniform_tables_are_the_closed_form(ns):
    tb = tables("uniform", ns)
    A, sB = uniform_closed_form(tb.nodes, ns)
    v = tb.values[:, 0]
    assert v.shape == (ns, tb.n_angles + 1, 3) and tb.values.flags.c_contiguous
    assert np.abs(v[..., 0] - A).max() < 1e-9
    assert np.abs(v[..., 1] - np.sin(tb.azimuths)[:, None] * sB).max() < 1e-9
    assert np.abs(v[..., 2] - np.cos(tb.azimuths)[:, None] * sB).max() < 1e-9
    # the closed form itself: A = cos^2 T, B = (2) int_T^(pi/2) cos^2 = pi/2 - T - sin T cos T
    assert A[0] == 1.0 and abs(sB[-1]) < 1e-15
    # with sinc -> 1 the closed form of method section 2: at T = 0, B = pi/2
    assert abs(sB[0] / (math.sin(math.pi / ns) / (math.pi / ns)) - HP) < 1e-15


@pytest.mark.parametrize("ns", [8, 48])
def test_centre_slope_tables_are_the_code_closed_form(ns):
    """slope="centre": uniform tables = method section 2's cos^2 T and pi/2 - T - sin T cos T."""
    tb = sector_tables("uniform", ns, slope="centre")
    T = tb.nodes
    B = HP - T - np.sin(T) * np.cos(T)
    v = tb.values[:, 0]
    assert np.abs(v[..., 0] - np.cos(T) ** 2).max() < 1e-9
    assert np.abs(v[..., 1] - np.sin(tb.azimuths)[:, None] * B).max() < 1e-9
    assert np.abs(v[..., 2] - np.cos(tb.azimuths)[:, None] * B).max() < 1e-9
    # and V is the closed form's on random cells, to the interpolation error
    rng = np.random.default_rng(3)
    P, Q = rng.normal(0, 0.5, (2, 30, 30))
    H = np.tan(rng.uniform(-0.3, 1.4, (ns, 30, 30)))
    phi = tb.azimuths[:, None, None]
    g = P * np.sin(phi) + Q * np.cos(phi)
    t = np.maximum(np.maximum(H, 0.0), g)
    c2 = 1.0 / (1.0 + t * t)
    cd = 1.0 / np.sqrt(1.0 + P * P + Q * Q)
    closed = (cd * c2 - g * cd * (HP - np.arctan(t) - t * c2)).mean(axis=0)
    got = sky_radiance_from_horizons(H, P, Q, None, tb)[0]
    assert np.abs(got - closed).max() < tb.interp_error + 1e-12
    assert np.abs(got - closed).max() > 0          # interpolated, not the closed form itself
    with pytest.raises(ValueError, match="slope must be"):
        sector_tables("uniform", ns, slope="middle")


@pytest.mark.parametrize("spec", SKIES + ["uniform:2,rgb=1/0.5/0.1", "overcast:1,rgb=0.1/1/1"])
def test_open_plain_is_one_in_every_band(spec):
    tb = tables(spec, 24)
    H = np.stack([np.full((2, 3), -np.inf), np.zeros((2, 3))] * 12)    # -inf and 0: both open
    V = sky_radiance_from_horizons(H, np.zeros((2, 3)), np.zeros((2, 3)), None, tb)
    assert V.shape == (sky(spec).bands, 2, 3)
    assert np.abs(V - 1.0).max() < 1e-12
    # and the brute force agrees that the normalised radiance lights a plain with 1
    assert np.abs(brute(sky(spec), 0.0, 0.0, open_sky) - 1.0).max() < 1e-6


@pytest.mark.parametrize("spec", ["overcast", "spot:315,45,400,1", "spot:100,80,400,1",
                                  "spot:315,5,400,1", "spot:20,60,10,1"])
def test_quadrature_converged(spec):
    """Doubling every subdivision changes nothing; the 2-D tables meet the 1-D plain response."""
    comp = sky(spec).components[0]
    for n in (512, 4096):
        raw = sky_tables._raw_tables(comp, 16, n)
        raw2 = sky_tables._raw_tables(comp, 16, n, refine=2)
        assert np.abs(raw - raw2).max() < 1e-9 * np.abs(raw).max()
    assert np.abs(raw - raw2).max() < 1e-9 * np.abs(raw).max()
    assert abs(raw[:, 0, 0].mean() - comp.plain_response()) < 1e-9 * comp.plain_response()


def test_spot_plain_response_closed_form_at_the_zenith():
    # a zenith spot: (1/pi) 2 pi int sin^n(theta) sin(theta) cos(theta) dtheta = 2/(n + 2)
    for n in (10.0, 50.0, 400.0):
        c = sky_model._spot_c(0.0, 90.0, n)
        assert abs(c.plain_response() - 2.0 / (n + 2.0)) < 1e-12


@pytest.mark.parametrize("spec", ["uniform", "overcast", "spot:315,45,50,1", "spot:315,45,400,1",
                                  SKIES[-1]])
def test_interpolation_error_in_v_below_tolerance(spec):
    """Linear interpolation on the chosen grid vs tables 4x finer, on random cells and horizons."""
    ns = 8
    tb = tables(spec, ns)
    fine = tables(spec, ns, 4 * tb.n_angles)
    assert tb.interp_error <= DEFAULT_TOL
    rng = np.random.default_rng(1)
    shape = (40, 50)
    P = rng.normal(0.0, 0.6, shape)
    Q = rng.normal(0.0, 0.6, shape)
    H = np.tan(rng.uniform(-0.2, 1.5, (ns,) + shape))
    dv = np.abs(sky_radiance_from_horizons(H, P, Q, None, tb)
                - sky_radiance_from_horizons(H, P, Q, None, fine))
    assert dv.max() < DEFAULT_TOL
    assert dv.max() <= 1.05 * tb.interp_error
    # the bound is not vacuous: a grid 4x coarser misses it
    if tb.n_angles >= 64:
        assert tables(spec, ns, tb.n_angles // 4).interp_error > DEFAULT_TOL


def test_grid_grows_with_the_spot_exponent():
    n = [tables(s, 16).n_angles for s in ("uniform", "spot:315,45,10,1", "spot:315,45,50,1",
                                         "spot:315,45,400,1")]
    assert n == sorted(n) and n[0] <= 512 and n[-1] >= 2048


# --------------------------------------------------------------------------- against equation 1

@pytest.mark.parametrize("spec", SKIES)
@pytest.mark.parametrize("scene", list(SCENES))
def test_each_sky_matches_the_hemisphere_integral(spec, scene):
    p, q, h = SCENES[scene]
    h = h if h is not None else plane(p, q)
    dv = np.abs(table_v(tables(spec, 96), p, q, h) - brute_v(sky(spec), p, q, h))
    assert dv.max() < 2e-3, (spec, scene, dv)


@pytest.mark.parametrize("spec", SKIES)
@pytest.mark.parametrize("scene", ["pit axis", "gentle slope inside a pit", "plane 45 toward 200"])
def test_tables_exact_when_the_horizon_is_constant(spec, scene):
    """A constant horizon leaves only the tables, and the clamp atan g(phi_i) where it acts."""
    if scene == "gentle slope inside a pit":
        p, q, h = 0.1, -0.07, pit(0.5, 2.0)          # |g| < 0.13 < tan(horizon): no clamp
    else:
        p, q, h = SCENES[scene]
        h = h if h is not None else plane(p, q)
    dv = np.abs(table_v(tables(spec, 48), p, q, h) - brute_v(sky(spec), p, q, h)).max()
    tol = 1e-5 if scene != "plane 45 toward 200" else 2e-4      # the clamp atan g at sector centres
    assert dv < tol, (spec, scene, dv)


def test_slope_term_needs_the_sin_cos_pair():
    """A narrow spot off its sector's centre, on a slope: the centre's g(phi_i) alone is wrong.

    The sector-centre approximation takes the slope g(phi) = p sin phi + q cos phi at phi_i over
    the whole sector; formed here by direct quadrature of the spot, it misses equation 1 by
    more than 5e-3, where the (Bs, Bc) pair is within 1e-5.
    """
    spec = "spot:296,40,400,1"        # 16 sectors of 22.5 deg: the spot 7.75 deg off 303.75
    p, q = pq(30.0, 215.0)            # rising across the spot's direction
    h = pit(0.5, 2.0)
    tb = tables(spec, 16)
    v_pair = table_v(tb, p, q, h)[0]
    v_ref = brute_v(sky(spec), p, q, h)[0]
    comp = sky(spec).components[0]
    # the centre approximation, by quadrature of the same sky
    ns, D = 16, 2 * math.pi / 16
    acc = 0.0
    for i in range(ns):
        phi_i = (i + 0.5) * D
        ph = np.linspace(i * D, (i + 1) * D, 401)[:-1] + D / 800
        T = max(math.atan(math.tan(h(np.array([phi_i]))[0])), 0.0,
                math.atan(p * math.sin(phi_i) + q * math.cos(phi_i)))
        th = np.linspace(T, HP, 2001)
        th = 0.5 * (th[1:] + th[:-1])
        dth = (HP - T) / 2000
        L = comp.radiance(th[:, None], ph[None, :]) / comp.plain_response()
        g_i = p * math.sin(phi_i) + q * math.cos(phi_i)
        cg = (np.sin(th) - g_i * np.cos(th))[:, None] / math.sqrt(1 + p * p + q * q)
        acc += (L * cg * np.cos(th)[:, None]).sum() * dth * (D / 400) / math.pi
    assert abs(v_pair - v_ref) < 1e-5
    assert abs(acc - v_ref) > 2e-2


def test_unequal_sectors():
    """Bounds instead of a count: equal bounds give the same tables; weights are the widths."""
    b = np.arange(25) * (2 * math.pi / 24)
    t1, t2 = tables("spot:315,45,50,1", 24), sector_tables("spot:315,45,50,1", b)
    assert np.abs(t1.values - t2.values).max() < 1e-14 and t1.n_angles == t2.n_angles
    assert np.allclose(t2.weights, 1 / 24) and np.allclose(t2.azimuths, t1.azimuths)
    with pytest.raises(ValueError, match="spanning exactly"):
        sector_tables("overcast", b[:-1])
    with pytest.raises(ValueError, match="increasing"):
        sector_tables("overcast", b[::-1])
    # smooth skies are not refined; a narrow spot's sectors are, and only near it
    assert np.array_equal(refined_sector_bounds("overcast;spot:0,85,400,1", 48),
                          sky_tables._sector_bounds(48))
    rb = refined_sector_bounds("spot:315,45,400,1", 48)
    w = np.diff(rb)
    assert len(rb) - 1 > 48 and abs(rb[-1] - 2 * math.pi) < 1e-12
    D = 2 * math.pi / 48
    mid = 0.5 * (rb[1:] + rb[:-1])
    dist = np.abs((mid - math.radians(315) + math.pi) % (2 * math.pi) - math.pi)
    split = w < 0.99 * D
    sigma_az = 1 / math.sqrt(401) / math.cos(math.radians(45))
    assert split.sum() >= 8 and w[split].max() <= sigma_az / 2 + 1e-12
    assert dist[split].max() < math.asin(math.sin(4 / math.sqrt(401)) / math.cos(math.radians(45))) + D
    assert np.allclose(w[~split], D) and dist[~split].min() > 0.2


@pytest.mark.parametrize("spec", ["spot:315,45,400,1", "spot:322,41,50,1"])
@pytest.mark.parametrize("scene", ["canyon axis", "canyon off-centre, axis 30", "slope inside a pit"])
def test_refined_sectors_follow_a_narrow_spot(spec, scene):
    """Where the horizon varies across a sector, finer sectors at the spot cut the error."""
    p, q, h = SCENES[scene]
    ref = brute_v(sky(spec), p, q, h)
    tb = sector_tables(spec, refined_sector_bounds(spec, 48))
    H = np.tan(h(tb.azimuths))[:, None, None]
    v = sky_radiance_from_horizons(H, np.array([[p]]), np.array([[q]]), None, tb)[:, 0, 0]
    plain = sky_radiance_from_horizons(np.full((tb.n_sectors, 1, 1), -np.inf), np.zeros((1, 1)),
                                         np.zeros((1, 1)), None, tb)
    assert abs(plain[0, 0, 0] - 1.0) < 1e-12
    err = np.abs(v - ref).max()
    err48 = np.abs(table_v(tables(spec, 48), p, q, h) - ref).max()
    assert err < 8e-4 and (err < err48 / 3 or err48 < 1e-5), (err, err48)


# --------------------------------------------------------------------------- the skies themselves

@pytest.mark.parametrize("depth", [0.25, 1.0, 3.0])
def test_overcast_in_a_pit_closed_form_and_brighter_than_uniform(depth):
    """Horizon Theta0 on flat ground: uniform cos^2; overcast (3/7) cos^2 + (4/7)(1 - sin^3)."""
    t0 = math.atan(depth / 2.0)
    h = pit(depth, 2.0)
    vo = table_v(tables("overcast", 48), 0.0, 0.0, h)[0]
    vu = table_v(tables("uniform", 48), 0.0, 0.0, h)[0]
    assert abs(vu - math.cos(t0) ** 2) < 1e-5
    assert abs(vo - (3 / 7 * math.cos(t0) ** 2 + 4 / 7 * (1 - math.sin(t0) ** 3))) < 1e-5
    assert vo > vu + 5e-3            # the hidden sky near the horizon is the dim part


@pytest.mark.parametrize("slope", [30.0, 60.0])
def test_overcast_darker_than_uniform_on_a_steep_open_slope(slope):
    """A steep slope sees the dim horizon instead of the bright zenith."""
    p, q = pq(slope, 120.0)
    vo = table_v(tables("overcast", 48), p, q, plane(p, q))[0]
    vu = table_v(tables("uniform", 48), p, q, plane(p, q))[0]
    assert vo < vu - 0.005
    assert abs(vu - (1 + math.cos(math.radians(slope))) / 2) < 5e-4


def soft_shadow(n, depths):
    tb = tables(f"spot:90,30,{n},1", 48)
    return np.array([table_v(tb, 0.0, 0.0, pit(d, 1.0))[0] for d in depths])


def test_spot_behind_a_wall_gives_a_soft_shadow():
    """The horizon rises through a spot at 30 deg: V falls smoothly, over a width ~ 1/sqrt(n)."""
    ang = np.radians(np.linspace(0.0, 60.0, 241))
    depths = np.tan(ang)
    widths = []
    for n in (50, 400):
        v = soft_shadow(n, depths)
        sigma = 1.0 / math.sqrt(n)
        assert np.all(np.diff(v) <= 1e-12) and v[0] > 0.999 and v[-1] < 1e-3
        assert 0.2 < np.interp(math.radians(30.0), ang, v) < 0.8          # half lit at its centre
        assert np.interp(math.radians(30.0) - 3 * sigma, ang, v) > 0.9
        assert np.interp(math.radians(30.0) + 3 * sigma, ang, v) < 0.1
        lo = np.interp(-0.9, -v, ang)     # where V crosses 0.9 and 0.1
        hi = np.interp(-0.1, -v, ang)
        widths.append(hi - lo)
        # soft: many steps in between, unlike a point source's single one
        assert np.count_nonzero((v > 0.05) & (v < 0.95)) > 5
    assert abs(widths[0] / widths[1] - math.sqrt(400 / 50)) < 0.3


def test_narrow_spot_approaches_a_point_source():
    """On an open slope V -> cos(gamma_c) / sin(altitude) (the hillshade of the spot's centre).

    cos(gamma) is linear in the direction, and the spot's mean direction is its centre, so the
    limit is reached exactly once the spot's tail clears the horizon and the tangent plane.
    """
    p, q = pq(35.0, 200.0)
    az, alt = math.radians(150.0), math.radians(40.0)
    cg = (math.sin(alt) - (p * math.sin(az) + q * math.cos(az)) * math.cos(alt)) \
        / math.sqrt(1 + p * p + q * q)
    point = cg / math.sin(alt)
    err = []
    for n in (50, 200, 800, 3200):
        s = parse_sky(f"spot:150,40,{n},1")
        err.append(abs(brute_v(s, p, q, plane(p, q), n_phi=4096)[0] - point))
    assert err[0] > 1e-3 and err[1] < err[0] / 100 and max(err[2:]) < 1e-12
    tb = tables("spot:150,40,800,1", 16)
    assert abs(table_v(tb, p, q, plane(p, q))[0] - point) < 1e-8     # interpolation at atan g


def test_rgb_bands_are_each_normalised_and_coloured():
    s = parse_sky("spot:90,30,50,1,rgb=1/0.2/0;spot:270,30,50,1,rgb=0/0.2/1")
    assert s.bands == 3
    # east-facing slope: the red source (east) dominates red, blue is dimmer; green in between
    p, q = pq(25.0, 270.0)      # rising to the west, facing east
    v = table_v(tables(s.spec(), 48), p, q, plane(p, q))
    assert v[0] > v[1] > v[2]
    vb = brute_v(s, p, q, plane(p, q))
    assert np.abs(v - vb).max() < 2e-4


# --------------------------------------------------------------------------- reference behaviour

def test_reference_nan_and_minus_inf():
    tb = tables("spot:315,45,50,1", 8)
    H = np.zeros((8, 2, 2))
    H[:, 0, 0] = -np.inf
    H[3, 0, 1] = np.nan
    P = np.zeros((2, 2))
    Q = np.zeros((2, 2))
    P[1, 1] = np.nan
    V = sky_radiance_from_horizons(H, P, Q, None, tb)[0]
    assert V[0, 0] == V[1, 0] and abs(V[0, 0] - 1.0) < 1e-12
    assert np.isnan(V[0, 1]) and np.isnan(V[1, 1])
    # a subset of sectors adds only theirs
    part = sky_radiance_from_horizons(H[[1, 5]], P, Q, [1, 5], tb)[0, 1, 0]
    assert abs(part - (tb.values[1, 0, 0, 0] + tb.values[5, 0, 0, 0]) / 8) < 1e-15
    with pytest.raises(ValueError, match="sector indices"):
        sky_radiance_from_horizons(H, P, Q, [0, 1], tb)
    with pytest.raises(ValueError, match="SectorTables of all"):
        sky_radiance_from_horizons(H[[1, 5]], P, Q, [1, 5], "overcast")
    # a spec is tabulated on the spot
    assert np.array_equal(sky_radiance_from_horizons(H, P, Q, None, "spot:315,45,50,1"), V[None],
                          equal_nan=True)


def test_reference_interpolates_linearly_at_nodes():
    tb = tables("overcast", 4, 16)
    k = 5
    H = np.full((4, 1, 1), math.tan(tb.nodes[k]))
    assert abs(tb.nodes[k] - math.atan2(k, 16 - k)) < 1e-15        # u = t/(1 + t) = k/n
    V = sky_radiance_from_horizons(H, np.zeros((1, 1)), np.zeros((1, 1)), None, tb)[0, 0, 0]
    assert abs(V - tb.values[:, 0, k, 0].mean()) < 1e-14


# ------------------------------------------------------------------------ multi-hillshade weights

def multi_hillshade(sky_, samples, p, q):
    W = source_weights(sky_, samples)
    src = samples.sources()
    az, th = src[:, 0], src[:, 1]
    G = np.maximum(0.0, (np.sin(th) - (p * np.sin(az) + q * np.cos(az)) * np.cos(th))
                   / math.sqrt(1 + p * p + q * q))
    return (W * G).sum(1) / (W * np.sin(th)).sum(1)


def test_narrow_spot_is_split_between_sources():
    """Off the source grid an n = 400 spot falls whole on one patch's source unless split."""
    smp = sky_samples_for_count(121)
    c = sky("spot:322,41,400,1").components[0]
    assert c.width < sky_weights.SPLIT_BELOW * smp.spacing
    whole = smp.sources()[:, 2] * sky_weights._patch_means(c, smp)
    split = sky_weights._split_spot(c, smp)
    # the same light in all
    assert abs(whole.sum() - split.sum()) < 1e-9 * whole.sum()
    assert np.count_nonzero(split > 1e-2 * split.max()) >= 4
    # and its mean direction kept: the weighted mean of the source vectors points at the spot
    src = smp.sources()
    vec = np.stack([np.cos(src[:, 1]) * np.sin(src[:, 0]), np.cos(src[:, 1]) * np.cos(src[:, 0]),
                    np.sin(src[:, 1])], axis=1)
    spot = np.array([math.cos(c.altitude) * math.sin(c.azimuth),
                     math.cos(c.altitude) * math.cos(c.azimuth), math.sin(c.altitude)])

    def miss(w):
        m = (w[:, None] * vec).sum(0)
        return math.degrees(math.acos(min(1.0, m @ spot / np.linalg.norm(m))))
    assert miss(split) < 1.0 < miss(whole)


def test_source_weights_uniform_unchanged():
    smp = sky_samples_for_count(121)
    W = source_weights("uniform", smp)
    assert W.shape == (1, 121) and np.array_equal(W[0], smp.sources()[:, 2])
    Wo = source_weights("overcast", smp)
    assert abs((Wo[0] * np.sin(smp.sources()[:, 1])).sum() - smp.plain_response()) > 1e-3
    # overcast weighs the zenith more, the horizon ring less
    assert Wo[0, -1] > W[0, -1] and Wo[0, 0] < W[0, 0]


@pytest.mark.parametrize("spec", ["uniform", "overcast", "spot:315,45,10,1", "spot:322,41,50,1",
                                  "spot:315,45,400,1", "spot:322,41,400,1", "spot:307,33,100,1",
                                  "spot:100,30,20,1,rgb=1/0.5/0.2;overcast:0.5"])
def test_source_weights_agree_with_the_tables_on_open_planes(spec):
    """On open planes the two techniques differ by the sources' quadrature alone.

    The uniform sky's own differences (0.9305 vs 0.9330 at 121 sources on a 30 deg plane, up to
    3.7e-3 on a 45 deg one) set the scale: 6e-3 at 121 sources, 2e-3 at 529.
    """
    tb = tables(spec, 96)
    for n, tol in ((121, 6e-3), (529, 2e-3)):
        smp = sky_samples_for_count(n)
        flat = multi_hillshade(sky(spec), smp, 0.0, 0.0)
        assert np.abs(flat - 1.0).max() < 1e-12
        for slope, aspect in ((30, 37), (45, 200), (20, 300)):
            p, q = pq(slope, aspect)
            dv = np.abs(multi_hillshade(sky(spec), smp, p, q) - table_v(tb, p, q, plane(p, q)))
            assert dv.max() < tol, (n, slope, aspect, dv)


# --------------------------------------------------------------------------- the text spec

def test_parse_round_trip_and_forms():
    for spec in SKIES + ["cie", "uniform:0.5;spot:10,20,30",
                         " Spot : 315 , 45 , 50 , 1 , RGB=1/0.9/0.7 "]:
        s = parse_sky(spec)
        assert parse_sky(s.spec()) == s
    s = parse_sky("spot:315,45,50,1;spot:135,30,20,0.5")
    assert s.bands == 1 and len(s.components) == 2
    assert s.components[1].weight == 0.5 and s.components[1].exponent == 20
    assert abs(s.components[0].azimuth - math.radians(315)) < 1e-15
    assert parse_sky("spot:315,45,50,1,rgb=1/0.9/0.7;uniform").bands == 3
    assert parse_sky("uniform").is_uniform and not parse_sky("overcast").is_uniform
    assert sky_model.spots([(315, 45, 50, 1), (135, 30, 20, 0.5)], base="overcast",
                           base_weight=0.3) \
        == parse_sky("overcast:0.3;spot:315,45,50,1;spot:135,30,20,0.5")
    assert sky_model.uniform() == parse_sky("uniform")
    assert sky_model.cie_overcast() == parse_sky("overcast")


@pytest.mark.parametrize("spec, match", [
    ("", "empty"),
    ("sunny", "unknown kind 'sunny'.*spot:AZIMUTH,ALTITUDE,N"),
    ("spot:315,45", "AZIMUTH,ALTITUDE,N\\[,WEIGHT\\].*got 2"),
    ("spot:315,95,50", "altitude must be from 0 to 90"),
    ("spot:315,45,0.5", "exponent N must be from 1"),
    ("spot:315,45,50,-1", "weight must be a finite number >= 0"),
    ("spot:315,45,fifty", "'fifty' is not a number"),
    ("spot:315,45,50,1,rgb=1/2", "rgb=R/G/B"),
    ("spot:315,45,50,rgb=1/1/1,2", "rgb=R/G/B must come last"),
    ("uniform;;overcast", "item 2.*empty item"),
    ("uniform:0", "positive total weight"),
    ("spot:1,2,3,1,rgb=1/0/1", "positive total weight"),
    ("uniform:1,2", "at most a weight"),
])
def test_parse_errors_name_the_fix(spec, match):
    with pytest.raises(ValueError, match=match):
        parse_sky(spec)


def test_sector_tables_argument_errors():
    with pytest.raises(ValueError, match="n_sectors"):
        sector_tables("uniform", 0)
    with pytest.raises(ValueError, match="n_angles"):
        sector_tables("uniform", 8, 1)
