"""Writes help/api.html, the reference of the Python API and the command line, from the
docstrings of core/run/api.py, cluster.py and the `skyshade` command's own --help (so the page
says what the code does). `python3 scripts/api_help.py [--check]` (--check: exit 1 when the
page is out of date; tests/test_api_docs.py runs it)."""
import argparse
import html
import inspect
import io
import os
import re
import sys
from contextlib import redirect_stdout

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tests"))
import _pkg  # noqa: E402,F401  (the checkout as package "skyshade")

from skyshade import cli, cluster  # noqa: E402
from skyshade.core.run import api  # noqa: E402

PAGE = os.path.join(ROOT, "help", "api.html")
FUNCTIONS = ["horizon", "multihillshade", "pointshade", "horizon_file", "multihillshade_file",
             "pointshade_file", "grid_for"]


def readme_example():
    text = open(os.path.join(ROOT, "README.md"), encoding="utf-8").read()
    m = re.search(r"<!-- api-example -->\n```python\n(.*?)```\n<!-- /api-example -->", text, re.S)
    return m.group(1)


def _doc(obj):
    return html.escape(inspect.cleandoc(obj.__doc__ or ""))


def _cli_help():
    os.environ["COLUMNS"] = "100"   # argparse wraps to the terminal: the page is the same anywhere
    parts = []
    for args in ([], ["horizon"], ["multihillshade"], ["pointshade"]):
        buf = io.StringIO()
        with redirect_stdout(buf):
            try:
                cli.parser().parse_args(args + ["--help"])
            except SystemExit:
                pass
        parts.append(buf.getvalue().replace("usage: __main__.py", "usage: skyshade"))
    return "\n".join(parts)


def page():
    out = ["<!DOCTYPE html>", '<html lang="en">', "<head>", '<meta charset="utf-8">',
           "<title>SkyShade: Python API and command line</title>",
           "<style>body { font-family: sans-serif; max-width: 50em; margin: 2em auto; padding: "
           "0 1em; line-height: 1.45; } pre { background: #f4f4f4; padding: .5em; overflow-x: "
           "auto; } h3 code { font-size: 1.05em; }</style>", "</head>", "<body>",
           "<!-- written by scripts/api_help.py from the docstrings; do not edit -->",
           "<h1>SkyShade without QGIS: Python API and command line</h1>",
           f"<pre>{_doc(api)}</pre>", "<h2>Example</h2>",
           "<p>The README's example (a test runs it):</p>",
           f"<pre>{html.escape(readme_example())}</pre>", "<h2>Functions</h2>"]
    for name in FUNCTIONS:
        f = getattr(api, name)
        out.append(f'<h3 id="{name}"><code>skyshade.{name}{html.escape(str(inspect.signature(f)))}'
                   "</code></h3>")
        out.append(f"<pre>{_doc(f)}</pre>")
    out += [f'<h3 id="HorizonResult"><code>skyshade.HorizonResult</code></h3><pre>'
            f"{_doc(api.HorizonResult)}</pre>",
            f'<h3 id="InputProblem"><code>skyshade.InputProblem</code></h3><pre>'
            f"{_doc(api.InputProblem)}</pre>",
            "<h2>Dask</h2>", f"<pre>{_doc(cluster)}</pre>",
            f"<h3><code>skyshade.cluster.DaskExecutor{html.escape(str(inspect.signature(cluster.DaskExecutor)))}"
            f"</code></h3><pre>{_doc(cluster.DaskExecutor)}</pre>",
            "<h2>Command line</h2>", f"<pre>{_doc(cli)}</pre>",
            f'<pre class="cli-help" data-python="{PYTHON}">{html.escape(_cli_help())}</pre>',
            "</body>", "</html>", ""]
    return "\n".join(out)


PYTHON = "%d.%d" % sys.version_info[:2]
_CLI_BLOCK = re.compile(r'<pre class="cli-help" data-python="([0-9.]+)">.*?</pre>', re.S)


def _comparable(text, same_python):
    """The page as --check compares it: argparse lays out --help differently from one Python
    to the next (3.13 writes "-s, --sectors N" where 3.11 writes "-s N, --sectors N"), so the
    command's --help block counts only when the page was written by this Python."""
    return text if same_python else _CLI_BLOCK.sub("", text)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--check", action="store_true")
    a = ap.parse_args()
    text = page()
    if a.check:
        current = open(PAGE, encoding="utf-8").read() if os.path.exists(PAGE) else ""
        m = _CLI_BLOCK.search(current)
        same = m is None or m.group(1) == PYTHON
        if _comparable(current, same) != _comparable(text, same):
            print("help/api.html is out of date: run python3 scripts/api_help.py")
            return 1
        return 0
    with open(PAGE, "w", encoding="utf-8") as f:
        f.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
