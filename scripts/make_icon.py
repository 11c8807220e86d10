"""Render icon.svg to icon.png (64 x 64, RGBA) with Qt's SVG renderer.

Run with the Python that has QGIS (``/usr/bin/python3 scripts/make_icon.py``);
the PNG is committed, so this is needed only after editing the SVG.
"""
import os
import sys

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

from qgis.PyQt.QtCore import Qt  # noqa: E402
from qgis.PyQt.QtGui import QGuiApplication, QImage, QPainter  # noqa: E402
from qgis.PyQt.QtSvg import QSvgRenderer  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def render(svg, png, size=64):
    renderer = QSvgRenderer(svg)
    if not renderer.isValid():
        raise SystemExit(f"cannot parse {svg}")
    fmt = getattr(QImage, "Format_ARGB32_Premultiplied", None) or \
        QImage.Format.Format_ARGB32_Premultiplied
    image = QImage(size, size, fmt)
    image.fill(Qt.GlobalColor.transparent)
    painter = QPainter(image)
    painter.setRenderHint(QPainter.RenderHint.Antialiasing)
    renderer.render(painter)
    painter.end()
    if not image.save(png, "PNG"):
        raise SystemExit(f"cannot write {png}")
    return png


def main(argv):
    app = QGuiApplication(argv[:1])  # noqa: F841 (painting needs an application)
    svg = os.path.join(ROOT, "icon.svg")
    png = os.path.join(ROOT, "icon.png")
    print(render(svg, png))


if __name__ == "__main__":
    main(sys.argv)
