"""`make zip` / `make deploy`: what ships to the plugin repository, and metadata.txt."""
import configparser
import subprocess
import sys
import zipfile

import pytest

from conftest import ROOT

FORBIDDEN_PARTS = {"tests", "__pycache__", "build", "data", "dist", "scripts", ".ci", ".git",
                   ".venv", ".pytest_cache"}
FORBIDDEN_SUFFIXES = (".pyc", ".pyo", ".nbi", ".nbc", ".aux.xml")


def build(*args):
    proc = subprocess.run([sys.executable, str(ROOT / "scripts" / "build_zip.py"), *args],
                          capture_output=True, text=True, timeout=120, stdin=subprocess.DEVNULL)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    return proc.stdout


@pytest.fixture(scope="module")
def plugin_zip(tmp_path_factory):
    out = tmp_path_factory.mktemp("dist")
    build("--out-dir", str(out))
    zips = list(out.glob("skyshade-*.zip"))
    assert len(zips) == 1
    return zips[0]


def metadata():
    cfg = configparser.ConfigParser()
    cfg.read(ROOT / "metadata.txt", encoding="utf-8")
    return cfg["general"]


def test_zip_name_has_the_version(plugin_zip):
    assert plugin_zip.name == f"skyshade-{metadata()['version']}.zip"


def test_zip_has_one_top_folder_skyshade(plugin_zip):
    names = zipfile.ZipFile(plugin_zip).namelist()
    assert {n.split("/")[0] for n in names} == {"skyshade"}
    for required in ("__init__.py", "metadata.txt", "LICENSE", "icon.png", "icon.svg",
                     "skyshade_provider.py", "skyshade_plugin.py", "README.md",
                     "algorithms/__init__.py", "algorithms/horizon.py", "core/__init__.py",
                     "help/index.html"):
        assert f"skyshade/{required}" in names, required


def test_zip_holds_no_junk(plugin_zip):
    for name in zipfile.ZipFile(plugin_zip).namelist():
        parts = name.rstrip("/").split("/")[1:]
        assert not FORBIDDEN_PARTS.intersection(parts), name
        assert not name.endswith(FORBIDDEN_SUFFIXES), name


def test_zip_is_small_and_valid(plugin_zip):
    assert plugin_zip.stat().st_size < 25 * 1024 * 1024
    assert zipfile.ZipFile(plugin_zip).testzip() is None


def test_deploy_copies_the_same_file_set(plugin_zip, tmp_path):
    build("--deploy", str(tmp_path))
    deployed = sorted(str(p.relative_to(tmp_path)) for p in (tmp_path / "skyshade").rglob("*")
                      if p.is_file())
    zipped = sorted(n for n in zipfile.ZipFile(plugin_zip).namelist() if not n.endswith("/"))
    assert deployed == zipped


def test_metadata_is_complete():
    md = metadata()
    for key in ("name", "description", "about", "version", "qgisMinimumVersion",
                "qgisMaximumVersion", "author", "email", "repository", "tracker", "homepage",
                "category", "tags", "icon", "experimental", "hasProcessingProvider",
                "changelog"):
        assert md.get(key, "").strip(), key
    assert md["name"] == "SkyShade"
    assert md["qgisMinimumVersion"] == "3.22" and md["qgisMaximumVersion"] == "4.99"
    assert md["hasProcessingProvider"] == "yes" and md["category"] == "Raster"
    assert (ROOT / md["icon"]).exists()
    for url_key in ("repository", "tracker", "homepage"):
        assert md[url_key].startswith("https://"), url_key
    about = md["about"]
    for hint in ("Kennelly", "Stewart", "OSGeo4W", "pip install", "--user", "conda",
                 "python3-numba"):
        assert hint in about, hint
    assert "placeholder" not in about.lower()
    assert "plugin_dependencies" not in md  # names QGIS plugins only; numba is not one


def test_licence_is_gpl2():
    text = (ROOT / "LICENSE").read_text(encoding="utf-8")
    assert "GNU GENERAL PUBLIC LICENSE" in text and "Version 2, June 1991" in text
    assert len(text) > 15000  # the full text, not a notice


def test_unzipped_plugin_loads_in_qgis_process(plugin_zip, tmp_path):
    """What users install: the extracted zip, alone on QGIS_PLUGINPATH, lists every algorithm."""
    from conftest import run_qgis_process
    from test_plugin import expected_algorithms
    import conftest

    plugins = tmp_path / "plugins"
    zipfile.ZipFile(plugin_zip).extractall(plugins)
    env = conftest.qgisenv.qgis_process_env(str(plugins), str(tmp_path / "config"),
                                            conftest.interpreter_site_packages())
    proc = run_qgis_process(["plugins", "enable", "skyshade"], env)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    listed = run_qgis_process(["list"], env).stdout
    for name in expected_algorithms():
        assert f"skyshade:{name}" in listed, listed


# --------------------------------------------------------------------------------------------
# Tracked files only; of help/, only what the help pages show; the trade-off page as HTML
# --------------------------------------------------------------------------------------------
def load_build_zip():
    import importlib.util

    spec = importlib.util.spec_from_file_location("skyshade_build_zip",
                                                  ROOT / "scripts" / "build_zip.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_untracked_files_do_not_ship(tmp_path):
    """A stray note and picture beside the committed plugin (a clone of it) stay out."""
    import shutil

    mod = load_build_zip()
    # a git repository of the plugin's files (not a clone: a worktree's .git may point
    # outside what a chroot sees)
    clone = tmp_path / "clone"
    for entry in mod.INCLUDE:
        src = ROOT / entry.rstrip("/")
        if src.is_dir():
            shutil.copytree(src, clone / entry.rstrip("/"),
                            ignore=shutil.ignore_patterns("__pycache__", "*.pyc", "*.aux.xml"))
        elif src.exists():
            clone.mkdir(exist_ok=True)
            shutil.copy2(src, clone / entry)
    git = ["git", "-C", str(clone), "-c", "user.name=t", "-c", "user.email=t@example.org"]
    for cmd in (["init", "-q"], ["add", "-A"], ["commit", "-q", "-m", "plugin"]):
        subprocess.run(git + cmd, check=True, capture_output=True)
    (clone / "help" / "note.txt").write_text("a stray note")
    (clone / "help" / "images" / "stray.png").write_bytes(b"\x89PNG not really")
    with open(clone / "help" / "index.html", "a", encoding="utf-8") as f:
        f.write('<img src="images/stray.png">')  # even where a page would show it
    files = mod.plugin_files(str(clone))
    assert "help/note.txt" not in files and "help/images/stray.png" not in files
    assert "help/index.html" in files
    assert "help/images/stray.png" in mod.plugin_files(str(clone), tracked_only=False)


def shipped_help(plugin_zip):
    zf = zipfile.ZipFile(plugin_zip)
    return zf, {n[len("skyshade/"):] for n in zf.namelist()
                if n.startswith("skyshade/help/") and not n.endswith("/")}


def test_help_ships_only_what_its_pages_show(plugin_zip):
    import html
    import posixpath
    import re

    zf, files = shipped_help(plugin_zip)
    pages = {f for f in files if f.endswith(".html")}
    assert {"help/index.html", "help/horizon.html", "help/tradeoff.html"} <= pages
    assert not any(f.endswith(".md") for f in files), sorted(files)
    referenced = set()
    for page in pages:
        text = zf.read(f"skyshade/{page}").decode("utf-8")
        for ref in re.findall(r'(?:src|href)\s*=\s*"([^"]+)"', text):
            ref = html.unescape(ref).split("#")[0]
            if not ref or re.match(r"^[a-z][a-z0-9+.-]*:", ref):
                continue
            target = posixpath.normpath(posixpath.join(posixpath.dirname(page), ref))
            assert target in files, f"{page} links {ref}, which is not in the zip"
            referenced.add(target)
    # the README ships too, with every help file it shows or links (scripts/build_zip.py)
    readme = zf.read("skyshade/README.md").decode("utf-8")
    for ref in re.findall(r"\]\(([^)\s]+)\)", readme):
        ref = ref.split("#")[0]
        if ref.startswith("help/"):
            assert ref in files, f"README.md links {ref}, which is not in the zip"
            referenced.add(ref)
    unshown = files - pages - referenced
    assert not unshown, f"shipped but shown by no help page nor the README: {sorted(unshown)}"
    # the paper's single panels are linked from the trade-off page only: not shipped
    assert "help/images/fig7_a_diffuse.png" not in files


def test_tradeoff_page_is_rendered_html(plugin_zip):
    zf, files = shipped_help(plugin_zip)
    text = zf.read("skyshade/help/tradeoff.html").decode("utf-8")
    assert text.startswith("<!DOCTYPE html>")
    assert "<table>" in text and '<img src="images/tradeoff.png"' in text
    assert "<h1>" in text and "](" not in text and "\n| " not in text  # no raw Markdown left
    assert 'href="tradeoff.html"' in zf.read("skyshade/help/horizon.html").decode("utf-8")
    assert 'href="tradeoff.md"' not in zf.read("skyshade/help/horizon.html").decode("utf-8")
