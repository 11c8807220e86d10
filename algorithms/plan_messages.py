"""core/run/planning.py's plan in QGIS's words: the scene's statistics read with the run's
feedback, a raised TILE_SIZE, a plan refused (each through tr(), from the problem's code
and values), and a cancelled run.
"""
from qgis.core import QgsProcessingException

from ..core.run import planning
from ..core.run.planning import MAX_HEIGHT, MAX_TILES
from .i18n import tr, tr_noop
from .qgis_parameters import INPUT, RADIUS, TILE_SIZE, Z_FACTOR, fail


def read_scene_statistics(src, feedback, block=1024):
    """The :class:`core.run.planning.Scene` of the whole raster (lowest, highest, steepest
    facet, has nodata), read once in row blocks (core.run.planning.read_scene: with nodata the
    steepest facet is taken as 90 deg); a cancel is answered between blocks."""
    try:
        scene = planning.read_scene(src.read, (src.rows, src.cols), src.geometry, block,
                                    cancelled=feedback.isCanceled)
    except InterruptedError:
        raise QgsProcessingException(tr("Cancelled.")) from None
    except planning.InputProblem as exc:
        raise planning_problem(exc) from None
    return scene


def tile_raise_message(r):
    """The log line of a raised TILE_SIZE (a core.run.planning.TileRaise)."""
    if r.far:
        return tr("{TILE_SIZE} {tile_size} raised to {smallest} cells: with the far field's "
                  "halo of {halo} cells on each side, {tile_size}-cell tiles would read up to "
                  "{ratio:.0f} times the cells they compute (from this size on at most "
                  "{max_ratio:.2f} times).").format(
                   TILE_SIZE=TILE_SIZE, tile_size=r.asked, smallest=r.size, halo=r.halo,
                   ratio=r.ratio, max_ratio=r.max_ratio)
    return tr("{TILE_SIZE} {tile_size} raised to {smallest} cells: with a halo of {halo} "
              "cells on each side, {tile_size}-cell tiles would read up to "
              "{ratio:.0f} times the cells they "
              "compute (from this size on at most {max_ratio:.2f} "
              "times), and a run is kept to about {MAX_TILES} tiles (each has a fixed "
              "cost per sector or source).").format(
               TILE_SIZE=TILE_SIZE, tile_size=r.asked, smallest=r.size, halo=r.halo,
               ratio=r.ratio, max_ratio=r.max_ratio, MAX_TILES=MAX_TILES)


def whole_search_message(w):
    """The log line of an automatic radius searched to the raster's edges on a run of one
    tile (a core.run.planning.WholeSearch)."""
    return tr("One tile: the whole raster is searched, not only the automatic radius of "
              "{radius:,.0f} m (on a tile without halo the unlimited sweep costs less than a "
              "search of that reach, and it is exact).").format(radius=w.radius)


#: the ``what`` of core.run.planning.plan_run's "tiles_too_big" (the horizon sweep's, the shadow
#: algorithms'), worded through tr() by :func:`planning_problem`
SEARCHES = (tr_noop("search"), tr_noop("shadow search"))


def planning_problem(exc):
    """The QgsProcessingException of a core.run.planning.InputProblem, worded through tr()
    from its code and values (its English text where it has no code)."""
    v = exc.values
    if exc.code == "all_nodata":
        return fail(INPUT, tr("the band holds no valid height (all nodata)"),
                    tr("Choose another band or fix the raster's nodata value."))
    if exc.code == "heights_overflow":
        return fail(Z_FACTOR, tr("heights x {Z_FACTOR} reach {height:.3g} m, beyond "
                    "what the slope arithmetic can square ({MAX_HEIGHT:g} m)").format(
                        Z_FACTOR=Z_FACTOR, height=v["height"], MAX_HEIGHT=MAX_HEIGHT),
                    tr("Give a smaller Z factor, or check the band's scale and nodata value."))
    if exc.code == "tiles_too_big":
        shown = tr("{radius:.0f} m").format(
            radius=v["radius"]) if v["radius"] > 0 else tr("the whole raster")
        return fail(RADIUS, tr("a {what} radius of {shown} needs tiles of {biggest:,} cells "
                    "(~{gigabytes:.0f} GB)").format(
                        what=tr(v["what"]), shown=shown, biggest=v["biggest"],
                        gigabytes=v["gigabytes"]),
                    tr("Give a smaller radius in metres, or a TILE_SIZE above 0.")
                    if v["tile_size"] <= 0 else tr("Give a smaller radius in metres."))
    return QgsProcessingException(str(exc))


def cancelled(*outputs):
    """The exception of a cancelled run; deletes the given (partial) OutputRasters first,
    so that nothing half-written is left at the destination."""
    for o in outputs:
        if o is not None:
            o.discard()
    if any(o is not None for o in outputs):
        return QgsProcessingException(
            tr("Cancelled: the incomplete output was deleted and nothing was loaded."))
    return QgsProcessingException(tr("Cancelled: the output is incomplete and was not loaded."))
