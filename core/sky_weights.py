"""Point sources that sample a uniform sky: the layout of method.html section 7.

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

Pure NumPy: no QGIS, GDAL or Numba import.
"""
import math
from dataclasses import dataclass

import numpy as np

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
