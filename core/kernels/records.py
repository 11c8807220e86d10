"""Working records of the sweep kernels (method.html section 4), made inside the kernels.

The per-direction inputs are in ``core.horizon.direction`` (``Direction`` and its parts).
"""
from collections import namedtuple

# One line k and what it hands on (method §4.5): ``up``, the tangents of the
# cells above it (for the next line), ``prev_up`` those of the previous line,
# and the tangents raster into which the cells between the two go when
# ``serves`` (the first line of a run only feeds the next).
LinePair = namedtuple("LinePair", ["k", "serves", "up", "prev_up", "tangents"])

# A line's stored samples (position in columns, distance in metres, height
# reduced by the curvature drop) and, per column, the query distance and the
# query heights of the cells above and below it (windowed sweep, method §4.6).
LineSamples = namedtuple("LineSamples", ["pos", "t", "u", "query_t", "query_up", "query_down"])

# One line's columns, gathered before its hull pass (method §4.7), per column: the distance
# along the line (0 at its far end, negative toward its first column), the samples
# (``lines.samples_at``: the row crossing's position in columns, distance and height, the column
# crossing's height; NaN where none or unknown; the row crossing's position and distance only
# where its height is known) and the query heights of the cells above and below the line
# (``lines.queries_at``).
LineColumns = namedtuple("LineColumns", ["t", "p_row", "t_row", "u_row", "u_col", "up", "down"])

# Far-field tangents of the cells above and below a line, per column.
Tangents = namedtuple("Tangents", ["up", "down"])

# What the windowed sweep's backward pass found per column, until the block ahead has been
# added: the tangents of the cells above and below the line over the column's own block.
Answers = namedtuple("Answers", ["h_up", "h_down"])

# The far field (method §5.1), per coarse cell of a level: the hull vertex that
# sets the horizon from its query height, its distance ahead of the block
# centre along the ray (metres) and its height; a cell with no vertex (nothing
# in the level's reach, or no query) has NO_VERTEX_DIST and height -inf, whose
# tangent is -inf from every query.
FarVertices = namedtuple("FarVertices", ["dist", "z"])
NO_VERTEX_DIST = 1e300
# One line's queries in a level's sweep, per column: the cell it serves (row),
# that cell's distance along the line, its query height (NaN: none) and the
# vertex found (distance ahead of the cell, NaN: none; height reduced by the
# curvature drop along the line).
LineQueries = namedtuple("LineQueries", ["row", "t", "h", "dist", "z"])
