"""Grid geometry: metric cell sizes, search radius and earth curvature (method.html sections 1 and 5)."""
import math
from dataclasses import dataclass

import numpy as np

# Mean earth radius (IUGG), metres.
EARTH_RADIUS = 6371008.8
# Half a grey level of an 8-bit rendering (method §5).
DEFAULT_TOLERANCE = 0.002


@dataclass(frozen=True)
class GridGeometry:
    """Metric spacing of a north-up raster.

    ``dx_rows[r]`` is the east-west cell size of global row r in metres (it
    varies with latitude on geographic rasters), ``dy`` the north-south size.
    ``dx_ref`` is the east-west size that fixes the sweep lines' slope in
    index space: the size at the raster's central row, so that every tile of
    one raster uses the same lines and tiled results equal untiled ones.
    """

    dx_rows: np.ndarray
    dy: float
    dx_ref: float

    @property
    def nrows(self):
        return len(self.dx_rows)

    @classmethod
    def projected(cls, nrows, dx, dy):
        dx = abs(float(dx))
        return cls(np.full(nrows, dx), abs(float(dy)), dx)

    @classmethod
    def geographic(cls, nrows, lat_top, dlon, dlat, radius=EARTH_RADIUS):
        """Degrees: ``dx = R cos(lat) dlon`` per row centre, ``dy = R dlat``."""
        lat = lat_top - (np.arange(nrows) + 0.5) * abs(dlat)
        dx_rows = radius * np.cos(np.radians(lat)) * math.radians(abs(dlon))
        dy = radius * math.radians(abs(dlat))
        return cls(dx_rows, dy, float(dx_rows[nrows // 2]))

    def rows(self, r0, r1):
        return GridGeometry(self.dx_rows[r0:r1], self.dy, self.dx_ref)

    @property
    def min_cell(self):
        return float(min(self.dx_rows.min(), self.dy))


def horizon_tolerance_angle(tolerance, max_slope):
    """Horizon inclination below which a raised horizon changes V by < tolerance.

    method §5: sin^2(theta) on flats, about 2 sin(delta) theta / pi on a slope
    delta facing the horizon; the stricter of the two.
    """
    theta_flat = math.asin(math.sqrt(tolerance))
    sin_d = math.sin(max_slope)
    theta_slope = math.pi * tolerance / (2.0 * sin_d) if sin_d > 0 else math.inf
    return min(theta_flat, theta_slope)


def automatic_radius(relief, max_slope, tolerance=DEFAULT_TOLERANCE):
    """Search radius beyond which terrain cannot change V by more than ``tolerance``.

    ``relief`` is the largest height excess over any receiving cell (metres,
    already scaled by Z_FACTOR), ``max_slope`` the steepest facet (radians).
    R = dz_max / tan(theta_t) (method §5).
    """
    if not relief > 0:
        return 0.0
    return relief / math.tan(horizon_tolerance_angle(tolerance, max_slope))


def curvature_matters(radius, vertical_precision=0.1):
    """Earth curvature drops terrain by d^2 / 2R; model it once that exceeds the precision."""
    return radius * radius / (2.0 * EARTH_RADIUS) > vertical_precision
