"""The package's layout, read from the sources (ast; nothing is imported, no QGIS needed).

* No import cycle among the package's modules, imports inside functions counted too: a
  function-level import hides a cycle from Python, not from the reader, and a module that
  needs another's name should not be needed by it.
* No private name (a leading underscore, not a dunder) imported from another module of the
  package (``from .m import _x``, ``m._x`` on an imported module), and no private module
  (``core.kernels.horizon_entry``) imported from outside the package that holds it: what another
  module needs is a public interface, or it belongs in that module.
* No module over 600 lines.

Production modules are the root's ``*.py``, ``algorithms/`` and ``core/`` with its
subfolders; ``tests/`` and ``scripts/`` are programs and are not read.
"""
import ast
import pathlib
import sys

import pytest

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from _pkg import PACKAGE, ROOT  # noqa: E402

MAX_LINES = 600

# Over MAX_LINES today, being split on their own branches; their items are expected to fail
# until then.  None is left (issue #23 split core/skies.py and algorithms/common.py).  Do not
# add to this list: split a module that grows past it.
KNOWN_LONG = set()
# Imports that close a cycle today, being removed on their own branch; left out of
# test_no_import_cycle.  None is left (issue #23: the algorithms' icon comes from
# algorithms/plugin_info.py, not from the provider, which imports every algorithm).  Do not
# add to this list.
KNOWN_EDGES = set()


def production_files(root=ROOT):
    """The production modules' paths, relative to ``root``, sorted."""
    files = list(root.glob("*.py"))
    for folder in ("algorithms", "core"):
        files += (root / folder).rglob("*.py")
    return sorted(p.relative_to(root).as_posix() for p in files)


def module_name(relpath):
    """``core/kernels/lines.py`` -> ``skyshade.core.kernels.lines``; a package's
    ``__init__.py`` -> the package."""
    parts = [PACKAGE] + relpath[:-len(".py")].split("/")
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def is_private(name):
    return name.startswith("_") and not (name.startswith("__") and name.endswith("__"))


class Package:
    """The production modules' syntax trees and what each imports."""

    def __init__(self, root=ROOT):
        self.root = root
        self.files = {}                     # module name -> relative path
        self.trees = {}                     # module name -> ast.Module
        self.packages = set()               # module names that are packages
        for rel in production_files(root):
            name = module_name(rel)
            self.files[name] = rel
            self.trees[name] = ast.parse((root / rel).read_text(encoding="utf-8"), rel)
            if rel.endswith("__init__.py"):
                self.packages.add(name)

    def base(self, module, node):
        """The absolute module an ``ImportFrom`` names (None: outside the package)."""
        if node.level == 0:
            target = node.module or ""
        else:
            package = module if module in self.packages else module.rpartition(".")[0]
            parts = package.split(".")
            if node.level > 1:
                parts = parts[:-(node.level - 1)]
            target = ".".join(parts + ([node.module] if node.module else []))
        if target == PACKAGE or target.startswith(PACKAGE + "."):
            return target
        return None

    def imports(self, module):
        """``[(imported module, lineno, [names taken from it])]``, every import statement of
        ``module`` (in functions too); ``from p import m`` of a module ``m`` counts as
        importing ``p.m``.  Names are those read from the module (empty for a plain import or
        for a module taken from a package)."""
        found = []
        for node in ast.walk(self.trees[module]):
            if isinstance(node, ast.Import):
                for alias in node.names:
                    if alias.name == PACKAGE or alias.name.startswith(PACKAGE + "."):
                        found.append((alias.name, node.lineno, []))
            elif isinstance(node, ast.ImportFrom):
                base = self.base(module, node)
                if base is None:
                    continue
                names = []
                for alias in node.names:
                    sub = f"{base}.{alias.name}"
                    if sub in self.trees:
                        found.append((sub, node.lineno, []))
                    else:
                        names.append(alias.name)
                if names:
                    found.append((base, node.lineno, names))
        return found

    def module_aliases(self, module):
        """Local name -> package module, for the names ``module``'s imports bind to modules
        (``import skyshade.core.run.api`` binds ``skyshade`` to the root package)."""
        aliases = {}
        for node in ast.walk(self.trees[module]):
            if isinstance(node, ast.Import):
                for alias in node.names:
                    if alias.name in self.trees:
                        if alias.asname:
                            aliases[alias.asname] = alias.name
                        else:
                            top = alias.name.partition(".")[0]
                            aliases[top] = top
            elif isinstance(node, ast.ImportFrom):
                base = self.base(module, node)
                if base is None:
                    continue
                for alias in node.names:
                    sub = f"{base}.{alias.name}"
                    if sub in self.trees:
                        aliases[alias.asname or alias.name] = sub
        return aliases

    def graph(self, leave_out=()):
        """Module -> {imported module: first line}, the package's modules only, without the
        imports ``leave_out`` names ((importer, imported) relative paths)."""
        edges = {}
        for module in self.trees:
            out = edges.setdefault(module, {})
            for target, lineno, _names in self.imports(module):
                if target in self.trees and target != module and \
                        (self.files[module], self.files[target]) not in leave_out:
                    out.setdefault(target, lineno)
        return edges


def cycles(edges):
    """The strongly connected components of more than one module (Tarjan), each sorted."""
    index, low, stack, on_stack, found = {}, {}, [], set(), []
    counter = [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on_stack.add(v)
        for w in edges.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for v in sorted(edges):
        if v not in index:
            visit(v)
    return sorted(found)


def cycle_report(package, leave_out=()):
    """One line a cycle: its modules and the imports that close it (file:line)."""
    edges = package.graph(leave_out)
    lines = []
    for component in cycles(edges):
        inside = set(component)
        links = [f"{package.files[a]}:{line} -> {package.files[b]}"
                 for a in component for b, line in sorted(edges[a].items()) if b in inside]
        lines.append(" <-> ".join(package.files[m] for m in component)
                     + "  (" + "; ".join(links) + ")")
    return lines


def private_reach_ins(package):
    """``file:line: what`` for each private name or private module taken from another
    module of the package."""
    problems = []

    def private_module_outside(importer, target):
        """``target`` has a private component whose package does not hold ``importer``."""
        parts = target.split(".")
        for i, part in enumerate(parts):
            if is_private(part):
                owner = ".".join(parts[:i])
                if not (importer == owner or importer.startswith(owner + ".")):
                    return True
        return False

    for module, tree in package.trees.items():
        rel = package.files[module]
        for target, lineno, names in package.imports(module):
            if target != module and private_module_outside(module, target):
                problems.append(f"{rel}:{lineno}: imports private module {target}")
            for name in names:
                if is_private(name) and target != module:
                    problems.append(f"{rel}:{lineno}: imports {name} from {target}")
        aliases = package.module_aliases(module)
        for node in ast.walk(tree):
            if not isinstance(node, ast.Attribute) or not is_private(node.attr):
                continue
            chain, value = [], node.value
            while isinstance(value, ast.Attribute):
                chain.append(value.attr)
                value = value.value
            if not isinstance(value, ast.Name) or value.id not in aliases:
                continue
            dotted = ".".join([aliases[value.id]] + chain[::-1])
            if dotted in package.trees and dotted != module:
                problems.append(f"{rel}:{node.lineno}: reads {dotted}.{node.attr}")
            elif f"{dotted}.{node.attr}" in package.trees \
                    and private_module_outside(module, f"{dotted}.{node.attr}"):
                problems.append(f"{rel}:{node.lineno}: reads private module "
                                f"{dotted}.{node.attr}")
    return sorted(set(problems))


@pytest.fixture(scope="module")
def package():
    return Package()


def test_production_modules_found(package):
    """The reader sees the package (a wrong root would pass every check vacuously)."""
    for name in ("skyshade", "skyshade.cli", "skyshade.core.run.api", "skyshade.algorithms.base",
                 "skyshade.core.kernels.lines"):
        assert name in package.trees
    assert not any(rel.startswith(("tests/", "scripts/")) for rel in package.files.values())


def test_no_import_cycle(package):
    found = cycle_report(package, KNOWN_EDGES)
    assert not found, "import cycles among the package's modules:\n" + "\n".join(found)


def test_known_cycles_are_gone(package):
    found = cycle_report(package)
    assert not found, "import cycles among the package's modules:\n" + "\n".join(found)


def test_no_private_name_from_another_module(package):
    found = private_reach_ins(package)
    assert not found, "private names reached from another module:\n" + "\n".join(found)


@pytest.mark.parametrize("relpath", [
    pytest.param(rel, marks=pytest.mark.xfail(
        strict=False, reason=f"{rel} is over {MAX_LINES} lines, being split (issue #23)"))
    if rel in KNOWN_LONG else rel
    for rel in production_files()])
def test_module_length(relpath):
    lines = len((ROOT / relpath).read_text(encoding="utf-8").splitlines())
    assert lines <= MAX_LINES, f"{relpath} has {lines} lines (at most {MAX_LINES}): split it"


# The checks' own checks: each finds a violation planted in a scratch package.

def _scratch(tmp_path, files):
    for rel, text in files.items():
        path = tmp_path / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")
    for rel in ("__init__.py", "core/__init__.py", "algorithms/__init__.py"):
        if not (tmp_path / rel).exists():
            (tmp_path / rel).parent.mkdir(parents=True, exist_ok=True)
            (tmp_path / rel).write_text("", encoding="utf-8")
    return Package(tmp_path)


def test_cycle_check_finds_a_cycle_through_a_function_import(tmp_path):
    package = _scratch(tmp_path, {
        "core/a.py": "from .b import f\n",
        "core/b.py": "def f():\n    from . import a\n    return a\n",
        "core/c.py": "from skyshade.core import a\n",
        "cli.py": "from .core import c\n",
    })
    found = cycle_report(package)
    assert len(found) == 1 and "core/a.py <-> core/b.py" in found[0], found
    assert "core/b.py:2 -> core/a.py" in found[0]


def test_cycle_check_follows_absolute_and_parent_imports(tmp_path):
    package = _scratch(tmp_path, {
        "core/a.py": "import skyshade.algorithms.x\n",
        "algorithms/x.py": "def f():\n    from ..core.a import g\n",
    })
    assert len(cycle_report(package)) == 1


def test_private_check_finds_reach_ins(tmp_path):
    package = _scratch(tmp_path, {
        "core/_k.py": "def f(): pass\n_y = 1\n",
        "core/a.py": "from ._k import f\n_x = 1\n",          # a private module, own package
        "core/kernels/__init__.py": "",
        "core/kernels/z.py": "from .. import _k\n",          # a subpackage: still inside
        "core/b.py": "from .a import _x\n",
        "core/c.py": "from . import a\nv = a._x\nw = a.__name__\n",
        "core/d.py": "import skyshade.core.a\nv = skyshade.core.a._x\n",
        "cli.py": "from .core import _k\nfrom .core._k import f\n",
        "algorithms/e.py": "def g():\n    from ..core import _k as k\n",
    })
    found = private_reach_ins(package)
    assert found == [
        "algorithms/e.py:2: imports private module skyshade.core._k",
        "cli.py:1: imports private module skyshade.core._k",
        "cli.py:2: imports private module skyshade.core._k",
        "core/b.py:1: imports _x from skyshade.core.a",
        "core/c.py:2: reads skyshade.core.a._x",
        "core/d.py:2: reads skyshade.core.a._x",
    ], found


def test_pyproject_lists_every_package():
    """`pip install .` ships exactly the package folders of the plugin (a folder left out of
    pyproject.toml's list installs an API that fails on its first import)."""
    import tomllib
    listed = set(tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
                 ["packages"])
    folders = {PACKAGE + "".join("." + p for p in init.parent.relative_to(ROOT).parts)
               for init in ROOT.glob("core/**/__init__.py")} | {PACKAGE}
    assert folders <= listed, sorted(folders - listed)
    assert not listed - folders - {PACKAGE}, sorted(listed - folders)
