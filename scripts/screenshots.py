"""`make screenshots`: the toolbox dialog of every SkyShade algorithm, and its styled output,
captured from a real QGIS desktop running under Xvfb -> help/images/.

The script runs in two roles:

* launcher (``python3 scripts/screenshots.py``): starts ``Xvfb`` on a free display, a private
  QGIS profile under build/screenshots/ with the plugin enabled (the same ``skyshade`` symlink
  and Numba cache that ``make demo`` uses), then ``qgis --code scripts/screenshots.py`` on that
  display; waits for the report that the QGIS side writes, and checks it;
* inside QGIS (``--code``; recognised by the SKYSHADE_SCREENSHOTS environment variable): opens
  each algorithm's dialog for real (``processing.createAlgorithmDialog``, with the Delft DSM
  loaded as its input), grabs it to ``help/images/dialog_<name>.png``; opens the example model
  help/relief_composite.model3 in the model designer, validates it as the designer does and
  grabs it to ``help/images/model_designer.png``; then runs each shading
  algorithm through ``processing.runAndLoadResults`` (the dialog's own loading path, so the
  layer post-processor styles the layer), renders the map canvas to
  ``help/images/figure_<name>_delft.png`` and records each loaded layer's name and renderer in
  build/screenshots/report.json; then quits QGIS.

Big Tujunga previews from ``make demo`` (build/demo/*.png), when present, are copied, scaled to
640 px wide, to help/images/bigtujunga_<name>_small.png.

Needs Debian's ``xvfb`` (the Makefile's ``screenshots`` target installs it) and QGIS desktop.
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import time
import traceback

ENV_FLAG = "SKYSHADE_SCREENSHOTS"
DEM_NAME = "delft_ahn3_dsm_1m"
SHADERS = ["horizon", "multihillshade", "pointshade"]
DIALOG_SIZE = (1180, 780)
FIGURE_SIZE = (560, 486)  # the Delft DSM is 265 x 230 cells
_keep = []


# --------------------------------------------------------------------------------------------
# Inside QGIS (qgis --code)
# --------------------------------------------------------------------------------------------
def _inside_qgis():
    from qgis.core import QgsApplication, QgsProject, QgsRasterLayer, QgsSingleBandGrayRenderer
    from qgis.PyQt.QtCore import QEventLoop, QSize, QTimer
    from qgis.PyQt.QtGui import QColor
    from qgis.utils import iface

    import processing

    root = os.environ["SKYSHADE_ROOT"]
    out_dir = os.environ["SKYSHADE_IMAGES"]
    report_path = os.environ["SKYSHADE_REPORT"]
    report = {"dialogs": {}, "figures": {}, "errors": []}

    def wait(ms):
        loop = QEventLoop()
        QTimer.singleShot(ms, loop.quit)
        loop.exec()

    def save_report():
        with open(report_path + ".part", "w", encoding="utf-8") as f:
            json.dump(report, f, indent=2)
        os.replace(report_path + ".part", report_path)

    try:
        registry = QgsApplication.processingRegistry()
        for _ in range(50):  # plugins may still be starting
            if registry.providerById("skyshade") is not None:
                break
            wait(200)
        provider = registry.providerById("skyshade")
        if provider is None:
            raise RuntimeError("the skyshade provider is not registered in QGIS")

        project = QgsProject.instance()
        dem = QgsRasterLayer(os.path.join(root, "data", DEM_NAME + ".tif"), DEM_NAME, "gdal")
        if not dem.isValid():
            raise RuntimeError("cannot open the Delft DSM")
        project.addMapLayer(dem)
        window = iface.mainWindow()
        window.resize(1400, 1000)
        wait(500)

        for alg in sorted(provider.algorithms(), key=lambda a: a.name()):
            name = alg.name()
            dialog = processing.createAlgorithmDialog(alg.id(), {"INPUT": dem.id()})
            if dialog is None:
                report["errors"].append(f"no dialog for {alg.id()}")
                continue
            dialog.resize(*DIALOG_SIZE)
            dialog.show()
            dialog.raise_()
            wait(1200)
            path = os.path.join(out_dir, f"dialog_{name}.png")
            ok = dialog.grab().save(path)
            wrappers = getattr(dialog.mainWidget(), "wrappers", {})
            report["dialogs"][alg.id()] = {
                "png": path if ok else None,
                "title": dialog.windowTitle(),
                "widgets": sorted(wrappers),
                "parameters": [p.name() for p in alg.parameterDefinitions()],
            }
            dialog.close()
            dialog.deleteLater()
            wait(300)

        # the example model in the model designer: validated as the designer validates it
        # (a child with a mandatory parameter unset would be drawn red)
        from processing.modeler.ModelerDialog import ModelerDialog
        from qgis.core import QgsProcessingModelAlgorithm
        from qgis.PyQt.QtWidgets import QAction

        model = QgsProcessingModelAlgorithm()
        if not model.fromFile(os.path.join(root, "help", "relief_composite.model3")):
            raise RuntimeError("cannot read help/relief_composite.model3")
        valid, issues = model.validate() if hasattr(model, "validate") else (True, [])
        designer = (ModelerDialog.create(model) if hasattr(ModelerDialog, "create")
                    else ModelerDialog(model))
        designer.resize(1300, 820)
        designer.show()
        designer.raise_()
        wait(800)
        zoom = designer.findChild(QAction, "mActionZoomToItems")
        if zoom is not None:
            zoom.trigger()
        wait(1200)
        path = os.path.join(out_dir, "model_designer.png")
        report["model"] = {"png": path if designer.grab().save(path) else None,
                           "valid": bool(valid), "issues": list(issues)}
        # not close(), which may ask whether to save; not deleted either: the designer owns
        # the model it was given, so both live until QGIS quits
        designer.hide()
        _keep.extend([designer, model])
        wait(300)

        canvas = iface.mapCanvas()
        canvas.setCanvasColor(QColor("white"))
        for name in SHADERS:
            alg_id = f"skyshade:{name}"
            if registry.algorithmById(alg_id) is None:
                continue
            before = set(project.mapLayers())
            results = processing.runAndLoadResults(
                alg_id, {"INPUT": dem.source(), "BAND": 1, "OUTPUT": "TEMPORARY_OUTPUT"})
            wait(300)
            added = [project.mapLayer(i) for i in set(project.mapLayers()) - before]
            layer = next((lyr for lyr in added if isinstance(lyr, QgsRasterLayer)), None)
            entry = {"results": {k: str(v) for k, v in results.items()}}
            if layer is None:
                report["errors"].append(f"{alg_id}: no output layer was loaded")
                report["figures"][alg_id] = entry
                continue
            renderer = layer.renderer()
            ce = renderer.contrastEnhancement() if isinstance(
                renderer, QgsSingleBandGrayRenderer) else None
            entry.update({
                "layer_name": layer.name(),
                "renderer": renderer.type(),
                "stretch": [ce.minimumValue(), ce.maximumValue()] if ce else None,
            })
            tree = project.layerTreeRoot()
            for other in project.mapLayers().values():
                node = tree.findLayer(other.id())
                if node is not None:
                    node.setItemVisibilityChecked(other.id() == layer.id())
            canvas.resize(QSize(*FIGURE_SIZE))
            canvas.setExtent(layer.extent())
            canvas.refresh()
            loop = QEventLoop()
            canvas.mapCanvasRefreshed.connect(loop.quit)
            QTimer.singleShot(15000, loop.quit)
            loop.exec()
            wait(300)
            path = os.path.join(out_dir, f"figure_{name}_delft.png")
            canvas.saveAsImage(path)
            world = os.path.splitext(path)[0] + ".pgw"  # saveAsImage georeferences; not wanted
            if os.path.exists(world):
                os.remove(world)
            entry["png"] = path if os.path.exists(path) else None
            report["figures"][alg_id] = entry
            project.removeMapLayer(layer.id())
            wait(200)
    except Exception:  # report everything to the launcher, which fails loudly
        report["errors"].append(traceback.format_exc())
    finally:
        report["done"] = True
        save_report()
        QgsProject.instance().clear()
        QgsProject.instance().setDirty(False)
        QTimer.singleShot(200, iface.actionExit().trigger)


# --------------------------------------------------------------------------------------------
# Launcher
# --------------------------------------------------------------------------------------------
def start_xvfb():
    """Start Xvfb on a free display; (process, ':N')."""
    xvfb = shutil.which("Xvfb")
    if xvfb is None:
        sys.exit("screenshots: Xvfb not found; install Debian's xvfb (make screenshots does)")
    read_fd, write_fd = os.pipe()
    proc = subprocess.Popen([xvfb, "-displayfd", str(write_fd), "-screen", "0", "1600x1200x24",
                             "-nolisten", "tcp"], pass_fds=(write_fd,),
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    os.close(write_fd)
    with os.fdopen(read_fd) as f:
        number = f.readline().strip()
    if not number:
        proc.kill()
        sys.exit("screenshots: Xvfb did not start")
    return proc, f":{number}"


def scale_demo_previews(root, out_dir, width=640):
    """Big Tujunga previews of `make demo`, scaled, when they exist (the horizon one is
    help/images/bigtujunga_horizon.png already, from `make readme-image`)."""
    from qgis.PyQt.QtCore import Qt
    from qgis.PyQt.QtGui import QImage

    written = []
    for name in SHADERS[1:]:
        src = os.path.join(root, "build", "demo", f"bigtujunga_srtm1_utm11n_30m_{name}.png")
        if not os.path.exists(src):
            continue
        image = QImage(src)
        if image.isNull():
            continue
        scaled = image.scaledToWidth(width, Qt.TransformationMode.SmoothTransformation)
        dst = os.path.join(out_dir, f"bigtujunga_{name}_small.png")
        if scaled.save(dst):
            written.append(dst)
    return written


def launch(args):
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    import qgisenv

    root = qgisenv.ROOT
    out_dir = os.path.abspath(args.out)
    os.makedirs(out_dir, exist_ok=True)
    work = os.path.join(root, "build", "screenshots")
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    venv = os.environ.get("VENV") or os.path.join(root, ".venv")
    env = qgisenv.qgis_process_env(
        qgisenv.link_plugin(os.path.join(root, "build", "qgis", "plugins"), root),
        os.path.join(work, "config"), qgisenv.venv_site_packages(venv),
        os.environ.get("NUMBA_CACHE_DIR") or os.path.join(root, "build", "numba-cache"))
    qgisenv.enable_plugin(env)  # writes [PythonPlugins] skyshade=true into the profile

    xvfb, display = start_xvfb()
    report_path = os.path.join(work, "report.json")
    env.update({"DISPLAY": display, "QT_QPA_PLATFORM": "xcb", ENV_FLAG: "1",
                "SKYSHADE_ROOT": root, "SKYSHADE_IMAGES": out_dir,
                "SKYSHADE_REPORT": report_path})
    log_path = os.path.join(work, "qgis.log")
    try:
        with open(log_path, "w") as log:
            qgis = subprocess.Popen([args.qgis, "--nologo", "--noversioncheck",
                                     "--code", os.path.abspath(__file__)],
                                    env=env, stdin=subprocess.DEVNULL, stdout=log,
                                    stderr=subprocess.STDOUT)
            deadline = time.monotonic() + args.timeout
            while qgis.poll() is None and time.monotonic() < deadline:
                if os.path.exists(report_path):
                    # QGIS quits by itself once the report is written; give it a moment
                    try:
                        qgis.wait(20)
                    except subprocess.TimeoutExpired:
                        pass
                    break
                time.sleep(0.5)
            if qgis.poll() is None:
                qgis.terminate()
                try:
                    qgis.wait(10)
                except subprocess.TimeoutExpired:
                    qgis.kill()
    finally:
        xvfb.terminate()
        xvfb.wait(10)

    if not os.path.exists(report_path):
        print(open(log_path, encoding="utf-8", errors="replace").read()[-4000:])
        sys.exit(f"screenshots: QGIS wrote no report (log: {log_path})")
    with open(report_path, encoding="utf-8") as f:
        report = json.load(f)
    problems = list(report.get("errors", []))
    for alg_id, d in report["dialogs"].items():
        if not d.get("png"):
            problems.append(f"{alg_id}: dialog not saved")
        missing = set(d["parameters"]) - set(d["widgets"])
        if missing:
            problems.append(f"{alg_id}: no widget for {sorted(missing)}")
        print(f"{alg_id}: dialog -> {d.get('png')}")
    for alg_id, d in report["figures"].items():
        print(f"{alg_id}: output loaded as '{d.get('layer_name')}' ({d.get('renderer')}, "
              f"stretch {d.get('stretch')}) -> {d.get('png')}")
        if d.get("renderer") != "singlebandgray":
            problems.append(f"{alg_id}: output not styled grayscale ({d.get('renderer')})")
    model = report.get("model") or {}
    print(f"example model: valid {model.get('valid')} {model.get('issues')} -> {model.get('png')}")
    if not model.get("png") or not model.get("valid") or model.get("issues"):
        problems.append(f"the example model in the designer: {model}")
    for path in scale_demo_previews(root, out_dir):
        print(f"demo preview -> {path}")
    if problems:
        sys.exit("screenshots failed:\n" + "\n".join(problems))
    return 0


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=os.path.join(
        os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "help", "images"))
    parser.add_argument("--qgis", default=shutil.which("qgis") or "/usr/bin/qgis")
    parser.add_argument("--timeout", type=float, default=300.0)
    return launch(parser.parse_args(argv))


if os.environ.get(ENV_FLAG) == "1":
    _inside_qgis()  # executed by `qgis --code` (whatever __name__ QGIS gives it)
elif __name__ == "__main__":
    sys.exit(main())
