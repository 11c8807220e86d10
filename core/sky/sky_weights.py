"""Point sources that sample the sky, and their weights: the layout of method.html section 7.

Kennelly & Stewart, section 3.1 ("A GIS-Based Technique"), model the sky as a
hemisphere of point sources spaced every ``a`` radians in azimuth and every
``e`` radians in inclination, each weighted by the area of sky it stands for,
plus one source at the zenith that replaces the ring of tiny sources which
would otherwise crowd around it.  Here ``a = e = pi / m`` with ``m`` even, so
that

* rings sit at inclinations ``theta_k = (k - 1/2) e``, ``k = 1 .. m/2 - 1``,
  each with the ``2m`` azimuths ``phi_j = j a``, ``j = 0 .. 2m - 1``;
* each ring source has the weight of the paper's equation 2,
  ``w(theta) = (a / 2 pi) (sin(theta + e/2) - sin(theta - e/2))``;
* the zenith source covers the cap above ``pi/2 - e`` and has the weight
  ``w_zenith = 1 - cos e``;
* there are ``N = 2m (m/2 - 1) + 1 = (m - 1)^2`` sources (the paper's
  ``N = (2 pi / a)(pi / 2e - 1) + 1``), and the weights sum to exactly 1
  (the ring bands telescope to ``sin(pi/2 - e) = cos e``).

``m`` = 6, 8, 10, 12, 16, 24 gives Table 1's 25, 49, 81, 121, 225 and 529
sources; its printed spacings (30.4, 22.7, 18.1, 15.0, 11.3, 7.5 deg) are within
0.4 deg of the exact 30, 22.5, 18, 15, 11.25 and 7.5.

Under any other sky (:class:`~.sky_model.Sky`, method section 7's "Other skies") the
same sources are weighted by :func:`source_weights`: each component of the sky spread
over them as suits its shape.

Pure NumPy: no QGIS, GDAL or Numba import.
"""
import math
from dataclasses import dataclass

import numpy as np

from .sky_model import HALF_PI, SkyCostError, composite_gauss, parse_sky

#: Table 1 of the paper: source counts and the m that gives each.
TABLE1_COUNTS = (25, 49, 81, 121, 225, 529)
TABLE1_M = (6, 8, 10, 12, 16, 24)
#: Table 1's printed spacings in degrees, for reference and tests.
TABLE1_SPACING_DEG = (30.4, 22.7, 18.1, 15.0, 11.3, 7.5)
DEFAULT_SAMPLES = 121
#: Largest m accepted (N = 9801 sources): beyond it the run time is absurd.
MAX_M = 100


def count_for_m(m):
    """Number of sources ``(m - 1)^2`` for the spacing ``pi / m``."""
    _check_m(m)
    return (m - 1) * (m - 1)


def _check_m(m):
    if int(m) != m or m < 4 or m % 2 or m > MAX_M:
        raise ValueError(f"m must be an even integer from 4 to {MAX_M}, not {m!r}")


def valid_counts(max_m=MAX_M):
    """Every valid source count, ascending: (m - 1)^2 for even m from 4 to max_m."""
    return [(m - 1) ** 2 for m in range(4, max_m + 1, 2)]


def samples_to_m(n):
    """The even ``m >= 4`` with ``(m - 1)^2 == n``; ValueError listing valid counts otherwise."""
    try:
        ok = int(n) == n
    except (TypeError, ValueError, OverflowError):
        ok = False
    if ok:
        n = int(n)
        r = math.isqrt(n) if n >= 0 else -1
        m = r + 1
        if r >= 0 and r * r == n and m >= 4 and m % 2 == 0 and m <= MAX_M:
            return m
    raise ValueError(
        f"{n!r} sources cannot be laid out evenly: the count must be (m - 1)^2 for an even "
        f"m >= 4, i.e. {', '.join(str(c) for c in TABLE1_COUNTS)} (the paper's Table 1), or "
        f"more generally {', '.join(str(c) for c in valid_counts(26))}, ... "
        f"up to {(MAX_M - 1) ** 2}")


@dataclass(frozen=True)
class SkySamples:
    """The source layout of one spacing ``pi / m``.

    ``ring_inclinations[k]`` (radians) and ``ring_weights[k]`` hold the rings
    from the horizon up; every ring uses all of ``azimuths`` (radians,
    clockwise from north).  ``zenith_weight`` is the zenith source's weight.
    """

    m: int
    spacing: float
    azimuths: np.ndarray
    ring_inclinations: np.ndarray
    ring_weights: np.ndarray
    zenith_weight: float

    @property
    def count(self):
        return len(self.azimuths) * len(self.ring_inclinations) + 1

    @property
    def n_azimuths(self):
        return len(self.azimuths)

    @property
    def n_rings(self):
        return len(self.ring_inclinations)

    def total_weight(self):
        """Sum of all weights (1 up to rounding)."""
        return float(self.n_azimuths * self.ring_weights.sum() + self.zenith_weight)

    def plain_response(self):
        """``sum_i w_i sin(theta_i)``: what the sources give on open flat ground.

        A point source at inclination theta lights a horizontal plane with
        cos(gamma) = sin(theta).  The weights are fractions of the sky's 2 pi,
        so this tends to 1/2; dividing by it makes an open plain exactly 1 for
        every N (method §7).
        """
        return float(self.n_azimuths * np.dot(self.ring_weights, np.sin(self.ring_inclinations))
                     + self.zenith_weight)

    def sources(self):
        """Every source as (azimuth, inclination, weight) rows; the zenith last."""
        az = np.repeat(self.azimuths[None, :], self.n_rings, axis=0).ravel()
        th = np.repeat(self.ring_inclinations, self.n_azimuths)
        w = np.repeat(self.ring_weights, self.n_azimuths)
        rows = np.column_stack([az, th, w])
        return np.vstack([rows, [[0.0, 0.5 * math.pi, self.zenith_weight]]])


def ring_weight(theta, a, e):
    """Equation 2 of the paper: ``w(theta) = (a / 2 pi)(sin(theta + e/2) - sin(theta - e/2))``.

    The area of the sky patch ``a`` wide in azimuth and ``e`` high in
    inclination centred on ``theta``, as a fraction of the hemisphere's 2 pi.
    """
    return (a / (2.0 * math.pi)) * (np.sin(theta + 0.5 * e) - np.sin(theta - 0.5 * e))


def zenith_weight(e):
    """Weight of the zenith source: the cap above ``pi/2 - e``, ``2 pi (1 - cos e) / 2 pi``."""
    return 1.0 - math.cos(e)


def sky_samples(m):
    """The layout for spacing ``a = e = pi / m`` (m even, >= 4): see the module docstring."""
    _check_m(m)
    m = int(m)
    e = math.pi / m
    a = e
    azimuths = np.arange(2 * m) * a
    k = np.arange(1, m // 2)
    theta = (k - 0.5) * e
    return SkySamples(m, e, azimuths, theta, ring_weight(theta, a, e), zenith_weight(e))


def sky_samples_for_count(n):
    """The layout with ``n`` sources (ValueError naming the valid counts otherwise)."""
    return sky_samples(samples_to_m(n))


# --------------------------------------------------------------------------- other skies

#: Most quadrature points of the multi-hillshade weights of a sky (its spots' shares of the
#: sources, method section 7): about 0.4 microseconds each, so about 40 s at most.
MAX_WEIGHT_POINTS = 100_000_000
#: Spots narrower than this many source spacings are split between sources (source_weights).
SPLIT_BELOW = 0.45


def weights_cost(sky, samples):
    """Quadrature points :func:`source_weights` spends on ``sky`` over ``samples``."""
    if isinstance(sky, str):
        sky = parse_sky(sky)
    K, naz, a = samples.n_rings, samples.n_azimuths, samples.spacing
    points = 0
    for comp in sky.components:
        if comp.kind == "uniform":
            continue
        if comp.kind == "spot" and comp.width < SPLIT_BELOW * samples.spacing:
            nsub = max(1, math.ceil(2.0 * a / comp.width))
            points += (K + 1) * nsub * 4 * naz * nsub * 4
        else:
            nsub = max(2, math.ceil(4.0 * a / comp.width))
            points += K * naz * (6 * nsub) ** 2 + 6 * nsub * max(8, 4 * nsub) * 6
    return points


def check_weights_cost(sky, samples):
    """Raise :class:`SkyCostError` when :func:`source_weights` would spend more than
    :data:`MAX_WEIGHT_POINTS` quadrature points; returns the count otherwise."""
    points = weights_cost(sky, samples)
    if points > MAX_WEIGHT_POINTS:
        spots_ = sum(c.kind == "spot" for c in sky.components)
        raise SkyCostError(f"this sky's source weights would cost {points:,} quadrature "
                           f"points ({spots_} spot(s) over {samples.count} sources); at "
                           f"most {MAX_WEIGHT_POINTS:,} are allowed",
                           "give fewer spots or wider ones (a lower N)")
    return points


def source_weights(sky, samples):
    """Sky-weighted weights of the multi-hillshade sources (method section 7), ``(bands, N)``.

    ``samples``: a :class:`SkySamples`; its ``sources()`` rows
    (azimuth, inclination, weight), the zenith last.  Normalise as today:
    ``V2_b = sum_j W_bj G_j vis_j / sum_j W_bj sin(theta_j)`` (1 on open flat
    ground per band).  Each component of the sky is spread over the sources as
    suits its shape:

    * uniform: the paper's equation 2 weights ``w_j`` unchanged;
    * overcast: ``w_j`` times the mean of L over the patch the source stands
      for (a ring source: ``a`` wide and ``e`` high about itself; the zenith:
      the cap above ``pi/2 - e``), by solid angle;
    * a spot as wide as 0.45 spacings or more (width ``1/sqrt(n + 1)``): like
      the overcast sky, the patch means;
    * a narrower spot: its light ``L d omega`` split between the (up to) four
      sources around each direction by bilinear weights in azimuth and
      inclination (below the lowest ring all to it, above the highest ring
      shared with the zenith source).  Whole on the source of its patch, up to
      half a spacing away, an n = 400 spot off the grid misses the horizon
      technique by up to 5.5e-2 at 121 sources on open 20 to 45 degree slopes;
      split, it keeps its mean direction to second order (4.2e-3).  Measured
      (max |dV| vs the tables on four open slopes, spots off the grid), patch /
      split: width/spacing 1.15: 3.8e-3 / 6.5e-3; 0.53: 3.4e-3 / 7.4e-3; 0.38:
      1.3e-2 / 5.8e-3; 0.19: 5.5e-2 / 4.2e-3; hence the switch at 0.45.
    """
    if isinstance(sky, str):
        sky = parse_sky(sky)
    check_weights_cost(sky, samples)
    src = samples.sources()
    out = np.zeros((sky.bands, len(src)))
    for comp, f in zip(sky.components, sky.mix()):
        if comp.kind == "uniform":
            w = src[:, 2]
        elif comp.kind == "spot" and comp.width < SPLIT_BELOW * samples.spacing:
            w = _split_spot(comp, samples)
        else:
            w = src[:, 2] * _patch_means(comp, samples)
        out += f[:, None] * w[None, :]
    return out


def _patch_means(comp, samples):
    """Mean radiance of ``comp`` over each source's patch, by solid angle (sources() order)."""
    a = e = samples.spacing
    nsub = max(2, math.ceil(4.0 * e / comp.width))
    u, wu = composite_gauss(-0.5, 0.5, nsub, 6)                 # one patch, in spacings
    means = []
    for th in samples.ring_inclinations:
        t, wt = th + e * u, e * wu
        p = (samples.azimuths[:, None] + a * u[None, :]).ravel()
        L = comp.radiance(t[:, None], p[None, :]).reshape(len(t), samples.n_azimuths, -1)
        dw = (wt * np.cos(t))[:, None, None] * wu[None, None, :]
        means.append((L * dw).sum(axis=(0, 2)) / dw.sum())
    t, wt = composite_gauss(HALF_PI - e, HALF_PI, nsub, 6)
    p, wp = composite_gauss(0.0, 2.0 * math.pi, max(8, 4 * nsub), 6)
    dw = (wt * np.cos(t))[:, None] * wp[None, :]
    means.append([(comp.radiance(t[:, None], p[None, :]) * dw).sum() / dw.sum()])
    return np.concatenate(means)


def _split_spot(comp, samples):
    """A spot's ``int L d omega / 2 pi`` shared bilinearly between the sources around it.

    The quadrature cells are the source grid's own (its rings and azimuths as
    cell edges, so every hat function is linear inside a cell), each
    subdivided to resolve the spot.
    """
    rings = samples.ring_inclinations
    K = len(rings)
    naz = samples.n_azimuths
    a = samples.spacing
    nsub = max(1, math.ceil(2.0 * a / comp.width))
    t_edges = np.concatenate([[0.0], rings, [HALF_PI]])
    t, wt = [], []
    for lo, hi in zip(t_edges[:-1], t_edges[1:]):
        x, w = composite_gauss(lo, hi, nsub, 4)
        t.append(x)
        wt.append(w)
    t, wt = np.concatenate(t), np.concatenate(wt)
    p, wp = composite_gauss(0.0, 2.0 * math.pi, naz * nsub, 4)
    mass = comp.radiance(t[:, None], p[None, :]) * (wt * np.cos(t))[:, None] * wp[None, :]
    # inclination: rings r (0-based) and the zenith (r = K)
    r = np.clip(np.searchsorted(rings, t, side="right") - 1, 0, K)   # ring at or below
    upper = np.concatenate([rings, [HALF_PI]])
    lower = np.concatenate([rings, [HALF_PI]])
    with np.errstate(invalid="ignore", divide="ignore"):
        ft = np.where(t <= rings[0], 0.0,
                      (t - lower[np.minimum(r, K - 1)])
                      / (upper[np.minimum(r, K - 1) + 1] - lower[np.minimum(r, K - 1)]))
    ft = np.clip(ft, 0.0, 1.0)
    r = np.minimum(r, K - 1)
    # azimuth: sources j a, periodic
    xa = p / a
    j = np.floor(xa).astype(np.int64) % naz
    fa = xa - np.floor(xa)
    out = np.zeros(K * naz + 1)
    zen = K * naz
    m_lo = mass * (1.0 - ft)[:, None]                 # to ring r
    m_hi = mass * ft[:, None]                         # to ring r + 1 (or the zenith)
    R = np.broadcast_to(r[:, None], mass.shape)
    J = np.broadcast_to(j[None, :], mass.shape)
    FA = np.broadcast_to(fa[None, :], mass.shape)
    top = np.broadcast_to((r == K - 1)[:, None], mass.shape)
    np.add.at(out, (R * naz + J).ravel(), (m_lo * (1.0 - FA)).ravel())
    np.add.at(out, (R * naz + (J + 1) % naz).ravel(), (m_lo * FA).ravel())
    hi_idx = np.where(top, zen, (R + 1) * naz + J)
    hi_idx2 = np.where(top, zen, (R + 1) * naz + (J + 1) % naz)
    np.add.at(out, hi_idx.ravel(), (m_hi * (1.0 - FA)).ravel())
    np.add.at(out, hi_idx2.ravel(), (m_hi * FA).ravel())
    return out / (2.0 * math.pi)
