"""The README and the help pages as a reader meets them: whole tables, links that lead somewhere
(in the checkout and inside the plugin's zip), the horizon parameter table equal to the
algorithm's parameters and defaults, the Debian qgis_process note before the first command, and
the examples' outputs kept out of git's way."""
import html.parser
import importlib.util
import pathlib
import re
import subprocess

import pytest

from conftest import ROOT

README = ROOT / "README.md"
HELP = ROOT / "help"
MD_PAGES = [README] + sorted(HELP.glob("*.md"))
HTML_PAGES = sorted(HELP.glob("*.html"))

_FENCE = re.compile(r"^\s*```")
_CELL_SPLIT = re.compile(r"(?<!\\)\|")
_MD_TARGET = re.compile(r"\]\(([^)\s]+)\)")
_HTML_REF = re.compile(r'(?:src|href)\s*=\s*"([^"]+)"')


def _build_zip():
    spec = importlib.util.spec_from_file_location("skyshade_build_zip_docs",
                                                  ROOT / "scripts" / "build_zip.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _prose_lines(text):
    """(line number, line) outside fenced code blocks."""
    fenced = False
    for n, line in enumerate(text.splitlines(), 1):
        if _FENCE.match(line):
            fenced = not fenced
            continue
        if not fenced:
            yield n, line


def md_tables(text):
    """Each run of table lines as [(line number, [cells])]."""
    tables, current = [], []
    for n, line in _prose_lines(text):
        if line.lstrip().startswith("|"):
            body = line.strip()
            body = body[1:-1] if body.endswith("|") and not body.endswith("\\|") else body[1:]
            current.append((n, [c.strip() for c in _CELL_SPLIT.split(body)]))
        elif current:
            tables.append(current)
            current = []
    if current:
        tables.append(current)
    return tables


class _HtmlTables(html.parser.HTMLParser):
    """The cell count of every row of every <table> (colspan counted)."""

    def __init__(self):
        super().__init__()
        self.tables, self._stack = [], []

    def handle_starttag(self, tag, attrs):
        if tag == "table":
            self._stack.append([])
        elif tag == "tr" and self._stack:
            self._stack[-1].append([self.getpos()[0], 0])
        elif tag in ("td", "th") and self._stack and self._stack[-1]:
            self._stack[-1][-1][1] += int(dict(attrs).get("colspan") or 1)

    def handle_endtag(self, tag):
        if tag == "table" and self._stack:
            self.tables.append(self._stack.pop())


def local_target(ref):
    ref = ref.split("#")[0].split("?")[0]
    if not ref or re.match(r"^[a-z][a-z0-9+.-]*:", ref, re.I) or ref.startswith("/"):
        return None
    return ref


def md_links(text):
    return [m.group(1) for _, line in _prose_lines(text) for m in _MD_TARGET.finditer(line)]


def _rel(path):
    return path.relative_to(ROOT).as_posix()


@pytest.mark.parametrize("page", MD_PAGES, ids=_rel)
def test_markdown_tables_whole(page):
    for table in md_tables(page.read_text(encoding="utf-8")):
        (n0, header), rest = table[0], table[1:]
        assert rest and all(re.fullmatch(r":?-{3,}:?", c) for c in rest[0][1]), \
            f"{_rel(page)}:{n0}: table lines without a header and |---| line (a table cut " \
            "by a paragraph shows as pipe text)"
        for n, cells in rest:
            assert len(cells) == len(header), \
                f"{_rel(page)}:{n}: {len(cells)} cells, the header has {len(header)}"


@pytest.mark.parametrize("page", HTML_PAGES, ids=_rel)
def test_html_tables_whole(page):
    parser = _HtmlTables()
    parser.feed(page.read_text(encoding="utf-8"))
    assert parser.tables or "<table" not in page.read_text(encoding="utf-8")
    for rows in parser.tables:
        header = rows[0][1]
        for line, cells in rows[1:]:
            assert cells == header, f"{_rel(page)}:{line}: {cells} cells, the header has {header}"


def test_table_checks_catch_a_cut_table():
    cut = ("| a | b |\n|---|---|\n| 1 | 2 |\n\nA paragraph.\n| 3 | 4 |\n")
    tables = md_tables(cut)
    assert len(tables) == 2 and tables[1][0][1] == ["3", "4"]
    assert not re.fullmatch(r":?-{3,}:?", tables[1][0][1][0])
    assert md_tables("| `a\\|b` | c |\n|---|---|\n")[0][0][1] == ["`a\\|b`", "c"]
    parser = _HtmlTables()
    parser.feed("<table><tr><th>a</th><th>b</th></tr><tr><td colspan=2>x</td></tr>"
                "<tr><td>1</td></tr></table>")
    assert [c for _, c in parser.tables[0]] == [2, 2, 1]


def test_generated_html_tables_keep_empty_cells():
    """scripts/tradeoff_pages.py renders the benchmark tables into the help pages; a row with
    empty cells (a setting measured on one DEM only) kept the header's count."""
    import sys
    sys.path.insert(0, str(ROOT / "scripts"))
    import tradeoff_pages
    parser = _HtmlTables()
    parser.feed(tradeoff_pages.md_table_html(
        "| a | b | c | d |\n|---|---|---|---|\n| 1 |  | |  |\n| `x\\|y` | 2 | 3 | 4 |"))
    assert [c for _, c in parser.tables[0]] == [4, 4, 4]


@pytest.mark.parametrize("page", MD_PAGES + HTML_PAGES, ids=_rel)
def test_relative_links_exist_in_the_checkout(page):
    text = page.read_text(encoding="utf-8")
    refs = md_links(text) + _HTML_REF.findall(text)
    missing = []
    for ref in refs:
        target = local_target(ref)
        if target is not None and not (page.parent / target).exists():
            missing.append(ref)
    assert not missing, f"{_rel(page)} links to missing files: {missing}"


@pytest.fixture(scope="module")
def zip_contents():
    return _build_zip().plugin_contents(str(ROOT), tracked_only=False)


def test_links_inside_the_zip_lead_to_shipped_files(zip_contents):
    """The README and help pages as shipped (links rewritten by scripts/build_zip.py) link only
    to files the zip holds, or to URLs."""
    import posixpath
    checked = 0
    for rel, data in zip_contents.items():
        if not rel.endswith((".md", ".html")) or isinstance(data, str) and not rel.endswith(
                (".md", ".html")):
            continue
        text = data.decode("utf-8") if isinstance(data, bytes) else pathlib.Path(data).read_text(
            encoding="utf-8")
        refs = (md_links(text) if rel.endswith(".md") else []) + _HTML_REF.findall(text)
        base = posixpath.dirname(rel)
        missing = [r for r in refs if local_target(r) is not None and posixpath.normpath(
            posixpath.join(base, local_target(r))) not in zip_contents]
        assert not missing, f"{rel} in the zip links to files the zip lacks: {missing}"
        checked += 1
    assert "README.md" in zip_contents and checked >= len(HTML_PAGES) + 1


def test_readme_in_the_zip_links_the_rendered_tradeoff_page(zip_contents):
    readme = zip_contents["README.md"]
    readme = readme.decode("utf-8") if isinstance(readme, bytes) else README.read_text("utf-8")
    assert "(help/tradeoff.md)" in README.read_text(encoding="utf-8")
    assert "(help/tradeoff.md)" not in readme and "(help/tradeoff.html)" in readme


def _readme_param_table(title):
    text = README.read_text(encoding="utf-8")
    section = text.split(f"## {title}", 1)[1]
    rows = md_tables(section)[0]
    return [cells for _, cells in rows[2:]]


def _default_text(d):
    from qgis.core import QgsProcessingDestinationParameter
    value = d.defaultValue()
    if isinstance(d, QgsProcessingDestinationParameter):
        return None  # an output: the README says what is made when it is not given
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float) and value.is_integer():
        return str(int(value))
    return str(value)


def test_horizon_parameter_table_is_the_algorithm(skyshade_provider):
    """Every parameter of skyshade:horizon, in its order, advanced where the dialog has it under
    Advanced Parameters, with its real default (CREATION_OPTIONS: what a GeoTIFF gets when it
    is left empty, algorithms/outputs.py)."""
    from qgis.core import QgsApplication, QgsProcessingParameterDefinition
    alg = QgsApplication.processingRegistry().algorithmById("skyshade:horizon")
    rows = _readme_param_table("Parameters of skyshade:horizon")
    names = [re.match(r"`([A-Z_]+)`", r[0]).group(1) for r in rows]
    defs = alg.parameterDefinitions()
    assert names == [d.name() for d in defs]
    for row, d in zip(rows, defs):
        advanced = bool(d.flags() & QgsProcessingParameterDefinition.FlagAdvanced)
        assert ("(advanced)" in row[0]) == advanced, f"{d.name()}: advanced is {advanced}"
        want = _default_text(d)
        if d.name() == "CREATION_OPTIONS":
            assert row[1].startswith("`COMPRESS=DEFLATE\\|PREDICTOR=3\\|TILED=YES`")
            src = (ROOT / "algorithms" / "outputs.py").read_text(encoding="utf-8")
            assert '["COMPRESS=DEFLATE", "PREDICTOR=3"]' in src and '["TILED=YES"]' in src
        elif want is not None:
            assert row[1] == want, f"{d.name()}: README says {row[1]!r}, the default is {want!r}"


def test_debian_qgis_process_note_comes_before_the_first_command():
    text = README.read_text(encoding="utf-8")
    blocks = [m.start() for m in re.finditer(r"^```[a-z]*\n(.*?)^```", text, re.S | re.M)
              if re.search(r"\bqgis_process\b", m.group(1))]
    assert blocks, "no qgis_process command in the README"
    note = text.find("qgis_process.bin")
    assert 0 <= note < blocks[0]
    assert "--noversioncheck" in text[:blocks[0]]


def _git_ignored(name):
    r = subprocess.run(["git", "-C", str(ROOT), "check-ignore", "-q", name])
    return r.returncode == 0


def test_example_outputs_are_git_ignored():
    """What the README's Python examples write when run from the checkout's root, as they say,
    is git-ignored (so a new user's `git status` stays clean)."""
    text = README.read_text(encoding="utf-8")
    code = "\n".join(re.findall(r"```python\n(.*?)```", text, re.S))
    written = set(re.findall(r'"([\w.-]+\.(?:tif|tiff|html|qml))"', code))
    written |= {w[:-4] + ".qml" for w in written if w.endswith(".tif")}
    assert {"delft_v.tif", "delft_svf.tif", "delft_v_xarray.tif"} <= written
    if not (ROOT / ".git").exists():
        pytest.skip("not a git checkout")
    assert [w for w in sorted(written) if not _git_ignored(w)] == []
    assert not _git_ignored("data/delft_ahn3_dsm_1m.tif")


@pytest.mark.parametrize("rel", ["README.md", "help/index.html", "metadata.txt",
                                 "core/errors.py"])
def test_numba_instructions_work_on_debian_12(rel):
    """PEP 668: Debian 12's pip refuses `pip install --user` into the system Python; the
    instructions give the distribution's package first, then the plugin's installer."""
    text = (ROOT / rel).read_text(encoding="utf-8")
    assert not re.search(r"(?<![/\w])python3 -m pip install --user numba", text), rel
    if rel == "README.md":
        text = text[text.index("## Installing"):]
    apt = text.find("apt install python3-numba")
    installer = max(text.find("skyshade:installnumba"), text.find("Install Numba for SkyShade"))
    assert 0 <= apt < installer, rel
