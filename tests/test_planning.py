"""core/run/planning.py, the one set of planning rules of the QGIS algorithms and the API: the far
field's tiles by FAR_TILE_BYTES, and the QGIS glue's tr() wording of its problems and notes
(algorithms/plan_messages.py) equal to the English the API gives, so that the two never drift."""
import math

import numpy as np
import pytest

from skyshade.core.horizon import direction
from skyshade.core.run import planning
from skyshade.core.horizon.far_field import FarFieldPlan
from skyshade.core.geometry import GridGeometry

G = GridGeometry.projected(3000, 1.0, -1.0)
FAR = FarFieldPlan(near_radius=100.0, levels=((4, 80.0, 4000.0),), bound=0.001, k=16)


def test_far_tiles_are_sized_by_far_tile_bytes(monkeypatch):
    p = planning.plan_run((3000, 3000), G, 0.0, 100, 120, far=FAR)
    assert p.halo == (102, 102) and p.radius == 100.0 and p.far is FAR
    # 4 halos (408), evened out: 7 tiles of 429 across 3,000 cells, not 8 with a last of 144
    assert p.raised == planning.TileRaise(100, 429, 102, True)
    sides = {n for t in p.tiles for n in (t.wr1 - t.wr0, t.wc1 - t.wc0)}
    assert len(p.tiles) == 49 and sides == {426, 429}
    assert p.notes[0] == FAR.describe() and "far field's halo" in p.notes[1]
    t = planning.plan_run((3000, 3000), G, 0.0, 0, 120, far=FAR).tiles[0]   # 0 = DEFAULT_TILE
    assert (t.wr1 - t.wr0, t.wc1 - t.wc0) == (planning.DEFAULT_TILE, planning.DEFAULT_TILE)
    # a tile reads at most FAR_TILE_BYTES: 300-cell cores with this budget
    monkeypatch.setattr(planning, "FAR_TILE_BYTES", 120 * (300 + 2 * 102) ** 2)
    assert planning.plan_run((3000, 3000), G, 0.0, 100, 120, far=FAR).raised.size == 300


def test_even_split_takes_the_fewest_equal_tiles_that_fit():
    assert planning.even_split(10000, 1888, 2222) == 2000      # 5 a side, not 6 (last 560)
    assert planning.even_split(10000, 2000, 2000) == 2000      # already even
    assert planning.even_split(1000, 300, 400) == 334          # 3 of 334, not 4 (last 100)
    assert planning.even_split(1000, 300, 320) == 300          # 334 would not fit: kept
    assert planning.even_split(200, 300, 400) == 200           # one tile: the whole length


def test_exact_sweep_tiles_keep_max_tiles():
    p = planning.plan_run((3000, 3000), G, 30.0, 20, 120)
    assert p.raised.size == max(4 * 32, math.ceil(math.sqrt(3000 * 3000 / planning.MAX_TILES)))
    assert not p.raised.far and len(p.tiles) <= planning.MAX_TILES


def _problems(monkeypatch):
    g = GridGeometry.projected(50, 1.0, -1.0)
    out = []
    for z in (np.full((50, 50), np.nan), np.full((50, 50), 2e12)):
        with pytest.raises(planning.InputProblem) as e:
            planning.read_scene(lambda r0, r1, c0, c1: z[r0:r1, c0:c1], (50, 50), g)
        out.append(e.value)
    monkeypatch.setattr(planning, "MEMORY_LIMIT", 1000.0)
    for radius, tile in ((0.0, 0), (10.0, 20)):
        with pytest.raises(planning.InputProblem) as e:
            planning.plan_run((50, 50), g, radius, tile, 120, what="shadow search")
        out.append(e.value)
    return out


def test_qgis_words_the_problems_as_the_api(qgis_app, monkeypatch):
    from skyshade.algorithms import plan_messages
    problems = _problems(monkeypatch)
    assert [p.code for p in problems] == ["all_nodata", "heights_overflow", "tiles_too_big",
                                          "tiles_too_big"]
    for p in problems:
        assert str(plan_messages.planning_problem(p)) == str(p)


def test_qgis_words_a_raised_tile_as_the_api(qgis_app):
    from skyshade.algorithms import plan_messages
    for far in (True, False):
        r = planning.TileRaise(20, 128, 32, far)
        assert plan_messages.tile_raise_message(r) == r.describe()


def test_an_automatic_radius_on_one_tile_is_searched_whole():
    g = GridGeometry.projected(1000, 30.0, -30.0)        # diagonal column step 42.4 m
    wide = (direction.WHOLE_SEARCH_COLUMNS + 1) * math.hypot(30.0, 30.0)
    p = planning.plan_run((1000, 1000), g, wide, 1024, 120, automatic=True)
    assert (p.radius, p.halo, len(p.tiles)) == (0.0, (0, 0), 1)
    assert p.whole == planning.WholeSearch(wide) and p.notes == (p.whole.describe(),)
    assert f"{wide:,.0f} m" in p.notes[0]
    # RADIUS as given is a cut, kept
    given = planning.plan_run((1000, 1000), g, wide, 1024, 120)
    assert given.whole is None and (given.radius, given.halo) == (wide, (230, 230))  # 228 + 2
    # a radius the direct march serves on the diagonals costs less than the whole search
    short = direction.WHOLE_SEARCH_COLUMNS * math.hypot(30.0, 30.0)
    assert planning.plan_run((1000, 1000), g, short, 1024, 120, automatic=True).radius == short
    # several tiles keep their halos: the windowed sweep is what makes them agree
    tiled = planning.plan_run((2000, 2000), GridGeometry.projected(2000, 30.0, -30.0), wide,
                              256, 120, automatic=True)
    assert len(tiled.tiles) > 1 and tiled.radius == wide and tiled.whole is None


def test_the_horizon_and_shadow_plans_search_whole_only_where_radius_is_automatic():
    g = GridGeometry.projected(600, 30.0, -30.0)
    scene = planning.Scene(0.0, 60.0, math.radians(60.0), False)   # automatic radius 16.5 km
    auto = planning.plan_horizon_run((600, 600), g, scene, 0.0, 1024, 0.002, 120)
    assert auto.radius == 0.0 and auto.whole is not None
    given = planning.plan_horizon_run((600, 600), g, scene, 9000.0, 1024, 0.002, 120)
    assert given.radius == 9000.0 and given.whole is None
    shadow = planning.plan_shadow_run((600, 600), g, scene, 9000.0, 1024, 120, True,
                                      automatic=True)
    assert shadow.radius == 0.0 and shadow.whole == planning.WholeSearch(9000.0)


def test_qgis_words_a_whole_search_as_the_api(qgis_app):
    from skyshade.algorithms import plan_messages
    w = planning.WholeSearch(23456.7)
    assert plan_messages.whole_search_message(w) == w.describe()


def test_a_tile_size_that_covers_the_raster_is_not_raised():
    g = GridGeometry.projected(300, 10.0, -10.0)
    p = planning.plan_run((300, 300), g, 2800.0, 1024, 120)          # halo 282: 4 halos 1,128
    assert p.raised is None and len(p.tiles) == 1 and p.halo == (282, 282)
    # a smaller one is raised, here to the whole raster
    assert planning.plan_run((300, 300), g, 2800.0, 100, 120).raised.size == 300


def test_the_horizon_memory_guard_counts_openness_and_each_further_sky_band():
    """A coloured sky sums V in three float64 bands (HorizonSweep's accumulators), an openness
    output two sums more, a sky-view factor one (a run without it holds none): the bytes per
    cell the tile rule and the refusal use."""
    from skyshade.core.run import jobs
    base = jobs.horizon_bytes_per_cell(jobs.horizon_settings())
    coloured = jobs.horizon_settings(sky="overcast;spot:315,45,50,1,rgb=1/0.9/0.7")
    assert coloured["sky"].bands == 3
    assert jobs.horizon_bytes_per_cell(coloured) == base + 2 * jobs.SKY_BAND_BYTES_PER_CELL
    opened = jobs.horizon_settings(negative_openness=True, v=False)
    assert jobs.horizon_bytes_per_cell(opened) == base + jobs.OPENNESS_BYTES_PER_CELL
    with_svf = jobs.horizon_settings(sky_view=True)
    assert jobs.horizon_bytes_per_cell(with_svf) == base + jobs.SKY_VIEW_BYTES_PER_CELL
    assert base == jobs.BYTES_PER_CELL["horizon"]
