"""The README's Python example runs, and help/api.html is what scripts/api_help.py writes
from the docstrings (the API's reference never drifts from the code)."""
import os
import re
import shutil
import subprocess
import sys

from conftest import DELFT, ROOT

TESTS = os.path.dirname(os.path.abspath(__file__))


def test_readme_example_runs(tmp_path):
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    code = re.search(r"<!-- api-example -->\n```python\n(.*?)```", text, re.S).group(1)
    (tmp_path / "data").mkdir()
    shutil.copy(DELFT, tmp_path / "data" / DELFT.name)
    boot = f"import sys; sys.path.insert(0, {TESTS!r}); import _pkg\n"
    env = dict(os.environ)
    env.setdefault("NUMBA_CACHE_DIR", str(ROOT / "build" / "numba-cache"))
    p = subprocess.run([sys.executable, "-c", boot + code], cwd=tmp_path, capture_output=True,
                       text=True, env=env, timeout=600)
    assert p.returncode == 0, p.stderr
    assert "mean sky-view factor" in p.stdout and "tile(s)" in p.stdout
    assert (tmp_path / "delft_v.tif").exists() and (tmp_path / "delft_svf.tif").exists()


def test_api_help_page_is_current():
    p = subprocess.run([sys.executable, str(ROOT / "scripts" / "api_help.py"), "--check"],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stdout + p.stderr
    page = (ROOT / "help" / "api.html").read_text(encoding="utf-8")
    for name in ("horizon(", "horizon_file(", "multihillshade(", "pointshade(", "DaskExecutor",
                 "--sky-view PATH", "default 48"):
        assert name in page, name
