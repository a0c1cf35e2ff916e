"""The package's imports, read from the source (ast, nothing imported): no circle among the
leadercells modules, counting the imports inside functions as well as those at the top (an import
moved into a function to dodge a circle still closes it), and no private name (``_name``) taken
from another module, by ``from X import _name`` or by ``X._name`` on an imported module."""

from __future__ import annotations

import ast
from pathlib import Path

SRC = next(p for p in Path(__file__).resolve().parents if (p / "pyproject.toml").is_file()) / "src"
PACKAGE = "leadercells"


def module_files(src: Path = SRC) -> dict[str, Path]:
    """module name -> file, every module of the package (a package is its __init__.py)."""
    out = {}
    for path in sorted((src / PACKAGE).rglob("*.py")):
        parts = list(path.relative_to(src).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = path
    return out


def _is_package(name: str, modules: dict[str, Path]) -> bool:
    return modules[name].name == "__init__.py"


def imports_of(name: str, tree: ast.AST, modules: dict[str, Path]):
    """(node, target module, imported names or None) for each import of a package module anywhere
    in the tree; `from X import n` also names X.n where that is a module."""
    base = name.split(".") if _is_package(name, modules) else name.split(".")[:-1]
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.split(".")[0] == PACKAGE:
                    yield node, alias.name, None
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                head = base[: len(base) - (node.level - 1)]
                target = ".".join(head + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            if target.split(".")[0] != PACKAGE:
                continue
            yield node, target, [a.name for a in node.names]


def import_graph(src: Path = SRC) -> dict[str, set[str]]:
    """module -> the package modules it imports (at the top or inside a function)."""
    modules = module_files(src)
    graph: dict[str, set[str]] = {m: set() for m in modules}
    for name, path in modules.items():
        for _, target, names in imports_of(name, ast.parse(path.read_text()), modules):
            subs = [f"{target}.{n}" for n in names or [] if f"{target}.{n}" in modules]
            graph[name].update(subs)
            # `from P import m` of a module m alone needs P's own code no more than any other
            # import below P does (P is imported first either way): no arrow to P then
            if target in modules and (names is None or len(subs) < len(names)):
                graph[name].add(target)
        graph[name].discard(name)
    return graph


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan), each sorted."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    out = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def private_imports(src: Path = SRC) -> list[str]:
    """'file:line: module.name' for every private name one module takes from another."""
    modules = module_files(src)
    found = []
    for name, path in modules.items():
        tree = ast.parse(path.read_text())
        bound: dict[str, str] = {}       # local name -> the package module it is bound to
        for node, target, names in imports_of(name, tree, modules):
            if names is None:            # import leadercells.x.y [as z]
                for alias in node.names:
                    if alias.asname and alias.name in modules:
                        bound[alias.asname] = alias.name
                continue
            for alias in node.names:
                n = alias.name
                if f"{target}.{n}" in modules:
                    bound[alias.asname or n] = f"{target}.{n}"
                elif n.startswith("_") and not n.startswith("__") and target != name:
                    found.append(f"{path.relative_to(src)}:{node.lineno}: {target}.{n}")
        for node in ast.walk(tree):
            if (isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name)
                    and node.value.id in bound and node.attr.startswith("_")
                    and not node.attr.startswith("__") and bound[node.value.id] != name):
                found.append(f"{path.relative_to(src)}:{node.lineno}: "
                             f"{bound[node.value.id]}.{node.attr}")
    return found


def test_no_circle_of_imports_among_the_package_modules():
    assert cycles(import_graph()) == []


def test_no_private_name_is_imported_across_modules():
    assert private_imports() == []


def _tree(tmp_path: Path, files: dict[str, str]) -> Path:
    for rel, text in files.items():
        p = tmp_path / PACKAGE / rel
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(text)
    return tmp_path


def test_a_circle_closed_inside_a_function_is_found(tmp_path):
    src = _tree(tmp_path, {
        "__init__.py": "",
        "sub/__init__.py": "",
        "sub/a.py": "from .b import f\n",
        "sub/b.py": "def f():\n    from ..c import g\n    return g\n",
        "c.py": "import leadercells.sub.a\n",
        "d.py": "from .sub import a\n",            # into the circle, not part of it
        "sub/e.py": "from .. import sub\nfrom . import a\n",   # a package and a module
    })
    assert cycles(import_graph(src)) == [["leadercells.c", "leadercells.sub.a", "leadercells.sub.b"]]
    assert import_graph(src)["leadercells.d"] == {"leadercells.sub.a"}
    assert import_graph(src)["leadercells.sub.e"] == {"leadercells.sub", "leadercells.sub.a"}


def test_private_names_across_modules_are_found_and_own_or_aliased_ones_are_not(tmp_path):
    src = _tree(tmp_path, {
        "__init__.py": "",
        "a.py": "def _h():\n    pass\n\n\ndef k():\n    pass\n",
        "b.py": "from .a import _h, k as _k\n",
        "c.py": "from . import a\n\n\ndef f():\n    return a._h, a.k\n",
        "d.py": "import leadercells.a as m\nfrom .version import __version__\n\nm._h()\n",
        "e.py": "def _x():\n    pass\n\n\nclass C:\n    def f(self):\n        return self._y\n",
    })
    assert private_imports(src) == ["leadercells/b.py:1: leadercells.a._h",
                                    "leadercells/c.py:5: leadercells.a._h",
                                    "leadercells/d.py:4: leadercells.a._h"]
