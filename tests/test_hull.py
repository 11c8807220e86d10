"""The upper convex hull of the sweep (core/kernels/hull.py, method.html section 4.2) against
brute force: the chain it keeps, and the tangents it answers from any walk start."""
import math

import numpy as np
import pytest

import _pkg  # noqa: F401

hull_mod = pytest.importorskip("skyshade.core.kernels.hull")
Hull = hull_mod.Hull


def upper_hull_brute(t, u):
    """Indices of the points on the upper hull, by testing every point against every chord."""
    keep = []
    for i in range(len(t)):
        below = False
        for a in range(len(t)):
            for b in range(len(t)):
                if t[a] < t[i] < t[b]:
                    chord = u[a] + (u[b] - u[a]) * (t[i] - t[a]) / (t[b] - t[a])
                    if u[i] <= chord + 1e-12 * (1 + abs(chord)):
                        below = True
        if not below:
            keep.append(i)
    return keep


def points(rng, n, ties=False):
    t = np.sort(rng.uniform(0.0, 100.0, n))
    t = t[np.concatenate([[True], np.diff(t) > 1e-6])]
    u = rng.normal(0.0, 10.0, t.size)
    if ties:
        u = np.round(u / 5.0) * 5.0
    return t, u


def build_near(t, u):
    """Push from the far end, as the backward sweeps do."""
    h = Hull(np.empty(2 * t.size), np.empty(2 * t.size))
    top = 0
    for i in range(t.size - 1, -1, -1):
        top = hull_mod.push_near(h.t, h.u, top, t[i], u[i])
    return h, top


def build_far(t, u):
    h = Hull(np.empty(2 * t.size), np.empty(2 * t.size))
    top = 0
    for i in range(t.size):
        top = hull_mod.push_far(h.t, h.u, top, t[i], u[i])
    return h, top


@pytest.mark.parametrize("seed", range(8))
@pytest.mark.parametrize("ties", [False, True])
def test_push_keeps_the_upper_hull(seed, ties):
    rng = np.random.default_rng(seed)
    t, u = points(rng, 25, ties)
    expected = upper_hull_brute(t, u)
    h, top = build_near(t, u)
    chain = sorted(h.t[:top])
    assert np.allclose(chain, t[expected])
    h, top = build_far(t, u)
    assert np.allclose(h.t[:top], t[expected])


@pytest.mark.parametrize("seed", range(10))
def test_tangent_is_the_steepest_sample_from_any_start(seed):
    rng = np.random.default_rng(100 + seed)
    t, u = points(rng, 30, ties=seed % 2 == 1)
    for build in (build_near, build_far):
        h, top = build(t, u)
        for _ in range(20):
            tq = float(rng.uniform(-50.0, t[0] - 1e-3))
            uq = float(rng.normal(0.0, 20.0))
            best = np.max((u - uq) / (t - tq))
            inv_re = float(rng.choice([0.0, 1.0 / 6371008.8]))
            for start in (0, top // 2, top - 1, 10 * top):
                tan, vertex = hull_mod.tangent(h.t, h.u, top, start, tq, uq, inv_re)
                assert tan == pytest.approx(best + tq * inv_re, rel=1e-12, abs=1e-12)
                assert 0 <= vertex < top


def test_tangent_of_a_prefix_is_that_prefixs_steepest():
    """The windowed sweep asks a backward hull for only its first vertices (a block)."""
    rng = np.random.default_rng(7)
    t, u = points(rng, 40)
    h, top = build_near(t[20:], u[20:])
    tq, uq = -3.0, 1.0
    tan, _ = hull_mod.tangent(h.t, h.u, top, 0, tq, uq, 0.0)
    assert tan == pytest.approx(np.max((u[20:] - uq) / (t[20:] - tq)), rel=1e-12)


def test_unknown_query_and_empty_hull():
    h = Hull(np.empty(4), np.empty(4))
    top = hull_mod.push_near(h.t, h.u, 0, 5.0, 1.0)
    tan, vertex = hull_mod.tangent(h.t, h.u, top, 3, 0.0, math.nan, 0.0)
    assert math.isnan(tan) and vertex == 3
    tan, vertex = hull_mod.tangent(h.t, h.u, 0, 2, 0.0, 1.0, 0.0)
    assert tan == -math.inf and vertex == 2
    assert hull_mod.tangent(h.t, h.u, top, 0, 0.0, 0.0, 0.0)[0] == pytest.approx(0.2)
