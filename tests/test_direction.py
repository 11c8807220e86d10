"""The direction plan (core.horizon.direction, method.html section 4.1), in plain Python: no Numba here.

Each test states a property of the plan that the sweep relies on: the lines cover the tile and
are the raster's own lines in every tile of it, the column table says where each line crosses
each column (checked against the rule written out per column), the steps are the metres along
and across the lines, and the near-field pattern lies on each cell's own ray.
"""
import math
import pathlib
import subprocess
import sys

import numpy as np
import pytest

import _pkg  # noqa: F401

from skyshade.core.horizon import direction as D
from skyshade.core.geometry import GridGeometry
from skyshade.core.tolerances import ON_GRID_LINE

AZIMUTHS = [0.0, 0.3, math.pi / 4, 1.1, math.pi / 2, 2.0, 3 * math.pi / 4, math.pi, 3.7,
            5 * math.pi / 4, 4.9, 3 * math.pi / 2, 5.6, 7 * math.pi / 4]


def test_no_numba_needed():
    """The plan is made, and testable, where Numba cannot be imported."""
    code = ("import sys; sys.modules['numba'] = None; sys.path.insert(0, sys.argv[1]); import _pkg; "
            "from skyshade.core.horizon.direction import plan_direction; "
            "from skyshade.core.geometry import GridGeometry; "
            "p = plan_direction(0.3, GridGeometry.projected(5, 1.0, 1.0), (5, 7), radius=3.0); "
            "assert p.lines.window == 2 and 'numba' not in str(sys.modules.get('numba'))")
    subprocess.run([sys.executable, "-c", code, str(pathlib.Path(__file__).parent)], check=True)


@pytest.mark.parametrize("phi", AZIMUTHS)
def test_orientation_turns_the_azimuth_into_plus_one_column(phi):
    dx, dy = 3.0, 2.0
    o = D.Orientation(phi, dx, dy)
    # the ray's index steps in the tile's own frame, scaled to one oriented column
    step = np.array([-math.cos(phi) / dy, math.sin(phi) / dx])  # (rows, cols) per metre
    major = abs(step[0]) if o.transpose else abs(step[1])
    dr, dc = o.offsets(np.array([1.0]), np.array([0.0]))  # one oriented row ...
    rr, rc = o.offsets(np.array([0.0]), np.array([1.0]))  # ... and one oriented column
    ray = o.s * np.array([dr[0], dc[0]]) + np.array([rr[0], rc[0]])
    assert np.allclose(ray, step / major, atol=1e-12)
    assert 0.0 <= o.s <= 1.0


@pytest.mark.parametrize("phi", [0.0, math.pi / 2, math.pi, 3 * math.pi / 2])
def test_axis_directions_are_exact(phi):
    assert D.Orientation(phi, 1.0, 1.0).s == 0.0


@pytest.mark.parametrize("phi", [math.pi / 4, 3 * math.pi / 4, 5 * math.pi / 4, 7 * math.pi / 4])
def test_diagonals_are_exact(phi):
    assert D.Orientation(phi, 5.0, 5.0).s == 1.0


def test_orientation_view_matches_offsets():
    a = np.arange(12.0).reshape(3, 4)
    for phi in AZIMUTHS:
        o = D.Orientation(phi, 1.0, 1.0)
        v = o.view(a)
        dr, dc = o.offsets(1, 0)
        # one oriented row down from oriented (0, 0) is the tile cell at the offset
        r0, c0 = np.argwhere(a == v[0, 0])[0]
        assert a[r0 + dr, c0 + dc] == v[1, 0]


def scalar_column(phase, s, c, n_cols):
    """The column table's rule written out for one column (as on main, per column)."""
    u = phase + s * c
    f0 = int(math.floor(u + ON_GRID_LINE))
    w = u - f0
    if w < ON_GRID_LINE:
        w = 0.0
    crosses, crossing = False, 0.0
    if s > 0.0 and c < n_cols - 1 and int(math.floor(u + s - ON_GRID_LINE)) > f0:
        f = (f0 + 1 - u) / s
        if ON_GRID_LINE < f < 1.0 - ON_GRID_LINE:
            crosses, crossing = True, f
    return (f0, w, crossing, crosses, f0 + 1 if w > 0.0 else f0, 1.0 - w if w > 0.0 else 0.0)


@pytest.mark.parametrize("phase,s", [(0.0, 0.0), (0.37, 0.0), (0.0, 1.0), (0.5, 0.5),
                                     (0.123, 0.29), (0.999999, 0.7), (1e-12, 0.25), (0.3, 0.1)])
def test_column_table_is_the_per_column_rule(phase, s):
    n = 41
    t = D.column_table(phase, s, n)
    for c in range(n):
        got = tuple(a[c] for a in t)
        assert got == scalar_column(phase, s, c, n), c


@pytest.mark.parametrize("phase,s", [(0.123, 0.29), (0.5, 0.5), (0.0, 1.0), (0.77, 0.013)])
def test_column_table_says_where_a_line_crosses(phase, s):
    n = 60
    t = D.column_table(phase, s, n)
    u = phase + s * np.arange(n)
    assert np.allclose(t.row + t.frac, u, atol=1e-12)
    assert np.all((t.frac >= 0) & (t.frac < 1))
    # the cell between line k and k + 1 is the next row centre at or below line k
    assert np.allclose(t.cell_row - t.cell_frac, u, atol=1e-12)
    # a row grid line is crossed before the next column exactly where the row below changes
    changes = np.floor(u[1:] - ON_GRID_LINE) > t.row[:-1]
    on_node = np.abs(u[1:] - np.round(u[1:])) < 1e-9
    assert np.array_equal(t.crosses[:-1], changes & ~on_node)
    hit = t.crosses
    assert np.allclose(u[hit] + s * t.crossing[hit], t.row[hit] + 1, atol=1e-12)


@pytest.mark.parametrize("phi", AZIMUTHS)
def test_lines_cover_every_cell(phi):
    shape = (13, 9)
    g = GridGeometry.projected(shape[0], 2.0, 3.0)
    p = D.plan_direction(phi, g, shape)
    N, M = p.orientation.oriented_shape(shape)
    ks = np.arange(p.lines.first, p.lines.first + p.lines.count)
    for c in range(M):
        rows = ks + p.lines.phase + p.lines.slope * c
        # every oriented row 0..N-1 lies between two consecutive lines
        assert rows[0] <= 0 and rows[-1] >= N - 1


@pytest.mark.parametrize("phi", AZIMUTHS)
def test_a_tile_uses_the_rasters_lines(phi):
    """Lines are global: a tile at any origin sees the untiled raster's lines."""
    shape, tile, origin = (40, 50), (11, 17), (7, 23)
    g = GridGeometry.projected(shape[0], 2.0, 3.0)
    whole = D.plan_direction(phi, g, shape)
    part = D.plan_direction(phi, g.rows(origin[0], origin[0] + tile[0]), tile, origin, shape)
    o = whole.orientation
    # where the tile's oriented cell (0, 0) sits in the whole raster's oriented frame
    rows, cols = np.mgrid[0:shape[0], 0:shape[1]]
    sub = (slice(origin[0], origin[0] + tile[0]), slice(origin[1], origin[1] + tile[1]))
    cell = (o.view(rows[sub])[0, 0], o.view(cols[sub])[0, 0])
    R0, C0 = np.argwhere((o.view(rows) == cell[0]) & (o.view(cols) == cell[1]))[0]
    assert part.lines.block_origin == C0
    # line positions of the tile, moved into the whole raster, differ from the raster's by whole rows
    s = whole.lines.slope
    assert s == part.lines.slope
    offset = part.lines.phase + R0 - (whole.lines.phase + s * C0)
    assert abs(offset - round(offset)) < 1e-9


@pytest.mark.parametrize("phi", AZIMUTHS)
def test_steps_are_metres_along_and_across(phi):
    dx, dy = 3.0, 2.0
    shape = (6, 5)
    p = D.plan_direction(phi, GridGeometry.projected(shape[0], dx, dy), shape)
    o = p.orientation
    along = np.outer(p.steps.along_row, p.steps.along_col)
    # one column step of the sweep: one cell along the major axis, s cells across
    major, minor = (dy, dx) if o.transpose else (dx, dy)
    assert np.allclose(along, math.hypot(major, o.s * minor))
    assert np.allclose(np.abs(p.steps.across), minor)
    assert np.allclose(p.ray_step, math.hypot(major, o.s * minor))
    # the sign makes gradient * across the height change of one oriented row
    name, sign = D.gradient_across(o)
    dr, dc = o.offsets(1, 0)
    east, north = dc * dx, -dr * dy
    assert name == ("P" if o.transpose else "Q")
    assert np.all(np.sign(p.steps.across) == sign)
    assert sign * minor == pytest.approx(east if name == "P" else north)


def test_geographic_steps_follow_the_rows():
    g = GridGeometry.geographic(8, 60.0, 0.01, 0.01)
    p = D.plan_direction(math.pi / 2 + 0.2, g, (8, 6))  # east: rows stay rows
    assert not p.orientation.transpose
    assert np.allclose(p.ray_step, np.hypot(g.dx_rows, p.orientation.s * g.dy))
    flipped = p.ray_step[::-1] if p.orientation.flip_r else p.ray_step
    assert np.array_equal(p.steps.along_row, flipped)
    q = D.plan_direction(0.1, g, (8, 6))  # north: rows become columns
    assert q.orientation.transpose
    assert np.allclose(np.abs(q.steps.across), g.dx_rows[::-1] if q.orientation.flip_c else g.dx_rows)


def test_window_columns():
    assert D.window_columns(0.0, 10.0) == 0
    assert D.window_columns(1.0, 10.0) == 1          # at least one column
    assert D.window_columns(30.0, 10.0) == 3
    assert D.window_columns(29.999999999999996, 10.0) == 3  # round-off below 3 still gives 3
    assert D.window_columns(39.9, 10.0) == 3


def test_near_field_count_follows_the_window():
    g = GridGeometry.projected(20, 10.0, 10.0)
    assert D.plan_direction(0.3, g, (20, 20)).lines.near == D.NEAR_COLUMNS
    assert D.plan_direction(0.3, g, (20, 20), radius=35.0).lines.near == 3
    # up to DIRECT_MARCH_COLUMNS the near field is the whole search (the direct march, §4.9)
    lines = D.plan_direction(0.3, g, (20, 20), radius=1000.0).lines
    assert lines.near == lines.window == 95
    far = math.hypot(10.0, 10.0 * math.tan(0.3)) * (D.DIRECT_MARCH_COLUMNS + 1.5)
    assert D.plan_direction(0.3, g, (20, 20), radius=far).lines.near == D.NEAR_COLUMNS


def test_the_log_names_the_search_method():
    g = GridGeometry.projected(20, 10.0, 10.0)
    n = D.DIRECT_MARCH_COLUMNS
    assert D.search_method(0.0, g) == "line sweep"
    assert D.search_method(10.0 * n, g) == "direct march of each cell's ray"
    assert D.search_method(10.0 * (n + 1), g).startswith("direct march where")
    assert D.search_method(10.0 * 1.5 * n, g) == "line sweep"


@pytest.mark.parametrize("s", [0.0, 0.25, 0.3, 0.5, 0.77, 1.0])
def test_near_pattern_lies_on_the_ray(s):
    nr0, nc0, nr1, nc1, w, dist2, inv = D.near_pattern(s, 8)
    dist = 1.0 / inv
    assert np.allclose(dist * dist, dist2)
    assert np.all(np.diff(dist) > 0)                 # in order of distance
    row = nr0 + w * (nr1 - nr0)
    col = nc0 + w * (nc1 - nc0)
    assert np.allclose(row, s * dist, atol=1e-12)    # on the ray row = s * column
    assert np.allclose(col, dist, atol=1e-12)
    # each sample is on a grid line: a column (nc0 == nc1) or a row (nr0 == nr1)
    assert np.all((nc0 == nc1) | (nr0 == nr1))
    assert np.count_nonzero(nc0 == nc1) == 8         # every column is crossed once


def test_plan_turns_the_near_pattern_into_the_tile_frame():
    g = GridGeometry.projected(10, 1.0, 1.0)
    for phi in AZIMUTHS:
        p = D.plan_direction(phi, g, (10, 10))
        o = p.orientation
        nr0, nc0, nr1, nc1, *_ = D.near_pattern(o.s, p.lines.near)
        assert np.array_equal(np.array(o.offsets(nr0, nc0)), np.array([p.near.row_a, p.near.col_a]))
        assert np.array_equal(np.array(o.offsets(nr1, nc1)), np.array([p.near.row_b, p.near.col_b]))


def test_sector_and_sub_ray_azimuths():
    phis = D.sector_azimuths(8)
    assert np.allclose(np.diff(phis), math.pi / 4) and phis[0] == pytest.approx(math.pi / 8)
    rays = D.sub_ray_azimuths(phis[0], 8)
    assert len(rays) == D.SUB_RAYS
    assert rays.mean() == pytest.approx(phis[0])
    assert rays.min() > 0 and rays.max() < math.pi / 4
