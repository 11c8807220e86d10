"""The sky sample layout of method.html §7 (paper section 3.1, equation 2, Table 1). No QGIS."""
import math

import numpy as np
import pytest

import _pkg  # noqa: F401  (registers the checkout as package 'skyshade')
from skyshade.core.sky.sky_weights import (TABLE1_COUNTS, TABLE1_M, TABLE1_SPACING_DEG,
                                           count_for_m, ring_weight, samples_to_m, sky_samples,
                                           sky_samples_for_count, valid_counts, zenith_weight)

# NumPy 2.0 renamed trapz to trapezoid (2.4 removed trapz); NumPy 1.24 (QGIS 3.22) has only trapz
_trapezoid = getattr(np, "trapezoid", None) or getattr(np, "trapz")


@pytest.mark.parametrize("m, n", list(zip(TABLE1_M, TABLE1_COUNTS)))
def test_table1_counts_and_weights(m, n):
    s = sky_samples(m)
    assert count_for_m(m) == n == (m - 1) ** 2 == s.count
    assert samples_to_m(n) == m
    # the paper's N = (2 pi / a)(pi / 2e - 1) + 1
    assert round(2 * math.pi / s.spacing * (math.pi / (2 * s.spacing) - 1) + 1) == n
    assert s.n_azimuths == 2 * m and s.n_rings == m // 2 - 1
    assert abs(s.total_weight() - 1.0) < 1e-12
    src = s.sources()
    assert src.shape == (n, 3) and abs(src[:, 2].sum() - 1.0) < 1e-12
    # azimuths j * a from north, rings (k - 1/2) e, the zenith last
    assert np.allclose(s.azimuths, np.arange(2 * m) * math.pi / m, atol=1e-15)
    assert np.allclose(s.ring_inclinations, (np.arange(1, m // 2) - 0.5) * math.pi / m, atol=1e-15)
    assert src[-1, 1] == 0.5 * math.pi and src[-1, 2] == s.zenith_weight


@pytest.mark.parametrize("m, printed", list(zip(TABLE1_M, TABLE1_SPACING_DEG)))
def test_table1_printed_spacing_is_within_04_deg(m, printed):
    assert abs(math.degrees(math.pi / m) - printed) <= 0.4 + 1e-9


def test_pinned_layout_m12_is_the_papers_15_degree_sky():
    """Figure 4 / Figure 7(a): 121 sources at 15 deg spacing."""
    s = sky_samples_for_count(121)
    assert s.m == 12
    assert np.allclose(np.degrees(s.ring_inclinations), [7.5, 22.5, 37.5, 52.5, 67.5], atol=1e-12)
    assert np.allclose(np.degrees(s.azimuths), np.arange(0, 360, 15), atol=1e-12)
    # equation 2 with a = e = 15 deg: w = (1/24)(sin(theta + 7.5) - sin(theta - 7.5))
    assert np.allclose(s.ring_weights, [0.010784126879271699, 0.010049206454061627,
                                        0.008629449216106148, 0.006621609274912121,
                                        0.004162517604359581], rtol=0, atol=1e-15)
    assert abs(s.zenith_weight - (1 - math.cos(math.radians(15)))) < 1e-15
    assert abs(s.zenith_weight - 0.03407417371093169) < 1e-15


def test_pinned_layout_m6():
    s = sky_samples(6)
    assert np.allclose(np.degrees(s.ring_inclinations), [15.0, 45.0])
    a = math.pi / 6
    assert np.allclose(s.ring_weights, [(1 / 12) * math.sin(a),
                                        (1 / 12) * (math.sin(2 * a) - math.sin(a))], atol=1e-15)
    assert abs(s.zenith_weight - (1 - math.cos(a))) < 1e-15


def test_equation_2_is_the_patch_area():
    """w(theta) = (1/2pi) int int cos(theta) dphi dtheta over the a x e patch."""
    a = e = math.pi / 10
    for theta in (0.1, 0.5, 1.2):
        t = np.linspace(theta - e / 2, theta + e / 2, 20001)
        area = a * _trapezoid(np.cos(t), t)
        assert abs(ring_weight(theta, a, e) - area / (2 * math.pi)) < 1e-12
    assert abs(zenith_weight(e) - (1 - math.cos(e))) < 1e-15


def test_plain_normalisation_matches_model_md():
    """2 sum w sin(theta) overshoots a plain by 4.4 % at 25, 0.92 % at 121, 0.22 % at 529."""
    over = {n: 2 * sky_samples_for_count(n).plain_response() - 1 for n in TABLE1_COUNTS}
    assert abs(over[25] - 0.044) < 0.0005
    assert abs(over[121] - 0.0092) < 0.00005
    assert abs(over[529] - 0.0022) < 0.00005
    assert all(over[a] > over[b] for a, b in zip(TABLE1_COUNTS, TABLE1_COUNTS[1:]))


@pytest.mark.parametrize("bad", [0, 1, 4, 16, 36, 100, 120, 122, 528, -25, 2.5, "121x", None])
def test_samples_to_m_rejects_uneven_counts_listing_the_valid_ones(bad):
    with pytest.raises(ValueError) as exc:
        samples_to_m(bad)
    assert "25, 49, 81, 121, 225, 529" in str(exc.value)


def test_other_even_m_are_valid():
    assert samples_to_m(9) == 4 and samples_to_m(169) == 14 and samples_to_m(961) == 32
    assert valid_counts(12) == [9, 25, 49, 81, 121]
    for m in range(4, 40, 2):
        assert abs(sky_samples(m).total_weight() - 1) < 1e-12
    with pytest.raises(ValueError):
        sky_samples(7)


def _v2_open_plane(samples, delta, aspect):
    """V2 of an open plane with exact max(0, cos gamma) (no GDAL, no quantisation)."""
    src = samples.sources()
    az, th, w = src[:, 0], src[:, 1], src[:, 2]
    n = np.array([math.sin(delta) * math.sin(aspect), math.sin(delta) * math.cos(aspect),
                  math.cos(delta)])
    light = np.stack([np.sin(az) * np.cos(th), np.cos(az) * np.cos(th), np.sin(th)], axis=1)
    return float(np.dot(w, np.maximum(light @ n, 0.0)) / samples.plain_response())


def test_open_plane_converges_as_one_over_n():
    """V2 -> (1 + cos delta)/2 with error ~ 1/N (method.html §7): N * error stays 0.2 .. 0.6.

    Measured (max over 68 aspects):
        N     10deg    30deg    45deg    60deg
        25   0.0076   0.0127   0.0225   0.0191
        49   0.0076   0.0071   0.0093   0.0123
        81   0.0067   0.0061   0.0073   0.0069
        121  0.0042   0.0032   0.0043   0.0044
        225  0.0016   0.0023   0.0023   0.0025
        529  0.00062  0.00076  0.00102  0.00109
    """
    aspects = np.radians(np.arange(0.0, 360.0, 5.3))
    table = {}
    for n in TABLE1_COUNTS:
        s = sky_samples_for_count(n)
        table[n] = [max(abs(_v2_open_plane(s, math.radians(d), a)
                            - (1 + math.cos(math.radians(d))) / 2) for a in aspects)
                    for d in (10, 30, 45, 60)]
    print("\nN     " + "  ".join(f"{d:>7}" for d in ("10deg", "30deg", "45deg", "60deg")))
    for n, errs in table.items():
        print(f"{n:<5} " + "  ".join(f"{e:7.5f}" for e in errs))
    for n, errs in table.items():
        assert max(errs) * n < 0.65, (n, errs)
    for j in range(4):
        assert table[529][j] < table[25][j] / 10
        assert table[529][j] < table[121][j] / 2.5
