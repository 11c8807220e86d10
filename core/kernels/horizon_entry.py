"""The Numba entry points of the horizon core (method.html section 4), one
module to load lazily through ``core.numba_runtime.kernels("kernels.horizon_entry")``.

Each concept has its own module under ``core/kernels``: the grid-line
surface along a line (``lines``; how its loops address memory, ``indexing``),
the convex hull (``hull``), the two query strategies of the sweep
(``sweep``), the blend between lines (``blend``),
the near field (``near_field``), the sector radiance (``radiance``; a non-uniform
sky's from its tables, ``sky_tables``), the other per-sector sums: the sky-view
factor alone, the cosine-weighted sky-view factor and openness (``horizon_sums``) and
Horn's gradient (``gradient``).
"""
import numba  # noqa: F401  (first: without Numba this module fails to import, as it must)

from ..numba_runtime import AnyLayout
from .gradient import horn_gradient, steepest_facet  # noqa: F401
from .horizon_sums import cosine_from_tan, openness_from_tan, sine_from_tan  # noqa: F401
from .near_field import near_field  # noqa: F401
from .radiance import radiance_from_tan  # noqa: F401
from .sky_tables import radiance_from_tables  # noqa: F401
from . import sweep as _sweep
from . import far_field as _far_field
from .far_field import block_extremes  # noqa: F401

# one specialisation for every orientation's views (C, transposed, flipped, cropped)
# (its last argument, the strategy, typed as a literal: core.kernels.sweep.strategy picks
# one, and only the strategies called are compiled)
sweep = AnyLayout(_sweep.sweep, literal=(3,))
sweep_strategy = _sweep.strategy
# a level's vertices are written through the oriented view of its window's arrays and read
# back as the tile's blocks of them (views: no copy a direction, method §5.1)
far_vertices = AnyLayout(_far_field.far_vertices)
carry_level = AnyLayout(_far_field.carry_level)
carry_down = AnyLayout(_far_field.carry_down)
