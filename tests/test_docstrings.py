"""Words that stay true: what the docstrings, comments, help text and test names of the package,
the tests, the experiments and the benchmark scripts name exists, and none of them names an issue,
a commit or a date (those belong to the history; figures to docs/results.md and benchmarks/README.md).

Read from the source (ast and tokenize), nothing simulated:

* every dotted path ``weld_robot.x.y`` (or ``weld_robot.x.y.Name``, ``...Name.attr``) imports and
  has that attribute, and so does every Sphinx role (``:func:``, ``:class:``, ``:mod:``, ...) in a
  docstring of the package, looked up as Sphinx does: in its module, its class, then (a name the
  module does not import) among the package's top-level definitions;
* every repository path (``models/...``, ``docs/...``, ``tests/...``, ``benchmarks/...``,
  ``experiments/...``, ``weld_robot/...``, ``diagrams/...``) and every top-level ``NAME.md`` exists;
* the same two for the documents (README.md, docs/paper.md, docs/results.md, models/README.md,
  benchmarks/README.md) and the comments of the YAML files in models/ and tests/data/;
* no docstring, comment, help text or test name says "issue 19", "#19", "commit 1a2b3c4", another
  hash or a date.
"""
from __future__ import annotations

import ast
import dataclasses
import importlib
import inspect
import io
import re
import tokenize
from functools import lru_cache
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
FILES = sorted(p for p in [*(ROOT / "weld_robot").rglob("*.py"), *(ROOT / "tests").rglob("*.py"),
                            *(ROOT / "experiments").glob("*.py"), *(ROOT / "benchmarks").glob("*.py")]
               if p != Path(__file__).resolve())          # this file's docstring shows the patterns
HELP_KEYWORDS = ("help", "description", "epilog", "usage")
#: the prose whose module and file paths are held too
DOCUMENTS = [ROOT / "README.md", ROOT / "docs" / "architecture.md", ROOT / "docs" / "paper.md", ROOT / "docs" / "results.md",
             ROOT / "models" / "README.md", ROOT / "benchmarks" / "README.md"]
YAML_FILES = sorted([*(ROOT / "models").glob("*.yaml"), *(ROOT / "tests" / "data").glob("*.yaml")])

DOTTED = re.compile(r"(?<![\w./])weld_robot(?:\.[A-Za-z_]\w*)+")
FILE_SUFFIXES = {"sdf", "urdf", "yaml", "py", "md", "json", "csv", "png", "html", "npz"}   # weld_robot.sdf: a file
ROLE = re.compile(r":(?:func|meth|class|mod|data|attr|obj|exc):`~?([.\w]+)`")
REPO_PATH = re.compile(r"(?<![\w/.-])(?:models|docs|tests|benchmarks|experiments|weld_robot|diagrams)/[^\s`'\"(),;:]*")
TOP_MARKDOWN = re.compile(r"(?<![\w/.-])[A-Z][A-Z_]*\.md\b")
HISTORY = {
    "an issue number": re.compile(r"(?<![a-z])(?:issues?|pull requests?|PRs?)[ _]?#?\d+|(?<![\w&#])#\d+\b", re.IGNORECASE),
    "a commit": re.compile(r"\bcommit [0-9a-f]{7,40}\b|\b(?=[0-9a-f]*[a-f])(?=[0-9a-f]*\d)[0-9a-f]{7,40}\b"),
    "a date": re.compile(r"\b(?:19|20)\d\d-[01]\d-[0-3]\d\b"),
}


@dataclasses.dataclass(frozen=True)
class Words:
    """A docstring, a comment, a help text or a test name (``kind``), where it is, and the classes
    it sits in (``scope``, outermost first; a class's own docstring included)."""
    path: Path
    line: int
    kind: str
    text: str
    scope: tuple[str, ...] = ()

    def __str__(self) -> str:
        return f"{self.path.relative_to(ROOT)}:{self.line} ({self.kind})"


def _walk(node: ast.AST, path: Path, scope: tuple[str, ...], out: list[Words]) -> None:
    if isinstance(node, ast.ClassDef):
        scope = scope + (node.name,)
    if isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)):
        doc = ast.get_docstring(node, clean=False)
        if doc is not None:
            out.append(Words(path, node.body[0].lineno, "docstring", doc, scope))
        if isinstance(node, ast.FunctionDef) and node.name.startswith("test_") and "tests" in path.parts:
            out.append(Words(path, node.lineno, "test name", node.name))
    if isinstance(node, ast.Call):
        out += [Words(path, c.lineno, "help text", c.value) for kw in node.keywords if kw.arg in HELP_KEYWORDS
                for c in ast.walk(kw.value) if isinstance(c, ast.Constant) and isinstance(c.value, str)]
    for child in ast.iter_child_nodes(node):
        _walk(child, path, scope, out)


def words_of(path: Path) -> list[Words]:
    """The docstrings, comments, help texts (argparse's help=, description=, ...) and, under tests/,
    test function names of one file."""
    src = path.read_text()
    out: list[Words] = []
    _walk(ast.parse(src), path, (), out)
    out += [Words(path, tok.start[0], "comment", tok.string)
            for tok in tokenize.generate_tokens(io.StringIO(src).readline) if tok.type == tokenize.COMMENT]
    return out


@lru_cache(maxsize=None)
def all_words() -> tuple[Words, ...]:
    return tuple(w for path in FILES for w in words_of(path))


def module_name(path: Path) -> str | None:
    """weld_robot's dotted module name of a file in it, else None."""
    rel = path.relative_to(ROOT)
    if rel.parts[0] != "weld_robot":
        return None
    parts = list(rel.with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


@lru_cache(maxsize=None)
def top_level_definitions() -> dict[str, str]:
    """Every class, function and module-level name the package defines -> its module (the last
    module to define it)."""
    index = {}
    for path in FILES:
        module = module_name(path)
        if module is None:
            continue
        for node in ast.parse(path.read_text()).body:
            names = ([node.name] if isinstance(node, (ast.ClassDef, ast.FunctionDef)) else
                     [t.id for t in getattr(node, "targets", [getattr(node, "target", None)]) if isinstance(t, ast.Name)]
                     if isinstance(node, (ast.Assign, ast.AnnAssign)) else [])
            index.update(dict.fromkeys(names, module))
    return index


def instance_attributes(cls: type) -> set[str]:
    """The ``self.x = ...`` attributes a class's own methods set."""
    try:
        tree = ast.parse(inspect.getsource(cls).strip() if cls.__module__.startswith("weld_robot") else "")
    except (OSError, TypeError, SyntaxError):
        return set()
    return {t.attr for node in ast.walk(tree) for t in getattr(node, "targets", [getattr(node, "target", None)])
            if isinstance(t, ast.Attribute) and isinstance(t.value, ast.Name) and t.value.id == "self"}


def has(obj, attr: str) -> bool:
    """``obj.attr`` exists: an attribute or, for a class, a field, an annotated or an instance
    attribute."""
    if hasattr(obj, attr):
        return True
    if not isinstance(obj, type):
        return False
    if dataclasses.is_dataclass(obj) and attr in {f.name for f in dataclasses.fields(obj)}:
        return True
    return any(attr in getattr(k, "__annotations__", {}) or attr in instance_attributes(k) for k in obj.__mro__)


def _import_longest(parts: list[str]):
    """(the longest importable module of the dotted ``parts``, how many parts it took), or None."""
    for i in range(len(parts), 0, -1):
        name = ".".join(parts[:i])
        try:
            return importlib.import_module(name), i
        except ModuleNotFoundError as err:
            if err.name is None or not (name == err.name or name.startswith(err.name + ".")):
                raise                           # a module that imports something missing
    return None


def missing(dotted: str, start=None) -> str | None:
    """Why ``dotted`` does not resolve, None when it does: from the object ``start`` (its first
    part an attribute of it) or else from the longest importable module prefix."""
    parts = dotted.split(".")
    if start is not None:
        obj, i = start, 0
    elif (found := _import_longest(parts)) is not None:
        obj, i = found
    else:
        return f"no module {parts[0]!r}"
    for k in range(i, len(parts)):
        if not has(obj, parts[k]):
            return f"{'.'.join(parts[:k]) or type(obj).__name__} has no {parts[k]!r}"
        obj = getattr(obj, parts[k], None)
    return None


def role_missing(target: str, module: str, scope: tuple[str, ...]) -> str | None:
    """Why a Sphinx role's target does not resolve from ``module`` and the classes ``scope``."""
    if target.startswith("weld_robot."):
        return missing(target)
    if target.startswith("."):
        package = module if (ROOT / Path(*module.split("."))).is_dir() else module.rpartition(".")[0]
        return missing(package + target)
    namespace = importlib.import_module(module)
    first = target.split(".")[0]
    classes = []
    for name in scope:                                   # the enclosing classes, innermost last
        classes.append(getattr(classes[-1] if classes else namespace, name, None))
    for holder in [*reversed([c for c in classes if c is not None]), namespace]:
        if has(holder, first):
            return missing(target, holder)
    if first in top_level_definitions():
        return missing(target, importlib.import_module(top_level_definitions()[first]))
    return f"{first!r} is neither in {module}, its classes, nor defined in the package"


def yaml_comments(path: Path) -> list[Words]:
    """The comments of a YAML file (from a ``#`` at a line's start or after a blank)."""
    return [Words(path, k, "comment", m.group(1)) for k, line in enumerate(path.read_text().splitlines(), 1)
            if (m := re.search(r"(?:^|\s)#(.*)", line))]


def documents() -> list[Words]:
    """The documents' text and the YAML files' comments, where module and file paths are held too."""
    return [*(Words(path, 1, "document", path.read_text()) for path in DOCUMENTS),
            *(w for path in YAML_FILES for w in yaml_comments(path))]


def unresolved_paths(words) -> list[str]:
    """Dotted weld_robot paths that do not resolve, in ``words``."""
    return [f"{w}: {name}: {why}" for w in words for name in sorted(set(DOTTED.findall(w.text)))
            if name.rpartition(".")[2] not in FILE_SUFFIXES and (why := missing(name))]


def missing_files(words) -> list[str]:
    """Repository paths and top-level NAME.md that do not exist, in ``words``."""
    bad = []
    for w in words:
        for found in REPO_PATH.findall(w.text):
            path = found.rstrip(".,;:/")
            if any(c in path for c in "*<>{}[]") or "..." in path:
                continue                      # a pattern (experiments/*.py), not a path
            if not (ROOT / path).exists():
                bad.append(f"{w}: {path}")
        bad += [f"{w}: {name}" for name in TOP_MARKDOWN.findall(w.text) if not (ROOT / name).exists()]
    return bad


def test_every_dotted_module_path_resolves():
    bad = unresolved_paths(all_words())
    assert not bad, "\n".join(bad)


def test_every_sphinx_role_in_the_package_resolves():
    bad = [f"{w}: {target}: {why}" for w in all_words() if w.kind == "docstring" and (module := module_name(w.path))
           for target in sorted(set(ROLE.findall(w.text))) if (why := role_missing(target, module, w.scope))]
    assert not bad, "\n".join(bad)


def test_every_repository_path_exists():
    bad = missing_files(all_words())
    assert not bad, "\n".join(bad)


def test_the_documents_and_model_files_name_what_exists():
    """The documents (DOCUMENTS) and the YAML files' comments: their weld_robot paths resolve and
    their repository paths exist (figures and history are theirs to keep)."""
    bad = unresolved_paths(documents()) + missing_files(documents())
    assert not bad, "\n".join(bad)


@pytest.mark.parametrize("what", list(HISTORY))
def test_no_words_name_the_history(what):
    bad = [f"{w}: {m.group(0)!r}" for w in all_words() for m in HISTORY[what].finditer(w.text)]
    assert not bad, "\n".join(bad)
