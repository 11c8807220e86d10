"""The README's Python example runs, and help/api.html is what scripts/api_help.py writes
from the docstrings (the API's reference never drifts from the code)."""
import subprocess
import sys

from conftest import ROOT, run_readme_example


def test_readme_example_runs(tmp_path):
    p = run_readme_example("api-example", tmp_path)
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
