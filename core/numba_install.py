"""Numba for SkyShade where the Python that runs QGIS has none: a folder of its own.

``install_numba(folder)`` puts Numba and llvmlite, and nothing else, into ``folder`` with pip
(``--target``, so PEP 668's "externally managed" system Pythons accept it, and ``--no-deps``,
so QGIS's NumPy is never replaced nor shadowed); the Numba release is the newest that supports
the NumPy QGIS runs (pip resolves it against ``numpy==<that version>`` in a dry run, within the
range of :data:`NUMBA_FOR_NUMPY`). ``add_to_path(folder)`` makes it importable (appended to
``sys.path``: the system's packages keep precedence); the plugin calls it at load, so the
folder is seen in every later QGIS session and in qgis_process. No QGIS import here: the
caller gives the folder (the plugin: ``<QGIS profile>/python/skyshade-deps``).
"""
import importlib
import json
import os
import subprocess
import sys
import tempfile

# NumPy (major, minor) -> the Numba releases built for it, newest first by pip. A row applies
# from its NumPy version up to the next row's. Numba's own support ranges (its Requires-Dist):
# 0.57-0.58 NumPy 1.21-1.25, 0.59-0.60 1.22-2.0, 0.61 and later NumPy >= 1.24 (0.68: < 2.6).
NUMBA_FOR_NUMPY = [
    ((1, 21), "numba>=0.57,<0.59"),
    ((1, 22), "numba>=0.59,<0.61"),
    ((1, 24), "numba>=0.61,<0.69"),
    ((2, 6), "numba>=0.69"),
]

FOLDER_NAME = "skyshade-deps"


class NumbaInstallError(RuntimeError):
    """pip could not install Numba; the message says why and what to do instead."""


def _version_tuple(version):
    parts = []
    for p in str(version).split(".")[:2]:
        digits = "".join(c for c in p if c.isdigit())
        parts.append(int(digits or 0))
    return tuple(parts + [0] * (2 - len(parts)))


def numba_requirement(numpy_version):
    """The pip requirement of the Numba releases for this NumPy (``"numba>=0.61,<0.69"``)."""
    key = _version_tuple(numpy_version)
    chosen = None
    for since, requirement in NUMBA_FOR_NUMPY:
        if key >= since:
            chosen = requirement
    if chosen is None:
        raise NumbaInstallError(
            f"NumPy {numpy_version} is older than any Numba release SkyShade can use "
            f"(NumPy {NUMBA_FOR_NUMPY[0][0][0]}.{NUMBA_FOR_NUMPY[0][0][1]} or later)")
    return chosen


def add_to_path(folder):
    """Append ``folder`` to sys.path when it exists (once); True when it is on the path."""
    if not folder or not os.path.isdir(folder):
        return False
    if folder not in sys.path:
        sys.path.append(folder)
        importlib.invalidate_caches()
    return True


def distribution_package():
    """``"sudo apt install python3-numba"`` on Debian and Ubuntu (which package Numba built for
    their NumPy), else None."""
    try:
        with open("/etc/os-release", encoding="utf-8") as f:
            fields = dict(line.rstrip("\n").split("=", 1) for line in f if "=" in line)
    except OSError:
        return None
    ids = {fields.get("ID", "").strip('"')} | set(fields.get("ID_LIKE", "").strip('"').split())
    return "sudo apt install python3-numba" if ids & {"debian", "ubuntu"} else None


def python_executable():
    """The interpreter to run pip with: this Python's own (QGIS embeds Python, so sys.executable
    may be QGIS itself, or whatever `python3` comes first on PATH)."""
    major, minor = sys.version_info[:2]
    for candidate in (os.path.join(sys.exec_prefix, "bin", f"python{major}.{minor}"),
                      os.path.join(sys.exec_prefix, "bin", "python3"),
                      os.path.join(sys.exec_prefix, "python.exe"),
                      os.path.join(sys.exec_prefix, "python3.exe"),
                      sys.executable or "",
                      f"/usr/bin/python{major}.{minor}"):
        if os.path.basename(candidate).lower().startswith("python") and os.path.isfile(candidate):
            return candidate
    raise NumbaInstallError(f"no Python interpreter found beside {sys.exec_prefix}")


def _wheels_for_this_python():
    """pip options choosing wheels for the Python running here, whichever interpreter runs pip."""
    major, minor = sys.version_info[:2]
    return ["--only-binary=:all:", "--python-version", f"{major}.{minor}"]


def _run(cmd, log):
    log(" ".join(cmd))
    proc = subprocess.run(cmd, capture_output=True, text=True, stdin=subprocess.DEVNULL,
                          env=dict(os.environ, PIP_DISABLE_PIP_VERSION_CHECK="1"))
    if proc.returncode != 0:
        tail = "\n".join((proc.stdout + proc.stderr).strip().splitlines()[-6:])
        if "No module named pip" in tail:
            tail += " (the Python that runs QGIS has no pip: Debian/Ubuntu: sudo apt install " \
                    "python3-numba, or python3-pip)"
        raise NumbaInstallError(f"pip failed (exit {proc.returncode}): {tail}")
    return proc


def resolve(numpy_version, python=None, log=print):
    """{name: version} of the Numba and llvmlite pip would install beside ``numpy_version``."""
    python = python or python_executable()
    with tempfile.TemporaryDirectory(prefix="skyshade-pip-") as tmp:
        report = os.path.join(tmp, "report.json")
        _run([python, "-m", "pip", "install", "--dry-run", "--ignore-installed", "--quiet",
              "--target", os.path.join(tmp, "target"), *_wheels_for_this_python(),
              "--report", report, numba_requirement(numpy_version),
              f"numpy=={numpy_version}"], log)
        with open(report, encoding="utf-8") as f:
            items = json.load(f).get("install", [])
    found = {i["metadata"]["name"].lower(): i["metadata"]["version"] for i in items}
    if "numba" not in found or "llvmlite" not in found:
        raise NumbaInstallError(f"pip found no Numba for NumPy {numpy_version} ({found})")
    return {k: found[k] for k in ("numba", "llvmlite")}


def install_numba(folder, numpy_version=None, python=None, log=print):
    """Install Numba and llvmlite (only those) into ``folder`` for ``numpy_version`` (default:
    the NumPy imported here) and put the folder on sys.path. Returns {name: version}."""
    if numpy_version is None:
        import numpy
        numpy_version = numpy.__version__
    python = python or python_executable()
    versions = resolve(numpy_version, python, log)
    os.makedirs(folder, exist_ok=True)
    _run([python, "-m", "pip", "install", "--target", folder, "--upgrade", "--no-deps",
          *_wheels_for_this_python(), "--no-warn-script-location"]
         + [f"{k}=={v}" for k, v in versions.items()], log)
    stray = [n for n in os.listdir(folder) if n.lower().startswith("numpy")]
    if stray:
        raise NumbaInstallError(f"pip put NumPy into {folder} ({stray}); remove them")
    add_to_path(folder)
    return versions
