"""The multi-hillshade sum of one tile (method.html section 7, paper section 3.1), without QGIS.

``V2 = sum_i w_i G_i vis_i / sum_i w_i sin(theta_i)``: GDAL's hillshade ``G_i``
under each point source of :mod:`core.sky.sky_weights`, times its cast-shadow
mask from one horizon sweep per azimuth (:mod:`core.hillshade.shadows`), weighted by
equation 2.  Used by ``skyshade:multihillshade``, ``skyshade:pointshade`` and
``scripts/bench_multihillshade.py``.  Memory: a few tile-sized arrays; the N
renderings are summed as they are made, never held.
"""
import functools
import math
import time

import numpy as np

from .gdal_hillshade import TileHillshader
from ..horizon.horizons import HorizonSweep
from .shadows import apply_point_shadow, lit_mask, ring_lit_masks


class Timing(dict):
    """Seconds spent per stage, summed over tiles: gdal, shadows, accumulate, other; and
    counts: sources rendered, horizon sweeps, shadow masks skipped, core cells in cast
    shadow (skyshade:pointshade's)."""

    STAGES = ("gdal", "shadows", "accumulate", "other")

    def __init__(self):
        super().__init__({k: 0.0 for k in self.STAGES})
        self.sources = 0
        self.sweeps = 0
        self.skipped_masks = 0
        self.shaded = 0

    def add(self, stage, t0):
        t = time.perf_counter()
        self[stage] += t - t0
        return t

    def summary(self):
        total = sum(self.values()) or 1e-12
        parts = ", ".join(f"{k} {self[k]:.2f} s ({100 * self[k] / total:.0f} %)"
                          for k in self.STAGES)
        return f"{total:.2f} s: {parts}"


def _source_done(done, total, timing, progress):
    """Count one rendered source; progress(done, total) returning True cancels."""
    done += 1
    timing.sources += 1
    if progress is not None and progress(done, total):
        raise InterruptedError("cancelled")
    return done


def _prepare(z, geometry, where, timing, height_offset):
    """A tile's shared set-up: (timing, t, valid cells, its HorizonSweep, its TileHillshader).

    ``where``: HorizonSweep's (origin, shape, radius, curvature, far_field, core).  ``t``
    is the clock reading the caller's next ``timing.add("other", t)`` starts from.
    """
    timing = timing if timing is not None else Timing()
    t = time.perf_counter()
    valid = np.isfinite(z)
    sweep = HorizonSweep(z, geometry, *where[:4], far_field=where[4], core=where[5])
    hs = TileHillshader(z, geometry, sweep.P, sweep.Q, offset=height_offset)
    return timing, t, valid, sweep, hs


def _point_shadow(G, sweep, azimuth, altitude, weight, timing):
    """G with the one source's cast shadows darkened by ``weight``; returns (G, lit mask)."""
    t = time.perf_counter()
    lit = lit_mask(sweep.horizon_tan(azimuth), altitude)
    timing.sweeps += 1
    G = apply_point_shadow(G, lit, weight)
    timing.add("shadows", t)
    return G, lit


def multihillshade_tile(z, geometry, samples, shadows=True, *, origin=(0, 0), shape=None,
                        radius=0.0, curvature=False, point_shadow=None, progress=None,
                        timing=None, height_offset=None, sky=None, far_field=None, core=None):
    """Diffuse sky shade V2 of one tile by the multi-hillshade technique.

    z, geometry, origin, shape, radius, curvature, far_field: as for :class:`HorizonSweep`
    (heights with Z_FACTOR applied, NaN = nodata).  ``samples``: a
    :class:`core.sky.sky_weights.SkySamples`.  ``shadows``: apply each source's cast
    shadows (False: the paper's shading without shadowing).  ``point_shadow``:
    None or ``(azimuth, altitude, weight)`` (radians, radians, 0..1) for
    :func:`core.hillshade.shadows.apply_point_shadow`.  ``progress(done, total)`` is called
    after each source; returning True raises InterruptedError.  ``timing``: a
    :class:`Timing` to add this tile's seconds to.  ``height_offset``: the raster's
    lowest height, subtracted before GDAL's float32 copy (tiles then equal one tile).
    ``sky``: None or the uniform sky (the paper's weights, unchanged), or any
    other :class:`~.sky_model.Sky` (or spec): its sources weighted by
    :func:`~.sky_weights.source_weights` (method §7), V per band.
    ``far_field``: the raster's pyramid, ``core``: the cells that count, as for
    :class:`HorizonSweep` (method §5.1, §4.6).

    Returns V2 (float64, NaN at nodata): 1 on an open plain for every N; under a
    coloured sky ``(3, rows, cols)``.
    """
    timing, t, valid, sweep, hs = _prepare(z, geometry,
                                           (origin, shape, radius, curvature, far_field, core),
                                           timing, height_offset)
    W = _sky_source_weights(sky, samples)
    if W is None:
        sums, done, t = _ring_sums(samples, shadows, sweep, hs, timing, progress, t)
        V = _zenith_and_normalise(samples, sums, hs, valid, timing, t)
    else:
        V, done = _sky_sum(samples, W, shadows, (sweep, hs, valid), timing, progress, t)
    _source_done(done, samples.count, timing, progress)
    if point_shadow is not None and point_shadow[2] > 0:
        V, _ = _point_shadow(V, sweep, *point_shadow, timing)
    return V


def _sky_source_weights(sky, samples):
    """``(bands, N)`` source weights of a non-uniform sky, or None for the uniform one."""
    if sky is None:
        return None
    from ..sky.sky_model import parse_sky
    from ..sky.sky_weights import source_weights
    sky = parse_sky(sky) if isinstance(sky, str) else sky
    return None if sky.is_uniform else source_weights(sky, samples)


def _sky_sum(samples, W, shadows, tile, timing, progress, t):
    """``V2_b = sum_j W_bj G_j vis_j / sum_j W_bj G_j(plain)`` (method §7); returns (V, done).

    Float sums per band (the weights vary along a ring); a source of weight 0 in
    every band (far from a narrow spot) is not rendered, an azimuth with none
    is not swept.  No clip at 1: a slope facing a spot is brighter than a plain.
    The divisor is the sum itself on an open horizontal plain, ``G_j(plain)`` the
    Byte GDAL gives a flat cell under source j (``sin(theta_j)`` to +-1/508, decoded),
    added in the same order, so that a plain is exactly 1 in every band: with
    ``sin(theta_j)`` the Bytes' rounding left a plain at 0.9989 to 1.0022 under
    skies whose weight sits on a few sources.
    """
    sweep, hs, valid = tile
    n_rings, naz = samples.n_rings, samples.n_azimuths
    if not np.all(np.isfinite(W)):
        raise ValueError("the sky's source weights are not finite numbers; check its "
                         "weights and rgb values")
    acc = np.zeros((W.shape[0],) + valid.shape)
    plain = np.zeros(W.shape[0])
    done = 0
    for j, phi in enumerate(samples.azimuths):
        cols = [k * naz + j for k in range(n_rings)]
        masks = [None] * n_rings
        if shadows and W[:, cols].any():
            masks = ring_lit_masks(sweep.horizon_tan(phi), samples.ring_inclinations)
            timing.sweeps += 1
            t = timing.add("shadows", t)
        for k, col in enumerate(cols):
            if W[:, col].any():
                G = _decoded(hs, math.degrees(phi), math.degrees(samples.ring_inclinations[k]),
                             masks[k], timing, t)
                t = time.perf_counter()
                acc += W[:, col, None, None] * G[None]
                plain += W[:, col] * _plain_shade(math.degrees(phi),
                                                  math.degrees(samples.ring_inclinations[k]))
                t = timing.add("accumulate", t)
            done = _source_done(done, samples.count, timing, progress)
    acc += W[:, -1, None, None] * _decoded(hs, 0.0, 90.0, None, timing, t)[None]
    plain += W[:, -1] * _plain_shade(0.0, 90.0)
    t = time.perf_counter()
    V = acc / plain[:, None, None]
    V[:, ~valid] = np.nan
    timing.add("accumulate", t)
    return (V[0] if V.shape[0] == 1 else V), done


@functools.lru_cache(maxsize=None)
def _plain_shade(azimuth_deg, altitude_deg):
    """The decoded Byte GDAL's hillshade gives a flat cell under one source (sin(altitude)
    rounded as every Byte is), as :func:`_decoded` decodes it."""
    class _Unit:
        dx_rows = np.ones(5)
        dy = 1.0

    B = TileHillshader(np.zeros((5, 5)), _Unit).shade_bytes(azimuth_deg, altitude_deg)
    return (float(B[2, 2]) - 1.0) / 254.0


def _decoded(hs, azimuth_deg, altitude_deg, lit, timing, t):
    """GDAL's hillshade bytes decoded to max(0, cos gamma) (float), 0 where ``lit`` is False."""
    B = hs.shade_bytes(azimuth_deg, altitude_deg)
    timing.add("gdal", t)
    G = (B.astype(np.float64) - 1.0) / 254.0    # nodata (0) gives -1/254: masked at the end
    if lit is not None:
        G[~lit] = 0.0
    return G


def _ring_sums(samples, shadows, sweep, hs, timing, progress, t):
    """Per ring, the sum over azimuths of the lit sources' GDAL bytes less 1; returns (sums, done, t).

    Integers, so the sum is exact and cheap: each is (B - 1) = 254 max(0, cos gamma),
    and 2m * 255 < 65536 for m <= 128 azimuths.
    """
    n_rings = samples.n_rings
    rows, cols = sweep.z.shape
    sums = [np.zeros((rows, cols), dtype=np.uint16) for _ in range(n_rings)]
    total = samples.count
    done = 0
    t = timing.add("other", t)
    for phi in samples.azimuths:
        masks = [None] * n_rings
        if shadows:
            # rings above this azimuth's highest horizon get no mask (nothing to shadow)
            masks = ring_lit_masks(sweep.horizon_tan(phi), samples.ring_inclinations)
            timing.sweeps += 1
            t = timing.add("shadows", t)
        az_deg = math.degrees(phi)
        for k in range(n_rings):
            B = hs.shade_bytes(az_deg, math.degrees(samples.ring_inclinations[k]))
            t = timing.add("gdal", t)
            np.subtract(B, 1, out=B)  # nodata 0 wraps to 255: masked at the end
            if masks[k] is not None:
                np.add(sums[k], B, out=sums[k], where=masks[k])
            else:
                timing.skipped_masks += bool(shadows)
                np.add(sums[k], B, out=sums[k])
            t = timing.add("accumulate", t)
            done = _source_done(done, total, timing, progress)
            t = time.perf_counter()
    return sums, done, t


def _zenith_and_normalise(samples, sums, hs, valid, timing, t):
    """Add the zenith source and divide by the plain's response (method section 7); returns V."""
    rows, cols = valid.shape
    zenith = np.zeros((rows, cols), dtype=np.uint16)
    # the zenith source: never shadowed on a height field
    B = hs.shade_bytes(0.0, 90.0)
    t = timing.add("gdal", t)
    np.subtract(B, 1, out=B)
    np.add(zenith, B, out=zenith)
    acc = zenith * (samples.zenith_weight / 254.0)
    for k in range(samples.n_rings):
        acc += sums[k] * (samples.ring_weights[k] / 254.0)
    V = acc / samples.plain_response()
    # GDAL's Byte rounding (+-1/508 a source) lifts open flats up to 1 + 0.004; the true
    # V never exceeds 1, so the clip only removes error (tests/test_properties.py)
    np.minimum(V, 1.0, out=V)
    V[~valid] = np.nan
    timing.add("accumulate", t)
    return V


def pointshade_tile(z, geometry, azimuth, altitude, darkening, *, origin=(0, 0), shape=None,
                    radius=0.0, curvature=False, timing=None, height_offset=None,
                    far_field=None, core=None):
    """GDAL hillshade (decoded cos gamma) of one tile, cast shadows darkened.

    ``azimuth``, ``altitude`` in radians; ``darkening`` 0..1 is the fraction by
    which cast-shadowed cells are reduced (:func:`core.hillshade.shadows.apply_point_shadow`).
    ``origin``, ``shape``, ``radius``, ``curvature``, ``height_offset``, ``far_field``,
    ``core``: as for :func:`multihillshade_tile`.
    Returns (shade float64 with NaN at nodata, lit mask or None without shadows).
    """
    timing, t, valid, sweep, hs = _prepare(z, geometry,
                                           (origin, shape, radius, curvature, far_field, core),
                                           timing, height_offset)
    t = timing.add("other", t)
    G = hs.shade(math.degrees(azimuth), math.degrees(altitude))
    timing.sources += 1
    timing.add("gdal", t)
    lit = None
    if darkening > 0:
        G, lit = _point_shadow(G, sweep, azimuth, altitude, darkening, timing)
    G[~valid] = np.nan
    return G, lit
