"""pyproject.toml's extras install beside the system's packages: `pip install ".[dask,xarray]"`
into a fresh venv made with --system-site-packages (Debian 12: pandas 1.5.3, NumPy 1.24, its
xarray and rioxarray), then the README's xarray example runs there as written."""
import re
import subprocess
import sys

import pytest

from conftest import ROOT, run_readme_example


def extras():
    text = (ROOT / "pyproject.toml").read_text(encoding="utf-8")
    block = text.split("[project.optional-dependencies]", 1)[1].split("\n[", 1)[0]
    return {m.group(1): re.findall(r'"([^"]+)"', m.group(2))
            for m in re.finditer(r"^(\w+) = \[(.*)\]$", block, re.M)}


def test_dask_is_bounded_in_every_extra():
    """Every extra naming Dask bounds it from above (an unbounded Dask pulls a release that
    refuses pandas 1.5) and admits the Makefile's pin."""
    pin = re.search(r'"dask\[array\]==([\d.]+)"', (ROOT / "Makefile").read_text()).group(1)
    found = 0
    for name, reqs in extras().items():
        for req in reqs:
            m = re.fullmatch(r"(dask\[array\]|distributed)>=([\d.]+),<([\d.]+)", req)
            if req.startswith(("dask", "distributed")):
                assert m, f"[{name}] {req}: give Dask a range"
                low, high = (tuple(int(x) for x in v.split(".")) for v in m.group(2, 3))
                assert low <= tuple(int(x) for x in pin.split(".")) < high, (req, pin)
                found += 1
    assert found >= 3


@pytest.mark.slow
def test_pip_install_extras_then_the_readme_xarray_example(tmp_path):
    probe = subprocess.run(["/usr/bin/python3", "-c", "import xarray, rioxarray, pandas"],
                           capture_output=True)
    if probe.returncode != 0:
        pytest.skip("the system Python lacks xarray / rioxarray (apt install python3-xarray "
                    "python3-rioxarray)")
    venv = tmp_path / "venv"
    subprocess.run(["/usr/bin/python3", "-m", "venv", "--system-site-packages", str(venv)],
                   check=True)
    python = str(venv / "bin" / "python")
    pip = subprocess.run([python, "-m", "pip", "install", "-q", f"{ROOT}[dask,xarray]"],
                         capture_output=True, text=True, cwd=tmp_path, timeout=900)
    assert pip.returncode == 0, pip.stdout + pip.stderr
    check = subprocess.run(
        [python, "-c", "import numpy, pandas, dask, distributed, xarray, skyshade; "
         "print(numpy.__file__); print(dask.__version__, pandas.__version__)"],
        capture_output=True, text=True, cwd=tmp_path)
    assert check.returncode == 0, check.stderr
    numpy_file = check.stdout.splitlines()[0]
    system_numpy = subprocess.run(["/usr/bin/python3", "-c", "import numpy; print(numpy.__file__)"],
                                  capture_output=True, text=True).stdout.strip()
    assert numpy_file == system_numpy  # the system's NumPy kept
    work = tmp_path / "work"
    work.mkdir()
    p = run_readme_example("api-xarray-example", work, python=python)
    assert p.returncode == 0, p.stdout + p.stderr
    assert "chunks; mean sky-view factor" in p.stdout
    assert (work / "delft_v_xarray.tif").exists()
    assert sys.executable != python


def test_xarray_extra_keeps_debians_xarray():
    """Debian 12's python3-xarray reports version 999: a floor such as xarray>=2022.6 makes pip
    replace it (and pandas 1.5 and NumPy 1.24 with it); the extra names xarray bare."""
    reqs = extras()["xarray"]
    assert "xarray" in reqs
    assert not [r for r in reqs if r.startswith("xarray") and r != "xarray"]
