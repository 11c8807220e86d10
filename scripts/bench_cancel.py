"""`make bench`, issue 13: how soon skyshade:horizon answers a cancel on a large raster.

Runs the algorithm through ``processing.run`` (as the toolbox dialog does) on a DEM at its
defaults and cancels its feedback from another thread at given moments (reading the scene
statistics, the pyramid, the tiles); prints, per moment, the seconds from the cancel to the
algorithm's return and whether anything was left beside the DEM.

    python scripts/bench_cancel.py DEM [--at 5,30,90] [--warm SMALL_DEM]

--warm: runs on SMALL_DEM first, not cancelled, one exact and one with the far field, so that
the kernels are compiled, or loaded from Numba's cache, before the first cancel (this process
imports them by the checkout's path, not by the plugin link qgis_process uses, so it has a
cache of its own to fill after a kernel changes).
"""
import argparse
import os
import sys
import tempfile
import threading
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)


def cancel_lag(dem, at, out_dir):
    """(seconds from the cancel to the return, the last progress message, files left)."""
    import processing
    from qgis.core import QgsProcessingException, QgsProcessingFeedback

    last = [""]

    class Recorder(QgsProcessingFeedback):
        """Keeps the last message: what the run was doing when it was cancelled."""

        def pushInfo(self, text):  # noqa: N802
            last[0] = text

        def setProgressText(self, text):  # noqa: N802
            last[0] = text

    feedback = Recorder()
    cancelled_at = [None]

    def cancel():
        cancelled_at[0] = time.perf_counter()
        feedback.cancel()

    timer = threading.Timer(at, cancel)
    out = os.path.join(out_dir, f"v_{at:g}.tif")
    timer.start()
    try:
        processing.run("skyshade:horizon", {"INPUT": dem, "BAND": 1, "OUTPUT": out},
                       feedback=feedback)
        finished = time.perf_counter()
    except QgsProcessingException:
        finished = time.perf_counter()
    timer.cancel()
    if cancelled_at[0] is None:
        return None, last[0], os.listdir(out_dir)
    return finished - cancelled_at[0], last[0], os.listdir(out_dir)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dem")
    ap.add_argument("--at", default="5,30,90", help="seconds after the start to cancel")
    ap.add_argument("--warm", help="a small DEM run once before the cancels (not timed)")
    a = ap.parse_args(argv)
    os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
    from qgis.core import QgsApplication

    app = QgsApplication([], False)
    app.initQgis()
    import make_model
    plugin = make_model.register_providers()  # noqa: F841  (keeps the provider alive)
    if a.warm:
        import processing
        from skyshade.core.horizon import far_field  # the checkout (make_model's _pkg)
        # twice: the exact sweep, then the far field (a small DEM keeps the exact sweep unless
        # the far field's threshold is lowered), so that a large DEM's cancel compiles nothing
        kept = far_field.MIN_CELLS
        try:
            for min_cells in (kept, 0):
                far_field.MIN_CELLS = min_cells
                with tempfile.TemporaryDirectory() as d:
                    processing.run("skyshade:horizon", {"INPUT": a.warm, "BAND": 1,
                                                        "OUTPUT": os.path.join(d, "warm.tif")})
        finally:
            far_field.MIN_CELLS = kept
    rows = []
    for at in [float(s) for s in a.at.split(",") if s]:
        with tempfile.TemporaryDirectory() as d:
            lag, doing, left = cancel_lag(a.dem, at, d)
        rows.append((at, lag, doing, left))
        shown = "finished before the cancel" if lag is None else f"answered in {lag:.2f} s"
        print(f"cancel at {at:g} s ({doing[:70]}): {shown}; left behind: {left or 'nothing'}",
              flush=True)
    return rows


if __name__ == "__main__":
    main()
