"""Sector tables of a sky: the horizon technique's sector sum for any radiance (method.html section 2).

The sector tables of a :class:`~.sky_model.Sky` make the horizon technique's
sector sum (paper section 3.2.2) exact for any radiance ``L(theta, phi)``; this
module makes them (their quadrature, their grid, the refined sectors across
narrow spots) and says what they cost before they are made.

Sector tables
-------------
With inclination ``theta``, azimuth ``phi`` (clockwise from north), Horn's
``p = dz/deast``, ``q = dz/dnorth``, ``cos d = 1/sqrt(1 + p^2 + q^2)``, the
direction's ``cos(gamma) = cos d (sin theta - g(phi) cos theta)`` with the
tangent plane's slope ``g(phi) = p sin phi + q cos phi``.  Over sector i
(centre ``phi_i = (i + 1/2) 2 pi / Ns``, width ``D = 2 pi / Ns``) the horizon
is one angle, clamped as for the uniform sky, ``T_i = max(Theta_i, 0, atan g(phi_i))``,
and equation 1 becomes the sector sum ``V = (1/Ns) sum_i term_i`` with::

    term_i = cos d * ( A_i(T_i) - p * Bs_i(T_i) - q * Bc_i(T_i) )
    A_i(T)  = (2/D) int_sector int_T^{pi/2} L sin(theta) cos(theta)    dtheta dphi
    Bs_i(T) = (2/D) int_sector int_T^{pi/2} L sin(phi)   cos^2(theta)  dtheta dphi
    Bc_i(T) = (2/D) int_sector int_T^{pi/2} L cos(phi)   cos^2(theta)  dtheta dphi

(``2/D = Ns/pi`` carries equation 1's ``1/pi`` and the sector weight 1/Ns.)
``L`` is normalised per band so that an open horizontal plain gives exactly 1
(``(1/Ns) sum_i A_i(0) = 1``).  For the uniform sky ``A = cos^2 T`` and
``Bs, Bc = sinc(D/2) (sin phi_i, cos phi_i) (pi/2 - T - sin T cos T)``: the
code's closed form (method section 2) is the same with ``sinc -> 1``, i.e. the
slope ``g`` taken at the sector centre (``sector_tables(..., slope="centre")``
gives exactly that; see there for which is more accurate where).

Why a sin/cos pair and not the sector centre's ``g(phi_i)``: a spot narrower
than a sector (n = 400 is about 3 degrees wide) sits anywhere inside it, and
``g(phi) = g(phi_i) cos(phi - phi_i) + g'(phi_i) sin(phi - phi_i)``; the
centre's g misses the second part, up to ``tan d * D/2`` of the slope term.
Measured on a 30 degree slope lit across (the spot at altitude 40 deg): n = 400
at 16 sectors 4.1e-2, at 48 sectors 2e-4; n = 2000 at 48 sectors 9.2e-3.  The
pair makes the slope term exact for every aspect.  Only the clamp
``atan g(phi_i)`` stays at the sector centre, as for the uniform sky.

Table layout and grid (what the radiance kernel reads)
-----------------------------------------------------
:func:`sector_tables` returns :class:`SectorTables` whose ``values`` is a
C-contiguous float64 array ``(Ns, bands, n + 1, 3)``: for sector i, band b,
node k the triple ``(A, Bs, Bc)`` at the horizon angle ``T_k`` with
``u_k = tan T_k / (1 + tan T_k) = k / n``: a grid uniform in
``u = t / (1 + t)``, which maps the tangent ``t`` in [0, inf] onto [0, 1]
(``T_k = atan2(k, n - k)``, the last node the zenith).  One sector's tables,
``values[i]``, are ``bands * (n + 1) * 24`` bytes (12 KB per band at n = 512,
98 KB at n = 4096), and the sweep needs one sector at a time (48 sectors of a
n = 400 spot: 4.7 MB per band in all).  The kernel, per cell and sector
(``t`` as the uniform kernel has it; no arctangent needed)::

    h = max(H, 0)  (NaN/-inf: 0)   g = p sin phi_i + q cos phi_i   t = max(h, g)
    x = (1 - 1/(1 + t)) * n;  k = min(int(x), n - 1);  f = x - k
    (A, Bs, Bc) = (1 - f) values[i, b, k] + f values[i, b, k + 1]
    V[b] += weights[i] * cos d * (A - p Bs - q Bc)        (weights[i] = 1/Ns when equal)

(``1 - 1/(1 + t)`` rather than ``t/(1 + t)`` so that t = +inf gives 1.)
``sky_radiance_from_horizons`` (tests/sky_reference.py) is that loop in NumPy,
the reference the kernel must reproduce.  The number of intervals is chosen per sky so that
linear interpolation changes V by less than ``tol`` (1e-5) anywhere, and the
error is measured, not assumed: the tables are computed on the grid twice as
fine and every midpoint is checked (``SectorTables.interp_error``, a bound on
|dV| with every sector at its worst).  Intervals needed for 1e-5 (16 sectors),
grid in u / grid uniform in T: uniform 512 / 256, overcast 512 / 512, spot
n = 50 at 45 deg 1024 / 1024, n = 400 at 45 deg 4096 / 4096, at 10 deg 4096 /
8192, at 75 deg 2048 / 2048.  So the u grid costs no more memory for the
skies that need tables (uniform keeps its closed form) and saves the kernel
an arctangent per cell and sector.

Unequal sectors, for narrow spots
---------------------------------
``sector_tables(sky, bounds)`` accepts the ``Ns + 1`` azimuth bounds of
unequal sectors; each is then swept at its centre (``azimuths``) and weighted
by its width (``weights[i] = D_i / 2 pi`` replaces 1/Ns; ``(2/D_i)`` inside
its tables).  A spot narrower than a sector is shadowed by the horizon in its
own direction, while an equal sector sees it through its centre's horizon, up
to half a sector away: measured at 300 cells of the shipped Delft lidar DSM
against the 720-azimuth exact ray march (tests/reference.py, same tables at
720 sectors), |dV| mean / p99 / max at 48 equal sectors: uniform 0.0012 /
0.0061 / 0.012, overcast 0.0009 / 0.0039 / 0.009, spot n = 50 at 45 deg
0.0021 / 0.026 / 0.057, n = 400 at 41 deg 0.0045 / 0.10 / 0.29, n = 400 at
20 deg 0.022 / 0.34 / 0.78; with :func:`refined_sector_bounds` (62 to 64
sectors) the spots give 0.0005 / 0.0059 / 0.017, 0.0004 / 0.0075 / 0.021 and
0.0031 / 0.041 / 0.21.  On Big Tujunga (SRTM 30 m) 48 equal sectors already
keep every sky within p99 0.0007 except the low n = 400 spot (0.026; refined
0.0016).

Pure NumPy: no QGIS, GDAL or Numba import.
"""
import math
from dataclasses import dataclass, replace

import numpy as np

from .sky_model import HALF_PI, SkyCostError, composite_gauss, gauss_nodes, parse_sky, quote

#: Default bound on the interpolation error in V of a sky's tables.
DEFAULT_TOL = 1e-5
MIN_ANGLES = 256
SLOPE_EXACT, SLOPE_CENTRE = "exact", "centre"
MAX_ANGLES = 32768
#: Most sectors the refinement across narrow spots may add to SECTORS (or SECTORS itself,
#: when larger): each is one more horizon sweep of the raster (one n = 400 spot adds 18 at
#: 48 sectors; 100 spots of n = 10000 would add 1,129).
MAX_REFINED_EXTRA = 512
#: Most bytes of a sky's sector tables while they are made (float64, on the grid twice as
#: fine that measures their error): one n = 10000 spot at 48 sectors needs 74 MB.
MAX_TABLE_BYTES = 768 * 2 ** 20
_GL_THETA = 4
_GL_PHI = 6


# --------------------------------------------------------------------------- tables

def _raw_tables(comp, n_sectors, n_angles, refine=1, edges=None, sparse=False):
    """Unnormalised ``(Ns, n + 1, 3)`` tables (A, Bs, Bc) of one component (module docstring).

    The theta integral runs over each grid interval [T_k, T_k+1] by Gauss-Legendre
    (sub-divided to resolve the component's width), accumulated from the zenith
    down, so every node is the integral from T_k to pi/2; the phi integral over
    each sector likewise.  ``refine`` multiplies both subdivisions (convergence
    checks); ``edges`` (increasing, 0 to pi/2) replaces the uniform grid of
    angles.  ``n_sectors``: a count (equal sectors from azimuth 0) or the
    ``Ns + 1`` azimuth bounds of the sectors.  ``sparse``: return ``(sectors, tables)``,
    the indices of the sectors the component lights and their tables only (a narrow spot
    lights a few of many: the sky's tables are then made in time and memory per spot
    that do not grow with the other spots' sectors).
    """
    bounds = _sector_bounds(n_sectors)
    n_sectors = len(bounds) - 1
    if edges is None:
        edges = np.arange(n_angles + 1) * (HALF_PI / n_angles)
    edges = np.asarray(edges, dtype=np.float64)
    theta, f_a, f_b = _theta_nodes(comp, edges, refine)
    if comp.kind == "spot":
        lit = [i for i in range(n_sectors) if not _spot_negligible(comp, bounds[i], bounds[i + 1])]
    else:
        lit = list(range(n_sectors))
    out = np.zeros((len(lit), len(edges), 3))
    keep = _lit_intervals(comp, edges)
    for row, i in enumerate(lit):
        lo, hi = bounds[i], bounds[i + 1]
        M = _radiance_moments(comp, theta, keep, lo, hi, refine)
        I = np.stack([(M[..., 0] * f_a).sum(1), (M[..., 1] * f_b).sum(1),
                      (M[..., 2] * f_b).sum(1)], axis=1)                 # per interval
        out[row, :-1] = np.cumsum(I[::-1], axis=0)[::-1] * (2.0 / (hi - lo))
    if sparse:
        return np.array(lit, dtype=np.int64), out
    full = np.zeros((n_sectors, len(edges), 3))
    full[lit] = out
    return full


def _theta_nodes(comp, edges, refine):
    """The theta quadrature of :func:`_raw_tables` over each interval of ``edges``:
    (theta, f_a, f_b), each ``(n, S)``, the nodes and their weights times sin cos and
    cos^2 theta.  Gauss-Legendre, sub-divided to resolve the component's width."""
    steps = np.diff(edges)
    width = comp.width
    sub_t = max(1, math.ceil(refine * 4.0 * steps.max() / width))
    # intervals far narrower than the radiance's width need few Gauss points
    xt, wt = gauss_nodes(_GL_THETA if refine * steps.max() > width / 64 else 2)
    loc = (np.arange(sub_t)[:, None] + xt[None, :]).ravel() / sub_t       # in [0, 1)
    wloc = np.tile(wt, sub_t) / sub_t
    theta = edges[:-1, None] + steps[:, None] * loc[None, :]              # (n, S)
    wth = steps[:, None] * wloc[None, :]
    st, ct = np.sin(theta), np.cos(theta)
    return theta, wth * st * ct, wth * ct * ct


def _lit_intervals(comp, edges):
    """The theta intervals where an azimuthal component is evaluated: a spot is negligible
    more than g_max from its centre in elevation alone; every interval otherwise."""
    if comp.azimuthal and comp.kind == "spot":
        g_max = math.acos(_spot_floor(comp))
        return np.nonzero((edges[1:] >= comp.altitude - g_max)
                          & (edges[:-1] <= comp.altitude + g_max))[0]
    return slice(None)


def _radiance_moments(comp, theta, keep, lo, hi, refine):
    """``(n, S, 3)``: the component's radiance at the theta nodes integrated over the
    sector [lo, hi] in phi, times 1, sin phi and cos phi (Gauss-Legendre, sub-divided to
    resolve an azimuthal component's width); only the intervals ``keep`` of an azimuthal
    one are evaluated."""
    sub_p = max(1, math.ceil(refine * 3.0 * (hi - lo) / comp.width)) if comp.azimuthal else 1
    ph, wp = composite_gauss(lo, hi, sub_p, _GL_PHI)
    W = np.stack([wp, wp * np.sin(ph), wp * np.cos(ph)], axis=1)          # (nphi, 3)
    if not comp.azimuthal:
        return comp.radiance(theta, 0.0)[..., None] * W.sum(axis=0)
    M = np.zeros(theta.shape + (3,))
    th = theta[keep]
    L = comp.radiance(th.reshape(-1, 1), ph[None, :])                    # (rows*S, nphi)
    M[keep] = (L @ W).reshape(th.shape + (3,))
    return M


def _sector_bounds(sectors):
    """Azimuth bounds (Ns + 1, increasing, spanning 2 pi) from a count or from the bounds."""
    if np.ndim(sectors) == 0:
        n = int(sectors)
        if n < 1:
            raise ValueError(f"n_sectors must be >= 1, not {n}")
        return np.arange(n + 1) * (2.0 * math.pi / n)
    b = np.asarray(sectors, dtype=np.float64)
    if b.ndim != 1 or len(b) < 2 or not np.all(np.diff(b) > 0) \
            or abs(b[-1] - b[0] - 2.0 * math.pi) > 1e-9:
        raise ValueError("sector bounds must be increasing azimuths (radians) spanning exactly "
                         "2 pi, e.g. refined_sector_bounds(sky, 48)")
    return b


def _spot_floor(comp):
    """cos(gamma) below which the spot's cos^n is under 1e-18 (negligible beside 1)."""
    return math.exp(math.log(1e-18) / comp.exponent)


def _spot_negligible(comp, lo, hi):
    """True when the spot's cos^n is below 1e-18 everywhere over the sector's azimuths."""
    c_min = _spot_floor(comp)
    # largest cos(gamma) over the sector: the azimuth nearest the spot, then the best elevation
    d = abs((comp.azimuth - 0.5 * (lo + hi) + math.pi) % (2 * math.pi) - math.pi) - 0.5 * (hi - lo)
    dphi = max(d, 0.0)
    # max over theta of sin t sin h + cos t cos h cos dphi = sqrt(sin^2 h + cos^2 h cos^2 dphi)
    # when cos dphi > 0, else max at the zenith (theta = pi/2): sin h
    h = comp.altitude
    if math.cos(dphi) > 0:
        best = math.sqrt(math.sin(h) ** 2 + (math.cos(h) * math.cos(dphi)) ** 2)
    else:
        best = math.sin(h)
    return best < c_min


@dataclass(frozen=True)
class SectorTables:
    """The tables of one sky at ``n_sectors`` sectors: see the module docstring for the layout.

    ``values``: ``(Ns, bands, n + 1, 3)`` float64, C-contiguous, (A, Bs, Bc) at
    the nodes ``u_k = k / n`` of ``u = tan T / (1 + tan T)`` (``nodes``: the
    angles T_k); ``azimuths``: the sector centres (where to sweep);
    ``weights``: each sector's weight in the sum, its width / 2 pi (1/Ns for
    equal sectors); ``bounds``: the Ns + 1 azimuth bounds; ``interp_error``:
    measured bound on |dV| from linear interpolation.
    """

    values: np.ndarray
    n_sectors: int
    n_angles: int
    azimuths: np.ndarray
    interp_error: float
    spec: str
    weights: np.ndarray = None
    bounds: np.ndarray = None

    @property
    def bands(self):
        return self.values.shape[1]

    @property
    def nodes(self):
        """The horizon angles T_k (radians) of the nodes."""
        return grid_angles(self.n_angles)

    def sector(self, i):
        """``(bands, n + 1, 3)`` C-contiguous view of sector i: what one kernel call reads."""
        return self.values[i]

    @property
    def bytes_per_sector(self):
        return self.values[0].nbytes


def grid_angles(n):
    """The n + 1 node angles ``T_k = atan2(k, n - k)``: uniform in ``u = tan T / (1 + tan T)``."""
    k = np.arange(n + 1, dtype=np.float64)
    return np.arctan2(k, n - k)


def _combined(sky, bounds, edges, refine=1):
    """Normalised ``(Ns, bands, len(edges), 3)`` tables at angles ``edges``; plain = 1 per band."""
    mix = sky.mix()
    out = np.zeros((len(bounds) - 1, sky.bands, len(edges), 3))
    for comp, f in zip(sky.components, mix):
        lit, raw = _raw_tables(comp, bounds, None, refine, edges, sparse=True)
        out[lit] += f[None, :, None, None] * raw[:, None]
    # the plain's V is sum_i w_i A_i(0); the components' P_c make it 1 to the
    # quadrature's accuracy (about 1e-12), rescaled so that it is 1 to rounding
    w = np.diff(bounds) / (2.0 * math.pi)
    plain = np.tensordot(w, out[:, :, 0, 0], axes=1)
    return out / plain[None, :, None, None]


def interpolation_error(fine, weights=None):
    """Bound on |dV| of linear interpolation on the grid of every other node of ``fine``.

    ``fine``: ``(Ns, bands, 2n + 1, 3)``.  At each midpoint the error vector e
    of (A, Bs, Bc) changes a sector term by at most ``|e|`` (Cauchy-Schwarz
    with ``cos d (1, -p, -q)``, a vector of length 1), so V by at most
    ``sum_i w_i max_k |e_ik|`` (every sector at its worst; ``weights`` w_i,
    default 1/Ns).
    """
    coarse = fine[:, :, ::2]
    mid = 0.5 * (coarse[:, :, :-1] + coarse[:, :, 1:])
    e = np.sqrt(((mid - fine[:, :, 1::2]) ** 2).sum(axis=-1))          # (Ns, bands, n)
    if weights is None:
        weights = np.full(fine.shape[0], 1.0 / fine.shape[0])
    return float(np.tensordot(weights, e.max(axis=2), axes=1).max())


def sector_tables(sky, n_sectors, n_angles=None, tol=DEFAULT_TOL, slope=SLOPE_EXACT):
    """The sector tables of ``sky`` (a :class:`Sky` or a spec string) for ``n_sectors``.

    ``n_sectors``: a count (equal sectors centred on ``(i + 1/2) 2 pi / Ns``,
    as the sweep uses) or the ``Ns + 1`` increasing azimuth bounds (radians)
    of unequal sectors spanning 2 pi, e.g. :func:`refined_sector_bounds`.

    ``n_angles`` intervals of ``u = tan T / (1 + tan T)`` over [0, 1]; None picks
    the smallest power of two from 256 whose measured interpolation error in V is
    below ``tol`` (ValueError if even 32768 is not enough).  The returned
    tables hold that error in ``interp_error``.

    ``slope``: ``"exact"`` (the default) integrates ``g(phi)`` over the sector
    (module docstring); ``"centre"`` divides Bs and Bc by ``sinc(D/2)``, so
    that a sky constant in azimuth gets the sector-centre slope of the closed
    form (method section 2) exactly: the uniform sky's tables are then
    ``cos^2 T`` and ``(sin phi_i, cos phi_i)(pi/2 - T - sin T cos T)``.  Which
    is better: on an open plane the closed form is exact to 1e-11 (the midpoint
    rule over a smooth periodic integrand), and "exact" tables of the uniform
    sky miss it by 9e-5 (30 degrees) and 2.7e-4 (60 degrees) at 48 sectors, by
    8e-4 and 2.4e-3 at 16 (the clamp stays at the sector centre while g is
    integrated); a spot clear of the terminator is exact with "exact" and
    off by ``1/sinc(D/2) - 1`` of its slope term with "centre" (7e-4 at 48
    sectors, 6.5e-3 at 16).
    """
    if isinstance(sky, str):
        sky = parse_sky(sky)
    if slope not in (SLOPE_EXACT, SLOPE_CENTRE):
        raise ValueError(f"slope must be {SLOPE_EXACT!r} or {SLOPE_CENTRE!r}, not {slope!r}")
    bounds = _sector_bounds(n_sectors)
    weights = np.diff(bounds) / (2.0 * math.pi)
    fine, n, err = _fine_tables(sky, bounds, weights, n_angles, tol)
    values = np.ascontiguousarray(fine[:, :, ::2])
    if slope == SLOPE_CENTRE:
        half = 0.5 * np.diff(bounds)
        values[..., 1:] *= (half / np.sin(half))[:, None, None, None]
        err *= float((half / np.sin(half)).max())   # the bound grows with the B parts at most
    az = 0.5 * (bounds[:-1] + bounds[1:])
    return SectorTables(values, len(az), n, az, err, sky.spec(), weights, bounds)


def _fine_tables(sky, bounds, weights, n_angles, tol):
    """(tables on the grid of twice ``n`` angles, ``n``, their interpolation error) of
    :func:`sector_tables`: ``n`` = ``n_angles``, or None: the smallest power of two from
    MIN_ANGLES whose error is below ``tol`` (growing by the error's square law, then checked
    again)."""
    if n_angles is not None:
        n = int(n_angles)
        if n < 2:
            raise ValueError(f"n_angles must be >= 2, not {n}")
        fine = _combined(sky, bounds, grid_angles(2 * n))
        return fine, n, interpolation_error(fine, weights)
    n = MIN_ANGLES
    while True:
        _check_table_bytes(sky, len(bounds) - 1, n)
        fine = _combined(sky, bounds, grid_angles(2 * n))
        err = interpolation_error(fine, weights)
        if err <= tol:
            return fine, n, err
        if not math.isfinite(err):
            raise ValueError(f"the sky {quote(sky.spec())} gives tables that are not "
                             "finite numbers; check its weights and rgb values")
        # the error falls as the square of the spacing; aim there, then check again
        grow = 2 ** max(1, math.ceil(math.log2(math.sqrt(err / tol) * 1.05)))
        if n >= MAX_ANGLES:
            raise ValueError(f"the sky {quote(sky.spec())} needs more than {MAX_ANGLES} "
                             f"horizon angles for an interpolation error below {tol:g} "
                             f"(reached {err:.2g}); lower its exponents N")
        n = min(n * grow, MAX_ANGLES)


def refined_sector_bounds(sky, n_sectors, per_width=2.0):
    """Bounds of ``n_sectors`` equal sectors with those across a narrow spot subdivided.

    A spot narrower than a sector is shadowed by the horizon in its own
    direction, but an equal sector sees it through the horizon of its centre,
    up to half a sector away: on a lidar DSM a cos^400 spot then misses the
    720-azimuth exact result by p99 0.10 at 48 sectors.  Every equal sector
    that meets the spot's azimuth range (within 4 widths of its centre) is cut
    into equal parts no wider than ``1/per_width`` of the spot's azimuthal
    width ``1/(sqrt(n + 1) cos(altitude))``.  Spots reaching within 4 widths of
    the zenith light from every azimuth and are left as they are.  The caller
    sweeps each sector's centre (``SectorTables.azimuths``) and weights it by
    ``SectorTables.weights``.
    """
    if isinstance(sky, str):
        sky = parse_sky(sky)
    base = _sector_bounds(n_sectors)
    parts = np.ones(len(base) - 1, dtype=np.int64)
    for c in sky.components:
        if c.kind != "spot":
            continue
        reach = 4.0 * c.width
        if c.altitude + reach >= HALF_PI:
            continue
        half = math.asin(min(1.0, math.sin(reach) / math.cos(c.altitude)))
        target = c.width / math.cos(c.altitude) / per_width
        for i, (lo, hi) in enumerate(zip(base[:-1], base[1:])):
            # angular distance from the spot's azimuth to the sector, on the circle
            mid = 0.5 * (lo + hi)
            d = abs((c.azimuth - mid + math.pi) % (2.0 * math.pi) - math.pi) - 0.5 * (hi - lo)
            if d <= half:
                parts[i] = max(parts[i], math.ceil((hi - lo) / target))
    out = [base[0]]
    for (lo, hi), m in zip(zip(base[:-1], base[1:]), parts):
        out.extend(lo + (hi - lo) * np.arange(1, m) / m)
        out.append(hi)      # the equal sectors' own bounds, exactly (equal_sectors)
    return np.array(out)


def equal_sectors(tables, n_sectors):
    """For each of ``n_sectors`` equal sectors, the index of the same sector in ``tables``
    (same bounds and centre, bit for bit), or -1 where the sky's refinement cut it.

    The terrain's own outputs (HORIZONS, openness: method section 2.1) are those of the
    equal sectors whatever the sky: the sectors a sky kept are reused, the cut ones swept
    again at their centres (:func:`equal_centres`).
    """
    n = int(n_sectors)
    base = _sector_bounds(n)
    centres = equal_centres(n)
    out = np.full(n, -1, dtype=np.int64)
    b = tables.bounds
    j = np.searchsorted(b, base[:-1])
    for i in range(n):
        k = j[i]
        if (k + 1 < len(b) and b[k] == base[i] and b[k + 1] == base[i + 1]
                and tables.azimuths[k] == centres[i]):
            out[i] = k
    return out


def equal_centres(n_sectors):
    """The centres ``(i + 1/2) 2 pi / Ns`` of equal sectors (as the sweep has them)."""
    return (np.arange(int(n_sectors)) + 0.5) * (2.0 * math.pi / int(n_sectors))


@dataclass(frozen=True)
class SkyCost:
    """What the sweep's tables of a sky cost, known before they are made (:func:`sky_cost`).

    ``sectors``: the sectors swept (``base`` refined across the narrow spots);
    ``angles``: the intervals the tables are expected to need (:func:`estimated_angles`);
    ``bands``: the sky's; ``table_bytes``: the tables on the grid twice as fine, the peak
    of their making.
    """

    sectors: int
    base: int
    angles: int
    bands: int
    spots: int

    @property
    def table_bytes(self):
        return _table_bytes(self.sectors, self.bands, self.angles)

    def describe(self):
        return (f"{self.sectors:,} sectors swept ({self.base} refined across "
                f"{self.spots} spot(s)) and sector tables of about "
                f"{self.table_bytes / 2 ** 20:,.0f} MB ({self.sectors:,} sectors x "
                f"{2 * self.angles + 1:,} angles x {self.bands} band(s))")


def _table_bytes(sectors, bands, angles):
    return sectors * bands * (2 * angles + 1) * 3 * 8


def estimated_angles(sky):
    """The intervals of ``u`` the tables of ``sky`` should need for ``DEFAULT_TOL``.

    A power of two from the narrowest spot's width ``w = 1/sqrt(n + 1)``, about ``140 / w``
    (measured at 48 sectors: n = 50: 1024, n = 400: 4096, n = 10000: 16384; the
    overcast sky 512).  An estimate: :func:`sector_tables` measures the error itself and
    checks the bytes of every grid it tries (:data:`MAX_TABLE_BYTES`).
    """
    widths = [c.width for c in sky.components if c.kind == "spot"]
    if not widths:
        return 2 * MIN_ANGLES
    n = 2 ** math.ceil(math.log2(140.0 / min(widths)))
    return int(min(max(n, MIN_ANGLES), MAX_ANGLES))


def sky_cost(sky, n_sectors):
    """The :class:`SkyCost` of the sweep's tables of ``sky`` at ``n_sectors`` (cheap: the
    refined bounds only, no integral)."""
    if isinstance(sky, str):
        sky = parse_sky(sky)
    spots_ = sum(c.kind == "spot" for c in sky.components)
    if sky.is_uniform:
        sectors = int(n_sectors)
    elif spots_:
        sectors = len(refined_sector_bounds(sky, n_sectors)) - 1
    else:
        sectors = int(n_sectors)
    return SkyCost(sectors, int(n_sectors), estimated_angles(sky), sky.bands, spots_)


_COST_FIX = ("give fewer spots, wider ones (a lower N: 400 is a sun about 3 degrees wide), "
             "or fewer SECTORS")


def check_sky_cost(sky, n_sectors):
    """Raise :class:`SkyCostError` when the sweep of ``sky`` at ``n_sectors`` would sweep more
    than :func:`max_sky_sectors` sectors or make more than :data:`MAX_TABLE_BYTES` of
    tables; returns the :class:`SkyCost` otherwise.  Cheap: before any table is made."""
    if isinstance(sky, str):
        sky = parse_sky(sky)
    cost = sky_cost(sky, n_sectors)
    if sky.is_uniform:
        return cost
    most = max_sky_sectors(n_sectors)
    if cost.sectors > most or cost.table_bytes > MAX_TABLE_BYTES:
        raise SkyCostError(f"this sky would cost {cost.describe()}; at most {most:,} "
                           f"sectors and {MAX_TABLE_BYTES / 2 ** 20:,.0f} MB are allowed",
                           _COST_FIX)
    return cost


def max_sky_sectors(n_sectors):
    """Most sectors a sky may sweep at ``n_sectors``: ``n_sectors + max(n_sectors,
    MAX_REFINED_EXTRA)`` (the refinement at most doubles a large count)."""
    return int(n_sectors) + max(int(n_sectors), MAX_REFINED_EXTRA)


def _check_table_bytes(sky, sectors, n):
    """The guard of every grid :func:`sector_tables` tries (the estimate may be low)."""
    need = _table_bytes(sectors, sky.bands, n)
    if need > MAX_TABLE_BYTES:
        raise SkyCostError(f"this sky's tables would need {need / 2 ** 20:,.0f} MB "
                           f"({sectors:,} sectors x {2 * n + 1:,} angles x {sky.bands} "
                           f"band(s)); at most {MAX_TABLE_BYTES / 2 ** 20:,.0f} MB are "
                           "allowed", _COST_FIX)


def sweep_tables(sky, n_sectors):
    """The tables the sweep uses for ``sky`` at ``n_sectors`` (method §2), or None.

    None for the uniform sky: its closed form (exact on open planes) is kept, so
    uniform output is unchanged bit for bit.  Any other sky gets
    :func:`sector_tables`; a sky with spots on :func:`refined_sector_bounds` of
    ``n_sectors`` (only sectors across a spot narrower than half a sector are
    cut, so a wide spot keeps the equal sectors and a narrow one is resolved:
    on the Delft lidar DSM an n = 400 spot at 41 deg has p99 0.10 at 48 equal
    sectors, 0.0075 refined).
    """
    if isinstance(sky, str):
        sky = parse_sky(sky)
    if sky.is_uniform:
        return None
    check_sky_cost(sky, n_sectors)
    if any(c.kind == "spot" for c in sky.components):
        tables = sector_tables(sky, refined_sector_bounds(sky, n_sectors))
    else:
        tables = sector_tables(sky, n_sectors)
    # the sectors the refinement kept swept at the equal sectors' centres, bit for bit
    base = _sector_bounds(n_sectors)
    az = tables.azimuths.copy()
    k = np.searchsorted(tables.bounds, base[:-1])
    kept = (k + 1 < len(tables.bounds))
    kept[kept] &= ((tables.bounds[k[kept]] == base[:-1][kept])
                   & (tables.bounds[k[kept] + 1] == base[1:][kept]))
    az[k[kept]] = equal_centres(n_sectors)[kept]
    return replace(tables, azimuths=az)
