"""The sky model: the radiance of a sky, uniform or not, and its text form (method.html section 2).

The paper's equation 1 lights a point by every direction of the sky it sees,
``V = (1/pi) int_S L(omega) cos(gamma) d omega``, and its section 2.1 describes
the skies: a sun as a ``cos^n`` spot (n from 10 to 400), several spots as a
sum, coloured sources as a red-green-blue tuple; section 2.2 takes the uniform
sky.  This module defines those skies (:class:`Sky`, a sum of :class:`Component`
terms, each band normalised so that an open horizontal plain is 1) and their
text form (:func:`parse_sky`, :meth:`Sky.spec`), with the composite Gauss-Legendre
rule their integrals use.  Their sector tables, what the horizon technique
reads, are in :mod:`.sky_tables`; the multi-hillshade technique's weights of its
point sources under a sky in :mod:`.sky_weights`.

Pure NumPy: no QGIS, GDAL or Numba import.
"""
import math
from dataclasses import dataclass, field

import numpy as np

HALF_PI = 0.5 * math.pi
#: Largest cos^n exponent accepted: n = 10000 is a spot 0.6 degrees wide.
MAX_EXPONENT = 10000.0

SPEC_HELP = ("a sky is 'uniform', 'overcast', or spots 'spot:AZIMUTH,ALTITUDE,N,WEIGHT' "
             "(degrees; cos^N falloff; WEIGHT the share of an open plain's light), several "
             "joined by ';', each optionally coloured with ',rgb=R/G/B', e.g. "
             "'overcast:0.3;spot:315,45,50,1,rgb=1/0.9/0.7'")


#: Most characters of a user's text a message quotes (a 100,000-character spec is not echoed).
QUOTE_CHARS = 80


def quote(text, limit=QUOTE_CHARS):
    """``repr(text)`` of at most ``limit`` characters of it, saying how long the rest is."""
    text = str(text)
    if len(text) <= limit:
        return repr(text)
    return f"{text[:limit]!r}... ({len(text):,} characters)"


# --------------------------------------------------------------------------- sky components

@dataclass(frozen=True)
class Component:
    """One term of a sky: ``kind`` 'uniform', 'overcast' or 'spot'.

    ``weight`` is the share of the light an open horizontal plain receives from
    it (not the paper's peak radiance L_max: a cos^400 spot of L_max 1 would
    light a plain 200 times less than the uniform sky); ``rgb`` (or None)
    multiplies the weight per band.  Spot: ``azimuth`` (clockwise from north)
    and ``altitude`` in radians, ``exponent`` n.
    """

    kind: str
    weight: float = 1.0
    rgb: tuple = None
    azimuth: float = 0.0
    altitude: float = HALF_PI
    exponent: float = 1.0

    def radiance(self, theta, phi):
        """Relative radiance (not normalised) at inclination theta, azimuth phi (radians)."""
        theta = np.asarray(theta, dtype=np.float64)
        if self.kind == "uniform":
            return np.ones(np.broadcast(theta, phi).shape)
        if self.kind == "overcast":
            # CIE standard overcast sky (Moon and Spencer 1942): L/L_zenith = (1 + 2 sin h)/3
            return np.broadcast_to((1.0 + 2.0 * np.sin(theta)) / 3.0,
                                   np.broadcast(theta, phi).shape).copy()
        cg = (np.sin(theta) * math.sin(self.altitude)
              + np.cos(theta) * math.cos(self.altitude) * np.cos(np.asarray(phi) - self.azimuth))
        return _pow_pos(cg, self.exponent)

    @property
    def azimuthal(self):
        """True when the radiance varies with azimuth."""
        return self.kind == "spot"

    @property
    def width(self):
        """Angular scale (radians) over which the radiance changes: what the quadrature resolves."""
        if self.kind == "spot":
            return 1.0 / math.sqrt(self.exponent + 1.0)
        return 1.0

    def plain_response(self):
        """``(1/pi) int_hemisphere L sin(theta) d omega``: what this radiance gives an open plain.

        Uniform 1, overcast 7/9; a spot by a 1-D integral about its centre: at
        angle c from the centre and position angle psi, ``sin theta =
        sin h cos c + cos h sin c cos psi``, whose positive part integrates over
        psi in closed form.
        """
        if self.kind == "uniform":
            return 1.0
        if self.kind == "overcast":
            return 7.0 / 9.0
        n = self.exponent
        # cos^n c is negligible beyond c_max; resolve its width 1/sqrt(n) finely
        c_max = min(HALF_PI, math.acos(math.exp(math.log(1e-18) / n)) if n > 0 else HALF_PI)
        c, w = composite_gauss(0.0, c_max, max(64, int(40 * c_max / self.width)), 8)
        a = math.sin(self.altitude) * np.cos(c)
        b = math.cos(self.altitude) * np.sin(c)
        with np.errstate(divide="ignore", invalid="ignore"):
            psi0 = np.arccos(np.clip(-a / np.where(b > 0, b, 1.0), -1.0, 1.0))
        F = np.where(a >= b, 2.0 * math.pi * a,
                     np.where(a <= -b, 0.0, 2.0 * (a * psi0 + b * np.sin(psi0))))
        return float(np.sum(w * np.cos(c) ** n * np.sin(c) * F) / math.pi)

    def spec(self):
        if self.kind == "spot":
            s = (f"spot:{math.degrees(self.azimuth):g},{math.degrees(self.altitude):g},"
                 f"{self.exponent:g},{self.weight:g}")
        else:
            s = f"{self.kind}:{self.weight:g}"
        if self.rgb is not None:
            s += ",rgb=" + "/".join(f"{v:g}" for v in self.rgb)
        return s


def _pow_pos(x, n):
    """``max(x, 0)^n``: the spot is dark beyond 90 degrees from its centre (paper section 2.1)."""
    x = np.maximum(x, 0.0)
    if float(n).is_integer():
        return x ** int(n)
    return np.power(x, n)


@dataclass(frozen=True)
class Sky:
    """A sky: a sum of components, 1 band (grey) or 3 (red, green, blue).

    Each band is normalised on its own so that an open horizontal plain is 1:
    ``L_b = sum_c (w_cb / sum_c' w_c'b) L_c / P_c`` with P_c the component's
    :meth:`Component.plain_response` and ``w_cb = weight * rgb[b]``.  A sky
    with one coloured source alone is therefore white; colour shows between
    sources of different colours.
    """

    components: tuple
    _responses: tuple = field(default=None, compare=False, repr=False)

    def __post_init__(self):
        if not self.components:
            raise ValueError("a sky needs at least one component; " + SPEC_HELP)
        w = self.weights()
        with np.errstate(over="ignore", invalid="ignore"):
            total = w.sum(axis=0)
        if not (np.all(np.isfinite(w)) and np.all(np.isfinite(total))):
            raise ValueError("the weights (times their rgb values) add up to more than a "
                             "floating-point number holds; weights are shares of the light, "
                             "only their ratios count: write them on a smaller scale, e.g. "
                             "'overcast:1;uniform:1' rather than 'overcast:1e308;uniform:1e308'")
        if np.any(total <= 0):
            raise ValueError("every band needs a positive total weight (all weights or rgb "
                             "values of a band are 0); " + SPEC_HELP)
        object.__setattr__(self, "_responses",
                           tuple(c.plain_response() for c in self.components))

    @property
    def bands(self):
        return 3 if any(c.rgb is not None for c in self.components) else 1

    @property
    def is_uniform(self):
        """True for the uniform sky (any mix of uniform components): the closed form applies.

        Coloured uniform components still give identical bands (each band is
        normalised to the plain), so one band of the closed form serves all.
        """
        return all(c.kind == "uniform" for c in self.components)

    def weights(self):
        """``(components, bands)`` array of weight * rgb (grey components: alike in every band)."""
        nb = 3 if any(c.rgb is not None for c in self.components) else 1
        rows = []
        for c in self.components:
            rgb = c.rgb if c.rgb is not None else (1.0,) * nb
            rows.append([c.weight * v for v in rgb][:nb])
        return np.array(rows, dtype=np.float64)

    def mix(self):
        """``(components, bands)`` factors f_cb with ``L_b = sum_c f_cb L_c``: see the class."""
        w = self.weights()
        return (w / w.sum(axis=0)) / np.array(self._responses)[:, None]

    def radiance(self, theta, phi):
        """Normalised radiance per band, shape ``(bands,) + broadcast(theta, phi).shape``."""
        shape = np.broadcast(theta, phi).shape
        out = np.zeros((self.bands,) + shape)
        for c, fc in zip(self.components, self.mix()):
            out += fc.reshape((-1,) + (1,) * len(shape)) * c.radiance(theta, phi)[None]
        return out

    def spec(self):
        """The canonical text spec (parse_sky(sky.spec()) == sky)."""
        return ";".join(c.spec() for c in self.components)


def uniform(weight=1.0, rgb=None):
    """The uniform sky of the paper's section 2.2 (L constant)."""
    return Sky((_uniform_c(weight, rgb),))


def cie_overcast(weight=1.0, rgb=None):
    """The CIE standard overcast sky: radiance ``(1 + 2 sin(elevation))/3`` of the zenith's."""
    return Sky((_overcast_c(weight, rgb),))


def spots(items, base=None, base_weight=0.0):
    """Several cos^n spots (paper section 2.1), optionally over a uniform or overcast base.

    ``items``: iterables ``(azimuth_deg, altitude_deg, n, weight)`` or
    ``(azimuth_deg, altitude_deg, n, weight, (r, g, b))``.  ``base``: None,
    'uniform' or 'overcast', with ``base_weight`` (its share, like a spot's
    weight).
    """
    comps = []
    if base is not None:
        if base not in ("uniform", "overcast"):
            raise ValueError(f"base must be None, 'uniform' or 'overcast', not {base!r}")
        comps.append((_uniform_c if base == "uniform" else _overcast_c)(base_weight, None))
    for it in items:
        it = tuple(it)
        if len(it) not in (4, 5):
            raise ValueError(f"a spot is (azimuth, altitude, n, weight[, (r, g, b)]), "
                             f"not {quote(it)}")
        comps.append(_spot_c(*it))
    return Sky(tuple(comps))


def _check_weight(w, what):
    w = float(w)
    if not math.isfinite(w) or w < 0:
        raise ValueError(f"{what}: the weight must be a finite number >= 0, not {w!r}")
    return w


def _check_rgb(rgb, what):
    if rgb is None:
        return None
    rgb = tuple(float(v) for v in rgb)
    if len(rgb) != 3 or not all(math.isfinite(v) and v >= 0 for v in rgb):
        raise ValueError(f"{what}: rgb must be three finite numbers >= 0 (R/G/B), not {rgb!r}")
    return rgb


def _uniform_c(weight, rgb):
    return Component("uniform", _check_weight(weight, "uniform"), _check_rgb(rgb, "uniform"))


def _overcast_c(weight, rgb):
    return Component("overcast", _check_weight(weight, "overcast"), _check_rgb(rgb, "overcast"))


def _spot_c(azimuth_deg, altitude_deg, n, weight=1.0, rgb=None):
    what = f"spot {azimuth_deg!r},{altitude_deg!r},{n!r}"
    az, alt, n = float(azimuth_deg), float(altitude_deg), float(n)
    if not math.isfinite(az):
        raise ValueError(f"{what}: the azimuth must be a finite number of degrees")
    if not (math.isfinite(alt) and 0.0 <= alt <= 90.0):
        raise ValueError(f"{what}: the altitude must be from 0 to 90 degrees, not {alt:g}")
    if not (math.isfinite(n) and 1.0 <= n <= MAX_EXPONENT):
        raise ValueError(f"{what}: the exponent N must be from 1 to {MAX_EXPONENT:g} "
                         f"(the paper uses 10 to 400), not {n:g}")
    return Component("spot", _check_weight(weight, what), _check_rgb(rgb, what),
                     math.radians(az % 360.0), math.radians(alt), n)


def parse_sky(spec):
    """A :class:`Sky` from its text form (a QGIS string parameter); ValueError says how to fix it.

    Grammar (case and spaces ignored): components joined by ``;``, each one of
    ``uniform[:WEIGHT]``, ``overcast[:WEIGHT]`` (also ``cie``),
    ``spot:AZIMUTH,ALTITUDE,N[,WEIGHT]`` (degrees; WEIGHT default 1), any of
    them followed by ``,rgb=R/G/B``.  Examples: ``uniform``, ``overcast``,
    ``spot:315,45,50,1;spot:135,30,20,0.5``,
    ``overcast:0.2;spot:315,45,50,1,rgb=1/0.9/0.7;spot:135,30,20,0.5,rgb=0.6/0.7/1``.
    """
    if not isinstance(spec, str) or not spec.strip():
        raise ValueError("the sky is empty; " + SPEC_HELP)
    comps = []
    items = [s.strip() for s in spec.strip().strip(";").split(";")]
    for pos, item in enumerate(items, 1):
        where = f"sky item {pos} ({quote(item)})"
        if not item:
            raise ValueError(f"{where}: empty item (two ';' in a row); " + SPEC_HELP)
        kind, nums, rgb = _tokenize_item(item, where)
        try:
            comps.append(_parse_component(kind, nums, rgb, where))
        except ValueError as e:
            msg = str(e)
            raise ValueError(msg if msg.startswith("sky item") else f"{where}: {msg}") from None
    if any(c.rgb is not None for c in comps):
        comps = [c if c.rgb is not None else Component(c.kind, c.weight, (1.0, 1.0, 1.0),
                                                       c.azimuth, c.altitude, c.exponent)
                 for c in comps]
    return Sky(tuple(comps))


def _tokenize_item(item, where):
    """One sky item ``KIND[:N,N,...][,rgb=R/G/B]`` split into (kind, numbers, rgb or None).

    The kind ends at the first ``:`` or ``,``: ``overcast,rgb=1/0.9/0.7`` (no weight) is
    ``overcast:1,rgb=1/0.9/0.7``, as the help's "any component may end with ,rgb=R/G/B" says.
    """
    cut = min((i for i in (item.find(":"), item.find(",")) if i >= 0), default=len(item))
    kind, rest = item[:cut].strip().lower(), item[cut + 1:]
    args = [a.strip() for a in rest.split(",")] if rest.strip() else []
    rgb = None
    nums = []
    for a in args:
        if a.lower().startswith("rgb"):
            key, eq, val = a.partition("=")
            parts = val.split("/")
            if not eq or len(parts) != 3:
                raise ValueError(f"{where}: write the colour as rgb=R/G/B, e.g. rgb=1/0.9/0.7")
            try:
                rgb = tuple(float(v) for v in parts)
            except ValueError:
                raise ValueError(f"{where}: rgb=R/G/B needs three numbers, "
                                 f"not {quote(val)}") from None
        elif rgb is not None:
            raise ValueError(f"{where}: rgb=R/G/B must come last")
        else:
            try:
                nums.append(float(a))
            except ValueError:
                raise ValueError(f"{where}: {quote(a)} is not a number; " + SPEC_HELP) from None
    return kind, nums, rgb


def _parse_component(kind, nums, rgb, where):
    """The :class:`Component` of one tokenized sky item; ValueError if its numbers do not fit."""
    if kind == "uniform":
        if len(nums) > 1:
            raise ValueError(f"{where}: uniform takes at most a weight (uniform:WEIGHT)")
        return _uniform_c(nums[0] if nums else 1.0, rgb)
    if kind in ("overcast", "cie", "cie_overcast"):
        if len(nums) > 1:
            raise ValueError(f"{where}: overcast takes at most a weight (overcast:WEIGHT)")
        return _overcast_c(nums[0] if nums else 1.0, rgb)
    if kind == "spot":
        if len(nums) not in (3, 4):
            raise ValueError(f"{where}: a spot needs AZIMUTH,ALTITUDE,N[,WEIGHT], e.g. "
                             f"spot:315,45,50,1 (got {len(nums)} numbers)")
        return _spot_c(*nums, rgb=rgb)
    raise ValueError(f"{where}: unknown kind {quote(kind)}; " + SPEC_HELP)


# --------------------------------------------------------------------------- quadrature

def gauss_nodes(npt):
    """Gauss-Legendre nodes and weights on [0, 1]."""
    x, w = np.polynomial.legendre.leggauss(npt)
    return 0.5 * (x + 1.0), 0.5 * w


def composite_gauss(lo, hi, nsub, npt):
    """Composite Gauss-Legendre nodes and weights on [lo, hi]."""
    x, w = gauss_nodes(npt)
    edges = np.linspace(lo, hi, int(nsub) + 1)
    h = np.diff(edges)[:, None]
    return (edges[:-1, None] + h * x).ravel(), (h * w).ravel()


class SkyCostError(ValueError):
    """A sky that would cost more than a run allows (:func:`~.sky_tables.check_sky_cost`,
    :func:`~.sky_weights.check_weights_cost`): ``problem`` says what it would cost, ``fix``
    what to change; ``str()`` is both."""

    def __init__(self, problem, fix):
        super().__init__(f"{problem}; {fix}")
        self.problem, self.fix = problem, fix
