"""Named tolerances of the sweep (method.html sections 4.1 and 5).

Positions along and across a sweep line are in cells (grid steps); round-off
in ``phase + s * column`` is of order 1e-15 there, so a crossing closer than
:data:`ON_GRID_LINE` to a grid line is taken to lie on it.  That keeps axis
and diagonal directions exact and makes every tile of a raster agree on which
side of a grid line a line passes.
"""

# A line this close (in cells) to a grid line, a cell centre or a column edge
# passes through it (method §4.1); also the slack of the window's far end.
ON_GRID_LINE = 1e-9
# Direction cosines this close to 0 (per metre) are 0, and a slope s this
# close to 1 is 1: axis and diagonal directions give exact lines (method §4.1).
AXIS_SNAP = 1e-12
# A sample position before every column: the backward pass's last step answers
# every column still waiting (method §4.6).
BEFORE_EVERY_COLUMN = -1e300
