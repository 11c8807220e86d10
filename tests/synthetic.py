"""Synthetic rasters with closed-form answers (help/method.html §9).

Every builder returns a :class:`Case`.  It unpacks as ``z, geometry, points``
with ``points`` a list of ``(row, col, expected_V)`` on cell centres, 2 or
more cells from any break of slope (so that Horn's 3x3 normal is the facet's),
and it also carries

* ``case.svf``: a list of ``(row, col, expected_SVF)``, SVF = 1 - mean
  sin(max(Theta, 0)) over all azimuths (closed form, or fine quadrature of the
  analytic horizon where there is none);
* ``case.horizon(row, col, phi)``: the analytic terrain horizon Theta (radians,
  -pi/2 where nothing is ahead) at a test point, for azimuths ``phi``; used to
  form "sampled closed forms" at the core's own azimuths (:func:`sampled_v`,
  :func:`sampled_svf`), which separate the horizon error from the error of
  the Ns-point azimuth quadrature;
* ``case.normal(row, col)``: the analytic (p, q) of the facet at a test point;
* ``case.info``: the parameters and the effective geometry used.

Extruded features (canyons, ramps, profiles) repeat each test point at 5
successive positions along the axis: the sweep lines pass every cell at a
different lateral offset, and a feature that is the same all along its axis
must give the same answer at every one of them.

Conventions: row 0 north, x east = col * dx, y north = -row * dy, heights in
metres (float64), azimuth clockwise from north.  The raster's surface is the
bilinear one through the cell centres, so a vertical jump is a one-cell ramp;
each closed form is written for the raster's geometry (method.html §9): a trench
of n floor cells between walls has the effective width (n + 1) * c (the
wall's top corner is the first wall cell's centre).

"Infinite" features.  The core computes V from a few rays per cell (the
sector centres; for the sector modes 4 sub-rays per sector), so a raster is
"long enough" when every such ray from every test point meets the
horizon-forming edge inside the raster: then the raster's end does not enter
the computed value at all, and the expected values are the closed forms of
the *infinite* features.  The builders size the rasters for that (argument
``min_ray_angle``, default half a sector at 32 sectors, the closest a sector
centre comes to an axis; :data:`SUBRAY_ANGLE` for the sector modes).
``case.info['edge_bound']`` reports how much the finite extent would change
the *continuous* integral (irrelevant for sampled rays, given for reference).
"""
import math
import pathlib
import sys

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import _pkg  # noqa: E402,F401  (registers the repository root as package "skyshade")

from skyshade.core.geometry import GridGeometry  # noqa: E402
from skyshade.core.horizon.horizons import DEFAULT_SECTORS  # noqa: E402

# closest a sector centre comes to an axis at 32 sectors: half a sector
CENTRE_RAY_ANGLE = math.pi / 32
# closest of the 4 sub-rays at 32 sectors (at +-1/8 and +-3/8 of the sector width
# from its centre; sector edges lie on the axes): an eighth of a sector
SUBRAY_ANGLE = (2.0 * math.pi / 32) / 8.0


class Case(tuple):
    """``(z, geometry, points)`` plus ``svf``, ``horizon`` and ``info``."""

    def __new__(cls, z, geometry, points, svf=None, horizon=None, info=None, normal=None):
        self = super().__new__(cls, (z, geometry, points))
        self.svf = list(svf or [])
        self._horizon = horizon
        self._normal = normal
        self.info = dict(info or {})
        return self

    @property
    def z(self):
        return self[0]

    @property
    def geometry(self):
        return self[1]

    @property
    def points(self):
        return self[2]

    def horizon(self, row, col, phi):
        """Analytic terrain horizon (radians) at test point (row, col)."""
        return np.asarray(self._horizon(row, col, np.asarray(phi, dtype=np.float64)))

    def normal(self, row, col):
        """Analytic (p, q) = (dz/deast, dz/dnorth) of the surface at a test point."""
        if self._normal is None:
            return 0.0, 0.0
        return self._normal(row, col)


# ---------------------------------------------------------------------------
# closed forms (continuous)
# ---------------------------------------------------------------------------
def v_plane(delta):
    """Open tilted plane of slope delta (radians): (1 + cos delta) / 2."""
    return 0.5 * (1.0 + math.cos(delta))


def svf_plane(delta):
    """SVF of an open plane: the uphill half sees tan(Theta) = tan(delta) cos(psi),
    and (1/2pi) int sin(atan(k cos psi)) dpsi over that half = atan(k)/pi."""
    return 1.0 - delta / math.pi


def v_canyon(H, W, x=0.0):
    """Infinite symmetric canyon, walls H, width W, at offset x from the floor's
    midline: (cos b1 + cos b2)/2, b = atan(H / (W/2 -+ x)); 1/sqrt(1+(2H/W)^2) at x=0."""
    b1 = math.atan(H / (0.5 * W - x))
    b2 = math.atan(H / (0.5 * W + x))
    return 0.5 * (math.cos(b1) + math.cos(b2))


def svf_canyon(H, W, x=0.0):
    """SVF on the canyon floor: a wall at distance d gives tan(Theta) = (H/d)|sin psi|
    over half the circle, whose mean sin over the full circle is atan(H/d)/pi."""
    return 1.0 - (math.atan(H / (0.5 * W - x)) + math.atan(H / (0.5 * W + x))) / math.pi


def v_pit(R, D, r=0.0):
    """Cylindrical pit, radius R, depth D, floor point at r from the axis."""
    if r == 0.0:
        return R * R / (R * R + D * D)
    num = D * D + r * r - R * R
    den = math.sqrt((D * D + r * r + R * R) ** 2 - 4.0 * r * r * R * R)
    return 0.5 * (1.0 - num / den)


def v_bowl(a, D):
    """Spherical-cap bowl, rim radius a, depth D: a^2/(a^2 + D^2) at every bowl point."""
    return a * a / (a * a + D * D)


def v_ramp_on(H, L):
    """On the ramp of the paper's Figure 1: an open plane of slope atan(H/L)."""
    return v_plane(math.atan2(H, L))


def v_ramp_lower(H, L, d):
    """Lower plateau at distance d from the ramp's foot: (1 + cos atan(H/(L+d)))/2."""
    return 0.5 * (1.0 + math.cos(math.atan(H / (L + d))))


def v_profile(t_plus, t_minus, delta):
    """2-D extruded profile: (cos(a+ + delta) + cos(a- - delta))/2.

    ``t_plus``/``t_minus``: the clamped cross-section horizons (radians) on
    the + and - side, i.e. max(terrain horizon, 0, tangent plane); ``delta``:
    the tilt of the normal toward the + side (the surface falls toward +).
    """
    return 0.5 * (math.cos(t_plus + delta) + math.cos(t_minus - delta))


def svf_profile(theta_plus, theta_minus):
    """SVF of an extruded profile from the terrain horizons (radians) either side."""
    return 1.0 - (max(theta_plus, 0.0) + max(theta_minus, 0.0)) / math.pi


def v_from_horizon(theta, phi, p, q):
    """method.html §2 averaged over the azimuths ``phi`` (equal weights) for the
    terrain horizons ``theta`` (radians) and the normal (p, q)."""
    theta = np.asarray(theta, dtype=np.float64)
    g = p * np.sin(phi) + q * np.cos(phi)
    T = np.maximum(np.maximum(theta, 0.0), np.arctan(g))
    root = math.sqrt(1.0 + p * p + q * q)
    term = np.cos(T) ** 2 / root - g / root * (0.5 * math.pi - T - np.sin(T) * np.cos(T))
    return float(np.mean(term))


def svf_from_horizon(theta):
    return float(1.0 - np.mean(np.sin(np.maximum(np.asarray(theta), 0.0))))


def fine_azimuths(n=20000):
    return (np.arange(n) + 0.5) * (2.0 * math.pi / n)


def sector_azimuths(n):
    return (np.arange(n) + 0.5) * (2.0 * math.pi / n)


def sampled_v(case, row, col, p, q, n_sectors=DEFAULT_SECTORS):
    """The closed form sampled at the core's sector centres: method.html §2 with the
    analytic horizons at the same Ns azimuths (no azimuth-quadrature error)."""
    phi = sector_azimuths(n_sectors)
    return v_from_horizon(case.horizon(row, col, phi), phi, p, q)


def sampled_svf(case, row, col, n_sectors=DEFAULT_SECTORS):
    phi = sector_azimuths(n_sectors)
    return svf_from_horizon(case.horizon(row, col, phi))


def _rim_distance(R, r, psi):
    """Distance from a point at r from a circle's centre to the circle (radius R),
    along azimuth psi measured from the direction away from the centre."""
    return -r * np.cos(psi) + np.sqrt(R * R - (r * np.sin(psi)) ** 2)


# ---------------------------------------------------------------------------
# planes
# ---------------------------------------------------------------------------
def tilted_plane(slope_deg, aspect_deg, n=41, dx=1.0, dy=None, nrows=None):
    """Open plane of slope ``slope_deg`` whose downslope direction (where the
    normal leans) is ``aspect_deg`` clockwise from north.  Exact on any cell
    sizes (Horn and the bilinear surface are exact on planes)."""
    dy = dx if dy is None else dy
    nrows = n if nrows is None else nrows
    d = math.radians(slope_deg)
    a = math.radians(aspect_deg)
    r, c = np.mgrid[0:nrows, 0:n].astype(np.float64)
    z = 100.0 - (c * dx * math.sin(a) - r * dy * math.cos(a)) * math.tan(d)
    g = GridGeometry.projected(nrows, dx, dy)
    pts = []
    for rr in (2, nrows // 3, nrows // 2, nrows - 3):
        for cc in (2, n // 2, 2 * n // 3, n - 3):
            pts.append((rr, cc, v_plane(d)))
    svf = [(rr, cc, svf_plane(d)) for rr, cc, _ in pts]
    p = math.tan(d) * -math.sin(a)
    q = math.tan(d) * -math.cos(a)

    def horizon(row, col, phi):
        # uphill the plane itself is the horizon; downhill it is below (clamped anyway)
        return np.arctan(p * np.sin(phi) + q * np.cos(phi))

    return Case(z, g, pts, svf, horizon, dict(kind="plane", slope=d, aspect=a, p=p, q=q,
                                              edge_bound=0.0), normal=lambda r, c: (p, q))


def plane_geographic_ns(slope_deg, north_down=True, nrows=121, ncols=61, lat_top=62.0,
                        dlon=1 / 120, dlat=1 / 120):
    """A plane tilted north-south on a geographic grid (degrees): its height
    depends on the row only, so it is a true plane whatever each row's dx."""
    g = GridGeometry.geographic(nrows, lat_top, dlon, dlat)
    d = math.radians(slope_deg)
    sgn = 1.0 if north_down else -1.0
    rows = np.arange(nrows, dtype=np.float64)
    zr = 500.0 + sgn * rows * g.dy * math.tan(d)  # rising southwards if north_down
    z = np.repeat(zr[:, None], ncols, axis=1)
    pts = [(rr, cc, v_plane(d)) for rr in (2, nrows // 2, nrows - 3)
           for cc in (2, ncols // 2, ncols - 3)]
    svf = [(rr, cc, svf_plane(d)) for rr, cc, _ in pts]
    q = -sgn * math.tan(d)

    def horizon(row, col, phi):
        return np.arctan(q * np.cos(phi))

    return Case(z, g, pts, svf, horizon, dict(kind="plane_geo", slope=d, q=q, edge_bound=0.0),
                normal=lambda r, c: (0.0, q))


# ---------------------------------------------------------------------------
# extruded profiles (canyon, ramp, general)
# ---------------------------------------------------------------------------
_AXES = {
    # unit vector (east, north) of the direction of increasing profile index
    "ns": (1.0, 0.0),                                  # profile across columns
    "ew": (0.0, -1.0),                                 # profile down the rows
    "diag": (1.0 / math.sqrt(2.0), 1.0 / math.sqrt(2.0)),       # index u = col - row
    "antidiag": (1.0 / math.sqrt(2.0), -1.0 / math.sqrt(2.0)),  # index u = col + row
}


def _spacing(orientation, cell):
    return cell / math.sqrt(2.0) if orientation in ("diag", "antidiag") else cell


def _length_for(reach, cell, orientation, min_ray_angle, margin_cells=6):
    """Raster length along the axis (cells, odd) such that a ray from the middle
    at ``min_ray_angle`` from the axis travels ``reach`` across the axis (plus a
    margin) before it leaves the raster.  Along a diagonal the half length from
    the centre to a corner is (n // 2) * cell * sqrt(2)."""
    Lh = (reach + margin_cells * cell) / math.tan(min_ray_angle) + margin_cells * cell
    per_cell = cell * math.sqrt(2.0) if orientation in ("diag", "antidiag") else cell
    n = 2 * int(math.ceil(Lh / per_cell)) + 1
    return n, (n // 2) * per_cell


def _edge_bound(reach, H, half):
    """What the raster's end would change in the continuous integral at most:
    directions within alpha = atan(reach/half) of the axis, whose horizons are at
    most H/half, times sin^2."""
    return (2.0 * math.atan(reach / half) / math.pi) * min(1.0, (H / half) ** 2)


def _extrude(f, orientation, length_cells):
    """Raster of profile f (heights at successive cell centres across the axis);
    returns z and cell_of(i, k), the raster cell of profile index i, k cells
    along the axis from the raster's middle."""
    f = np.asarray(f, dtype=np.float64)
    nprof = f.size
    if orientation == "ns":
        z = np.repeat(f[None, :], length_cells, axis=0)
        mid = length_cells // 2

        def cell_of(i, k=0):
            return mid + k, i
    elif orientation == "ew":
        z = np.repeat(f[:, None], length_cells, axis=1)
        mid = length_cells // 2

        def cell_of(i, k=0):
            return i, mid + k
    elif orientation in ("diag", "antidiag"):
        n = length_cells
        ctr = n // 2
        i0 = nprof // 2
        r, c = np.mgrid[0:n, 0:n]
        if orientation == "diag":
            u = (c - r) + i0
        else:
            u = (c - ctr) + (r - ctr) + i0
        # beyond the profile's ends its end values continue (flat)
        z = f[np.clip(u, 0, nprof - 1)]
        sgn = 1 if orientation == "diag" else -1

        def cell_of(i, k=0):
            return ctr + k, ctr + (i - i0) + sgn * k
    else:
        raise ValueError(orientation)
    return np.ascontiguousarray(z), cell_of


def _side_tangents(x, f, x0, f0):
    """Tangents of the terrain horizon from (x0, f0) toward +x and -x: the maximum
    slope over the given profile points (exact for a piecewise-linear profile
    given by its vertices); -inf where there is nothing on that side."""
    plus = x > x0 + 1e-12
    minus = x < x0 - 1e-12
    tp = np.max((f[plus] - f0) / (x[plus] - x0)) if plus.any() else -np.inf
    tm = np.max((f[minus] - f0) / (x0 - x[minus])) if minus.any() else -np.inf
    return float(tp), float(tm)


ALONG = (0, 1, 2, 3, 4)


def _profile_case(f, orientation, cell, indices, min_ray_angle, fine=None, info=None,
                  along=ALONG):
    """Common part of the extruded builders.

    ``f``: heights at the cell centres across the axis; ``fine``: optional
    (x, f) of the continuous profile (for smooth profiles), else the cell-centre
    profile is taken as piecewise linear.  Each profile index gives a test
    point at each along-axis shift in ``along``.
    """
    f = np.asarray(f, dtype=np.float64)
    sp = _spacing(orientation, cell)
    x_cells = np.arange(f.size) * sp
    xs, fs = (x_cells, f) if fine is None else fine
    reach = f.size * sp
    H = float(f.max() - f.min())
    length, half = _length_for(reach, cell, orientation, min_ray_angle,
                               margin_cells=6 + max(along))
    z, cell_of = _extrude(f, orientation, length)
    g = GridGeometry.projected(z.shape[0], cell, cell)
    ex, ey = _AXES[orientation]
    pts, svf, where, index_of = [], [], {}, []
    for i in indices:
        x0, f0 = x_cells[i], f[i]
        tp, tm = _side_tangents(xs, fs, x0, f0)
        slope = (f[i + 1] - f[i - 1]) / (2.0 * sp)  # rise toward +, the facet's (linear here)
        delta = math.atan(-slope)  # the normal leans toward + when the surface falls toward +
        th_p = math.atan(tp) if np.isfinite(tp) else -0.5 * math.pi
        th_m = math.atan(tm) if np.isfinite(tm) else -0.5 * math.pi
        # clamps: the horizontal, and the tangent plane (-delta on the + side, +delta on the -)
        v = v_profile(max(th_p, 0.0, -delta), max(th_m, 0.0, delta), delta)
        s = svf_profile(th_p, th_m)
        for k in along:
            r, c = cell_of(i, k)
            pts.append((r, c, v))
            svf.append((r, c, s))
            where[(r, c)] = (tp, tm, slope)
            index_of.append(i)

    def normal(row, col):
        slope = where[(row, col)][2]
        return slope * ex, slope * ey

    def horizon(row, col, phi):
        tp, tm, _ = where[(row, col)]
        comp = np.sin(phi) * ex + np.cos(phi) * ey  # share of the ray across the axis
        with np.errstate(invalid="ignore"):
            t = np.where(comp > 0, tp * comp, tm * -comp)
        t = np.where(np.abs(comp) < 1e-15, 0.0, t)
        return np.arctan(t)

    meta = dict(orientation=orientation, spacing=sp, profile=f, indices=list(indices),
                index_of_point=index_of, shape=z.shape, edge_bound=_edge_bound(reach, H, half))
    meta.update(info or {})
    return Case(z, g, pts, svf, horizon, meta, normal=normal)


def _linear_points(f, margin=2):
    """Profile indices where the profile is linear over [i - margin, i + margin]."""
    f = np.asarray(f, dtype=np.float64)
    d2 = np.zeros(f.size)
    d2[1:-1] = np.abs(f[2:] - 2 * f[1:-1] + f[:-2])
    scale = max(1.0, float(np.abs(f).max()))
    return [i for i in range(margin, f.size - margin)
            if np.all(d2[i - margin + 1:i + margin] <= 1e-12 * scale)]


def extruded_profile(profile, cell=1.0, orientation="ns", margin=2, min_ray_angle=CENTRE_RAY_ANGLE):
    """A 2-D profile (heights at successive cell centres across the axis, linear
    between them) extruded along the axis (method.html §9.6).  Test points: every
    profile index where the profile is linear over +-margin cells; expected
    values from the 2-D formula with the exact horizons of the piecewise-linear
    profile (the maximum slope to its vertices).  On the diagonals the raster's
    bilinear surface is *not* this extrusion near kinks (a kink along a diagonal
    is rounded within the grid squares it crosses), so use smooth profiles
    there (:func:`smooth_canyon`)."""
    f = np.asarray(profile, dtype=np.float64)
    return _profile_case(f, orientation, cell, _linear_points(f, margin), min_ray_angle,
                         info=dict(kind="profile"))


def canyon(H=10.0, n_floor=9, cell=1.0, orientation="ns", plateau=6, offsets=None,
           min_ray_angle=CENTRE_RAY_ANGLE, margin=2):
    """Infinite symmetric canyon (method.html §9.2): ``n_floor`` floor cells (odd) at 0
    between vertical walls of height H (one-cell ramps on the raster),
    ``plateau`` wall-top cells each side.  Effective width W = (n_floor + 1) *
    spacing (spacing = cell, or cell/sqrt(2) across a diagonal).  Test points on
    the floor ``margin`` or more cells from the last floor cell (default 2, the
    method.html §9 rule), expected V from Oke's form, plus on the wall tops (V = 1)
    2+ cells from the top edge and from the raster edge."""
    assert n_floor % 2 == 1
    m = n_floor // 2
    prof = np.concatenate([np.full(plateau, H), np.zeros(n_floor), np.full(plateau, H)])
    sp = _spacing(orientation, cell)
    W = (n_floor + 1) * sp
    mid = plateau + m
    if offsets is None:
        offsets = range(-(m - margin), m - margin + 1)
    idx = [mid + k for k in offsets] + list(range(2, plateau - 2)) + \
        list(range(prof.size - plateau + 2, prof.size - 2))
    case = _profile_case(prof, orientation, cell, idx, min_ray_angle,
                         info=dict(kind="canyon", H=H, W=W, n_floor=n_floor))
    # the closed forms of method.html §9 (Oke), which must agree with the generic 2-D formula
    pts, svf = [], []
    for (r, c, v2d), (_, _, s2d), i in zip(case.points, case.svf, case.info["index_of_point"]):
        if plateau <= i < plateau + n_floor:
            x = (i - mid) * sp
            v, s = v_canyon(H, W, x), svf_canyon(H, W, x)
            assert abs(v - v2d) < 1e-12 and abs(s - s2d) < 1e-12, (v, v2d, s, s2d)
        else:
            v, s = 1.0, 1.0
        pts.append((r, c, v))
        svf.append((r, c, s))
    case[2][:] = pts
    case.svf = svf
    return case


def ramp(H=20.0, run_cells=20, lower=30, upper=12, cell=1.0, orientation="ns",
         min_ray_angle=CENTRE_RAY_ANGLE):
    """The paper's Figure 1: a lower plateau (0), a ramp rising H over the run
    L = run_cells * cell, an upper plateau (H); extruded.  Points on the ramp,
    on the lower plateau at distance d >= 2 cells from the foot, on the upper
    plateau."""
    assert run_cells >= 5
    L = run_cells * cell
    prof = np.concatenate([np.zeros(lower), np.linspace(0.0, H, run_cells + 1),
                           np.full(upper - 1, H)])
    foot, top = lower, lower + run_cells
    idx = list(range(2, foot - 1)) + list(range(foot + 2, top - 1)) + \
        list(range(top + 2, prof.size - 2))
    case = _profile_case(prof, orientation, cell, idx, min_ray_angle,
                         info=dict(kind="ramp", H=H, L=L))
    pts, svf = [], []
    delta = math.atan2(H, L)
    for (r, c, v2d), (_, _, s2d), i in zip(case.points, case.svf, case.info["index_of_point"]):
        if i < foot:
            d = (foot - i) * cell
            v, s = v_ramp_lower(H, L, d), 1.0 - math.atan(H / (L + d)) / math.pi
        elif i < top:
            v, s = v_ramp_on(H, L), svf_plane(delta)
        else:
            v, s = 1.0, 1.0
        assert abs(v - v2d) < 1e-12 and abs(s - s2d) < 1e-12, (i, v, v2d, s, s2d)
        pts.append((r, c, v))
        svf.append((r, c, s))
    case[2][:] = pts
    case.svf = svf
    return case


def smooth_canyon(H=12.0, floor_half=4.0, wall=16.0, plateau=6, cell=1.0, orientation="ns",
                  min_ray_angle=CENTRE_RAY_ANGLE):
    """A canyon with smooth (raised-cosine) walls: flat floor |x| <= floor_half
    cells, walls rising to H over ``wall`` cells with zero slope at both ends,
    plateaus beyond.  No kinks, so the bilinear raster surface is the extruded
    profile to O(c^2 f'') in every orientation, diagonals included.  Expected
    V from the 2-D formula with the horizons of the continuous profile (its
    tangent points, from a 1e-3-cell evaluation).  Test points on the floor."""
    sp = _spacing(orientation, cell)
    half = int(math.ceil(floor_half + wall)) + plateau
    n = 2 * half + 1
    x = (np.arange(n) - half) * sp

    def fx(xx):
        a = np.clip((np.abs(xx) / sp - floor_half) / wall, 0.0, 1.0)
        return H * 0.5 * (1.0 - np.cos(math.pi * a))

    f = fx(x)
    xf = np.linspace(x[0], x[-1], int((x[-1] - x[0]) / sp * 1000) + 1)
    idx = [half + k for k in range(-int(floor_half) + 2, int(floor_half) - 1)]
    return _profile_case(f, orientation, cell, idx, min_ray_angle, fine=(xf - x[0], fx(xf)),
                         info=dict(kind="smooth_canyon", H=H))


# ---------------------------------------------------------------------------
# pit and bowl
# ---------------------------------------------------------------------------
def cylindrical_pit(R_cells=60.5, D=15.0, cell=1.0, margin=8, r_max_frac=0.5):
    """Cylindrical pit (method.html §9.3): cells whose centre lies within R_cells of
    the axis (a cell centre) are at -D, the rest at 0.  The wall is a one-cell
    ramp from the last floor cell to the first rim cell; as for the canyon
    (membership threshold halfway, rim corner one cell beyond the floor) the
    closed form uses R = (R_cells + 1/2) * cell.  The staircase rim leaves
    about +-0.2 cells of ambiguity in R (the exact bilinear reference sits
    near R_cells + 0.65), so the default pit is shallow (D/R = 1/4, dV/dR =
    0.0018 per cell on the axis) and the points stay within r_max_frac * R of
    the axis, where the near rim is far (near the rim V is ~10x more
    sensitive to R)."""
    n = int(2 * math.ceil(R_cells + margin) + 1)
    ctr = n // 2
    r, c = np.mgrid[0:n, 0:n]
    dist = np.hypot(r - ctr, c - ctr)
    z = np.where(dist < R_cells, -float(D), 0.0)
    g = GridGeometry.projected(n, cell, cell)
    R = (R_cells + 0.5) * cell
    rmax = min(R_cells - 3.0, r_max_frac * R_cells)
    pts, offs = [], []
    for k in sorted({0, 5, 12, 20, int(rmax)}):
        if k > rmax:
            continue
        cand = [(0, k), (k, 0), (-k, 0)]
        kd = int(k / math.sqrt(2.0))
        if math.hypot(kd, kd) <= rmax:
            cand.append((kd, -kd))
        for o in cand:
            if o not in offs:
                offs.append(o)
    svf = []
    for dr, dc in offs:
        rd = math.hypot(dr, dc) * cell
        pts.append((ctr + dr, ctr + dc, v_pit(R, D, rd)))
    info = dict(kind="pit", R=R, D=D, R_cells=R_cells, centre=(ctr, ctr), edge_bound=0.0)

    def horizon(row, col, phi):
        # the rim circle seen from (x, y) = ((col-ctr) c, (ctr-row) c), along azimuth phi
        px, py = (col - ctr) * cell, (ctr - row) * cell
        ux, uy = np.sin(phi), np.cos(phi)
        b = px * ux + py * uy
        dist = -b + np.sqrt(b * b - (px * px + py * py - R * R))
        return np.arctan(D / dist)

    phi = fine_azimuths()
    for rr, cc, _ in pts:
        svf.append((rr, cc, svf_from_horizon(horizon(rr, cc, phi))))
    return Case(z, g, pts, svf, horizon, info, normal=lambda r, c: (0.0, 0.0))


def spherical_bowl(a_cells=100.0, D=25.0, cell=1.0, margin=8):
    """Spherical-cap bowl (method.html §9.4), rim radius a = a_cells * cell, depth D,
    set in a plain at 0; heights at cell centres exact.  Every bowl point,
    tilted or not, has V = a^2/(a^2 + D^2).  Points at several radii up to
    a - 3 cells (the axis, along rows, columns and diagonals).  The rim is a
    convex kink that the raster's bilinear surface rounds off within the
    squares it crosses (it lowers the horizon by ~1/(10 a_cells) rad at D/a =
    1/4), hence the large default bowl."""
    a = a_cells * cell
    Rs = (a * a + D * D) / (2.0 * D)
    n = int(2 * math.ceil(a_cells + margin) + 1)
    ctr = n // 2
    r, c = np.mgrid[0:n, 0:n]
    rho = np.hypot(r - ctr, c - ctr) * cell
    zb = -D + Rs - np.sqrt(np.maximum(Rs * Rs - rho * rho, 0.0))
    z = np.where(rho < a, np.minimum(zb, 0.0), 0.0)
    g = GridGeometry.projected(n, cell, cell)
    v = v_bowl(a, D)
    pts, seen = [], set()
    kmax = a_cells - 3.0
    for k in (0, 15, 40, 70, int(kmax)):
        kd = int(k / math.sqrt(2.0))
        for (dr, dc) in ((0, k), (-k, 0), (k, 0), (0, -k), (kd, kd), (-kd, kd)):
            if math.hypot(dr, dc) > kmax or (dr, dc) in seen:
                continue
            seen.add((dr, dc))
            pts.append((ctr + dr, ctr + dc, v))

    def horizon(row, col, phi):
        px, py = (col - ctr) * cell, (ctr - row) * cell
        ux, uy = np.sin(phi), np.cos(phi)
        b = px * ux + py * uy
        dist = -b + np.sqrt(b * b - (px * px + py * py - a * a))
        return np.arctan(-z[row, col] / dist)

    phi = fine_azimuths()
    svf = [(rr, cc, svf_from_horizon(horizon(rr, cc, phi))) for rr, cc, _ in pts]
    def normal(row, col):
        px, py = (col - ctr) * cell, (ctr - row) * cell
        k = 1.0 / math.sqrt(Rs * Rs - px * px - py * py)  # dz/drho / rho on the sphere
        return px * k, py * k

    return Case(z, g, pts, svf, horizon, dict(kind="bowl", a=a, D=D, sphere_radius=Rs,
                                              centre=(ctr, ctr), edge_bound=0.0), normal=normal)


# ---------------------------------------------------------------------------
# fractal terrain
# ---------------------------------------------------------------------------
def spectral_fractal(n, m, seed=0, relief=1000.0, beta=2.2):
    """Heights only, 0..relief: the rougher spectral fractal of the core tests and
    ``make bench`` (power ~ |k|^-beta over the full spectrum)."""
    rng = np.random.default_rng(seed)
    k = np.fft.fftfreq(n)[:, None] ** 2 + np.fft.fftfreq(m)[None, :] ** 2
    k[0, 0] = 1
    f = rng.normal(size=(n, m)) + 1j * rng.normal(size=(n, m))
    z = np.real(np.fft.ifft2(f / k ** (beta / 2)))
    return (z - z.min()) / (z.max() - z.min()) * relief


def fractal_dem(n=96, m=None, beta=3.2, relief=None, cell=10.0, seed=0):
    """Spectral-synthesis fractal DEM (power spectrum ~ |k|^-beta), deterministic
    for a seed.  Returns (z, geometry).  ``relief`` (metres, peak to trough)
    defaults to 0.4 * the raster's width in metres (steep mountains)."""
    m = n if m is None else m
    rng = np.random.default_rng(seed)
    ky = np.fft.fftfreq(n)[:, None]
    kx = np.fft.rfftfreq(m)[None, :]
    k = np.hypot(kx, ky)
    k[0, 0] = 1.0
    amp = k ** (-beta / 2.0)
    amp[0, 0] = 0.0
    spec = amp * (rng.standard_normal(amp.shape) + 1j * rng.standard_normal(amp.shape))
    z = np.fft.irfft2(spec, s=(n, m))
    z -= z.min()
    z /= z.max()
    if relief is None:
        relief = 0.4 * max(n, m) * cell
    z = np.ascontiguousarray(z * relief + 100.0)
    return z, GridGeometry.projected(n, cell, cell)
