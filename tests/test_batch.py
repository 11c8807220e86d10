"""Several SkyShade algorithms at once in one QGIS process (batch mode, parallel runs, models),
and Numba's thread count.

* Numba's default threading layers abort the whole process ("Terminating: Nested parallel
  kernel launch detected" for workqueue) when two threads enter parallel kernels at once, so
  every kernel call in the plugin holds ``core.numba_runtime.KERNEL_LOCK``: checked statically over
  the code, and for real by running two algorithms at once on two DEMs through QGIS's own
  machinery (``QgsProcessingAlgRunnerTask`` on the task manager, which the toolbox dialog uses
  for every run) in a child process forced onto the workqueue layer, the one that aborts (so a
  crash fails this test instead of killing pytest).
* Numba's thread count follows the processing context's maximum threads (QGIS 3.28+'s
  *Settings > Options > Processing > Max threads*) where the QGIS version offers it.

This file is also the child process: ``python tests/test_batch.py --worker OUT_DIR``.
"""
import ast
import json
import os
import pathlib
import subprocess
import sys
import time

import pytest

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parent


# --------------------------------------------------------------------------------------------
# Static: every kernel call holds the lock
# --------------------------------------------------------------------------------------------
KERNEL_FACTORIES = {"kernels", "require_kernels"}


def _is_kernel_factory(call):
    f = call.func
    name = f.id if isinstance(f, ast.Name) else f.attr if isinstance(f, ast.Attribute) else None
    return name in KERNEL_FACTORIES


def _target_key(node):
    """'K' for a Name, 'self.K' for an attribute of self."""
    if isinstance(node, ast.Name):
        return node.id
    if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name):
        return f"{node.value.id}.{node.attr}"
    return None


def _holds_lock(with_node):
    for item in with_node.items:
        e = item.context_expr
        name = e.id if isinstance(e, ast.Name) else e.attr if isinstance(e, ast.Attribute) else ""
        if name == "KERNEL_LOCK":
            return True
    return False


def unlocked_kernel_calls(path):
    """[(line, call)] of calls on a kernel module (``K = kernels(...)``) outside the lock."""
    tree = ast.parse(pathlib.Path(path).read_text(encoding="utf-8"))
    modules = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Assign) and isinstance(node.value, ast.Call) \
                and _is_kernel_factory(node.value):
            modules.update(k for k in map(_target_key, node.targets) if k)
    found = []

    def visit(node, locked):
        if isinstance(node, ast.With) and _holds_lock(node):
            locked = True
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute):
            owner = _target_key(node.func.value)
            if owner in modules and not locked:
                found.append((node.lineno, f"{owner}.{node.func.attr}(...)"))
        for child in ast.iter_child_nodes(node):
            visit(child, locked)

    visit(tree, False)
    return found, modules


def test_every_kernel_call_holds_the_lock():
    files = sorted((ROOT / "core").rglob("*.py")) + sorted((ROOT / "algorithms").glob("*.py"))
    problems, seen = [], set()
    for path in files:
        calls, modules = unlocked_kernel_calls(path)
        seen |= modules
        problems += [f"{path.relative_to(ROOT)}:{line}: {call}" for line, call in calls]
    assert seen, "no kernel module found: has the kernels() factory been renamed?"
    assert not problems, "kernel calls outside `with KERNEL_LOCK:`\n" + "\n".join(problems)


def test_the_lock_is_one_reentrant_process_wide_lock():
    from skyshade.core.horizon import horizons
    from skyshade.core import numba_runtime

    assert horizons.KERNEL_LOCK is numba_runtime.KERNEL_LOCK
    with numba_runtime.KERNEL_LOCK:
        with numba_runtime.KERNEL_LOCK:  # re-entrant: a kernel helper may call another
            pass


# --------------------------------------------------------------------------------------------
# Threads follow the processing setting
# --------------------------------------------------------------------------------------------
class _Context:
    """Stands in for QgsProcessingContext; ``maximumThreads`` only where given."""

    def __init__(self, threads=None):
        if threads is not None:
            self.maximumThreads = lambda: threads


@pytest.fixture
def numba_threads():
    numba = pytest.importorskip("numba")
    before = numba.get_num_threads()
    yield numba
    numba.set_num_threads(before)


def test_threads_follow_the_context(numba_threads):
    from qgis.core import QgsProcessingFeedback

    from skyshade.algorithms import kernels

    numba = numba_threads
    kernels.configure_threads(_Context(1), QgsProcessingFeedback())
    assert numba.get_num_threads() == 1
    kernels.configure_threads(_Context(10 ** 6), QgsProcessingFeedback())  # clamped
    assert numba.get_num_threads() == numba.config.NUMBA_NUM_THREADS
    numba.set_num_threads(1)
    kernels.configure_threads(_Context(), QgsProcessingFeedback())  # 3.22: no such setting
    assert numba.get_num_threads() == 1, "no setting must leave Numba's count alone"
    kernels.configure_threads(_Context(0), QgsProcessingFeedback())  # 0 / -1: "automatic"
    kernels.configure_threads(_Context(-1), QgsProcessingFeedback())
    assert numba.get_num_threads() == 1


def test_threads_follow_the_real_processing_context(numba_threads):
    from qgis.core import QgsProcessingContext, QgsProcessingFeedback

    from skyshade.algorithms import kernels

    context = QgsProcessingContext()
    if not hasattr(context, "setMaximumThreads"):
        pytest.skip("QGIS < 3.28 has no maximum-threads processing setting; "
                    "Numba keeps its own default")
    context.setMaximumThreads(1)
    kernels.configure_threads(context, QgsProcessingFeedback())
    assert numba_threads.get_num_threads() == 1


def test_every_algorithm_configures_threads_before_its_kernels():
    # the shared SkyShadeAlgorithm.processAlgorithm does it for every algorithm
    base = (ROOT / "algorithms" / "base.py").read_text(encoding="utf-8")
    body = base[base.index("    def processAlgorithm("):]
    assert body.index("configure_threads(context") < body.index("DemSource(")
    assert body.index("configure_threads(context") < body.index("self.process_dem(")
    tiled = (ROOT / "algorithms" / "tiled.py").read_text(encoding="utf-8")
    assert "def process_dem(" in tiled and "def processAlgorithm(" not in tiled
    for name in ("horizon", "multihillshade", "pointshade", "settingsreport"):
        text = (ROOT / "algorithms" / f"{name}.py").read_text(encoding="utf-8")
        assert "def processAlgorithm(" not in text, f"{name} bypasses the shared set-up"
        # the raster algorithms run through the shared tile loop of algorithms/tiled.py
        assert ("def process_dem(" in text) != ("(TiledRasterAlgorithm):" in text), name


# --------------------------------------------------------------------------------------------
# Two algorithms at once, for real
# --------------------------------------------------------------------------------------------
# two DEMs, two algorithms, each a few seconds (long enough to overlap)
DEMS = {
    "horizon": (ROOT / "data" / "delft_ahn3_dsm_1m.tif", {"SECTORS": 128}),
    "multihillshade": (ROOT / "data" / "luxembourg_30arcsec_wgs84_nodata.tif",
                       {"SAMPLES": 121}),
}


def worker(out_dir):
    """Child process: run DEMS' algorithms at once as QgsProcessingAlgRunnerTasks."""
    os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
    sys.path.insert(0, str(HERE))
    import _pkg  # noqa: F401

    from qgis.core import (
        QgsApplication,
        QgsProcessingAlgRunnerTask,
        QgsProcessingContext,
        QgsProcessingFeedback,
        QgsProject,
    )

    app = QgsApplication([], False)
    app.initQgis()
    import threading

    import skyshade

    plugin = skyshade.classFactory(None)
    plugin.initProcessing()
    registry = QgsApplication.processingRegistry()
    manager = QgsApplication.taskManager()

    class Feedback(QgsProcessingFeedback):
        """Records when and on which thread each message is pushed (pushInfo is virtual, so
        this runs in the algorithm's own worker thread, unlike a queued signal)."""

        def __init__(self):
            super().__init__()
            self.ticks = []

        def pushInfo(self, info):  # noqa: N802
            self.ticks.append((time.monotonic(), threading.get_ident()))
            super().pushInfo(info)

    report = {"runs": {}}
    keep = []
    finished = {}
    for name, (dem, extra) in DEMS.items():
        alg = registry.createAlgorithmById(f"skyshade:{name}")
        context = QgsProcessingContext()
        context.setProject(QgsProject.instance())
        feedback = Feedback()
        out = os.path.join(out_dir, f"{name}.tif")
        params = {"INPUT": str(dem), "BAND": 1, "OUTPUT": out, **extra}
        task = QgsProcessingAlgRunnerTask(alg, params, context, feedback)

        def done(ok, results, name=name, feedback=feedback):
            finished[name] = (ok, {k: str(v) for k, v in results.items()}, feedback.ticks)

        task.executed.connect(done)
        keep.append((alg, context, feedback, task, done))
        manager.addTask(task)

    deadline = time.monotonic() + 600
    while len(finished) < len(DEMS) and time.monotonic() < deadline:
        app.processEvents()
        time.sleep(0.02)
    import numba

    for name, (ok, results, ticks) in finished.items():
        report["runs"][name] = {
            "ok": ok, "results": results,
            "start": ticks[0][0] if ticks else None, "end": ticks[-1][0] if ticks else None,
            "threads": sorted({t for _, t in ticks}),
        }
    report["main_thread"] = threading.get_ident()
    report["threading_layer"] = numba.threading_layer()
    with open(os.path.join(out_dir, "report.json"), "w", encoding="utf-8") as f:
        json.dump(report, f)
    plugin.unload()
    return 0


@pytest.mark.slow
def test_two_algorithms_at_once_on_two_dems(tmp_path, skyshade_provider):
    env = dict(os.environ)
    env["QT_QPA_PLATFORM"] = "offscreen"
    env["NUMBA_THREADING_LAYER"] = "workqueue"  # aborts on concurrent kernel launches
    env["NUMBA_NUM_THREADS"] = env.get("NUMBA_NUM_THREADS", "2")
    env.setdefault("NUMBA_CACHE_DIR", str(ROOT / "build" / "numba-cache"))
    proc = subprocess.run([sys.executable, str(pathlib.Path(__file__)), "--worker",
                           str(tmp_path)], env=env, capture_output=True, text=True,
                          timeout=900, stdin=subprocess.DEVNULL)
    log = (proc.stdout + proc.stderr)[-3000:]
    assert proc.returncode == 0, f"the QGIS process died (exit {proc.returncode}):\n{log}"
    report = json.loads((tmp_path / "report.json").read_text())
    assert report["threading_layer"] == "workqueue", report
    runs = report["runs"]
    assert set(runs) == set(DEMS), f"not every run finished:\n{report}\n{log}"
    for name, run in runs.items():
        assert run["ok"], f"{name} failed:\n{log}"
        assert pathlib.Path(run["results"]["OUTPUT"]).exists()
    # they really ran at once, on two worker threads
    a, b = runs["horizon"], runs["multihillshade"]
    assert a["start"] < b["end"] and b["start"] < a["end"], f"the runs did not overlap: {runs}"
    assert set(a["threads"]).isdisjoint(b["threads"])
    assert report["main_thread"] not in set(a["threads"]) | set(b["threads"])
    # and each matches a run on its own (the lock serialises kernels, nothing is shared)
    import numpy as np
    import processing
    from osgeo import gdal

    for name, (dem, extra) in DEMS.items():
        alone = processing.run(f"skyshade:{name}", {"INPUT": str(dem), "BAND": 1,
                                                    "OUTPUT": str(tmp_path / f"{name}_1.tif"),
                                                    **extra})["OUTPUT"]
        x = gdal.Open(str(tmp_path / f"{name}.tif")).ReadAsArray()
        y = gdal.Open(alone).ReadAsArray()
        np.testing.assert_allclose(x, y, rtol=0, atol=1e-6, err_msg=name)


if __name__ == "__main__" and len(sys.argv) == 3 and sys.argv[1] == "--worker":
    sys.exit(worker(sys.argv[2]))
