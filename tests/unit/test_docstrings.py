"""Docstrings of the public API (issue 11): numpydoc ``Parameters`` for every public function, public sources only.

Every module under ``src/trackdamage`` is imported. A *public* callable is a function (or the Python function
behind a numba dispatcher, ``.py_func``) or a class whose name does not start with ``_``, that is defined in the
module (``obj.__module__ == module.__name__``) and is listed in the module's ``__all__`` (or, when the module has
no ``__all__``, any public name of it); the public methods of a public class (defined in the class body itself)
count too. Each one that takes a parameter besides ``self``/``cls`` must have a numpydoc ``Parameters`` section
(a line ``Parameters`` followed by a ``----------`` line) naming every parameter of its signature, either on a
line of its own (``name : type``) or in a comma-separated group (``nx, ny : int``). A hand-written ``__init__`` is
documented in the class docstring, so the class docstring's ``Parameters`` section is checked against it.

A command-line command (every parameter a ``typer.Option``/``typer.Argument``) is the one exception: typer prints its
docstring as the command's ``--help``, so its parameters are documented where the user reads them, in each option's
``help=`` text, and that is what is checked for it.

The second test reads every source file: no docstring or comment may point at unshipped notes or at a path
outside the repository.
"""

from __future__ import annotations

import importlib
import inspect
import pkgutil
import re
from pathlib import Path

import pytest

import trackdamage

SRC = Path(trackdamage.__file__).resolve().parent

#: callables exempt from the Parameters check, each with the reason. Keep it short. Empty: every public callable
#: (command-line commands by their ``help=`` texts, see the module docstring) is checked.
ALLOWED: dict[str, str] = {}

PENDING: set = set()  # (the kriging split landed with its docstrings: nothing pending)

#: names of methods never checked: Python's own protocol methods have a fixed, documented meaning
DUNDER_SKIP = re.compile(r"^__\w+__$")


def all_modules() -> list:
    """Every module of the package, imported."""
    mods = [trackdamage]
    for info in pkgutil.walk_packages(trackdamage.__path__, prefix="trackdamage."):
        if any(part.startswith("_") for part in info.name.split(".")):
            continue  # a private module (e.g. ``damage._checks``) is no public API
        mods.append(importlib.import_module(info.name))
    return mods


def public_names(module) -> list[str]:
    """The module's ``__all__``, or every name not starting with ``_`` when it has none."""
    names = getattr(module, "__all__", None)
    if names is None:
        names = [n for n in vars(module) if not n.startswith("_")]
    return list(names)


def python_function(obj):
    """The plain Python function behind ``obj`` (a function, a numba dispatcher, a static/class method, a
    ``functools`` wrapper such as ``lru_cache``) or None."""
    if isinstance(obj, (staticmethod, classmethod)):
        obj = obj.__func__
    if callable(obj) and hasattr(obj, "__wrapped__"):
        obj = inspect.unwrap(obj)
    if hasattr(obj, "py_func") and inspect.isfunction(obj.py_func):
        return obj.py_func
    if inspect.isfunction(obj):
        return obj
    return None


def own_parameters(func) -> list[str]:
    """The names of ``func``'s parameters, ``self``/``cls`` of a method left out, ``*``/``**`` kept."""
    out = []
    for i, p in enumerate(inspect.signature(func).parameters.values()):
        if i == 0 and p.name in ("self", "cls"):
            continue
        prefix = {p.VAR_POSITIONAL: "*", p.VAR_KEYWORD: "**"}.get(p.kind, "")
        out.append(prefix + p.name)
    return out


def parameters_section(doc: str | None) -> list[str] | None:
    """The names the numpydoc ``Parameters`` section of ``doc`` documents, or None when it has none."""
    if not doc:
        return None
    lines = inspect.cleandoc(doc).splitlines()
    for i in range(len(lines) - 1):
        if lines[i].strip() == "Parameters" and set(lines[i + 1].strip()) == {"-"}:
            break
    else:
        return None
    indent = len(lines[i]) - len(lines[i].lstrip())
    names = []
    for j in range(i + 2, len(lines)):
        line = lines[j]
        if j + 1 < len(lines) and line.strip() and set(lines[j + 1].strip()) == {"-"}:
            break  # the next section's header
        if not line.strip() or len(line) - len(line.lstrip()) != indent:
            continue  # a description line
        head = line.strip().split(" :")[0]
        names.extend(n.strip().lstrip("*") for n in head.split(","))
    return names


def callables() -> list[tuple[str, object, object]]:
    """(qualified name, function whose signature is checked, docstring holder) for every public callable."""
    out = []
    seen = set()
    for module in all_modules():
        for name in public_names(module):
            obj = getattr(module, name, None)
            if obj is None or getattr(obj, "__module__", None) != module.__name__ or name.startswith("_"):
                continue
            qual = f"{module.__name__}.{name}"
            if qual in seen:
                continue
            seen.add(qual)
            func = python_function(obj)
            if func is not None:
                out.append((qual, func, func))
            elif inspect.isclass(obj):
                for meth_name, meth in vars(obj).items():
                    if meth_name == "__init__":
                        func = python_function(meth)
                        if func is not None and func.__code__.co_filename == inspect.getsourcefile(obj):
                            out.append((f"{qual}.__init__", func, obj))  # documented in the class docstring
                        continue
                    if meth_name.startswith("_") or DUNDER_SKIP.match(meth_name):
                        continue
                    func = python_function(meth)
                    if func is not None:
                        out.append((f"{qual}.{meth_name}", func, func))
    return out


CALLABLES = [c for c in callables() if own_parameters(c[1])]


def test_the_walk_finds_the_public_api():
    names = {c[0] for c in CALLABLES}
    # a plain function, a method, a hand-written __init__ and the Python function behind a jitted kernel
    for expected in ("trackdamage.contact.hertz.hertz_contact", "trackdamage.campaign.store.RunStore.write",
                     "trackdamage.campaign.store.RunStore.__init__", "trackdamage.contact.fastsim.fastsim",
                     "trackdamage.contact.tables.contact_table", "trackdamage.cli.cmd_simulate.simulate"):
        assert expected in names
    assert typer_command(dict((c[0], c[1]) for c in CALLABLES)["trackdamage.cli.cmd_simulate.simulate"])
    assert not [n for n in ALLOWED if n not in names], "an allow-list entry names no public callable"
    assert not [n for n in PENDING if n not in names], "a PENDING entry names no public callable: remove it"


def test_parameters_section_parser():
    doc = """Summary.

    Parameters
    ----------
    nx, ny : int
        Grid sizes [1].
    speed : float
        Speed [m/s], not a name: the entry below is a description line.
    **params
        Passed on.

    Returns
    -------
    out : float
    """
    assert parameters_section(doc) == ["nx", "ny", "speed", "params"]
    assert parameters_section("Summary.\n\nParameters: none.") is None


def typer_command(func) -> bool:
    """Whether every parameter of ``func`` is a typer option or argument (a command-line command)."""
    from typer.models import ParameterInfo

    params = inspect.signature(func).parameters.values()
    return bool(params) and all(isinstance(p.default, ParameterInfo) for p in params)


@pytest.mark.parametrize(("qual", "func", "holder"), [
    pytest.param(*c, marks=pytest.mark.xfail(strict=True, reason="kriging.py split pending (issue 11)"))
    if c[0] in PENDING else c for c in CALLABLES], ids=[c[0] for c in CALLABLES])
def test_parameters_section_names_every_parameter(qual, func, holder):
    if qual in ALLOWED:
        pytest.skip(ALLOWED[qual])
    if typer_command(func):
        undocumented = [p.name for p in inspect.signature(func).parameters.values() if not p.default.help]
        assert not undocumented, f"{qual}: command-line parameters without help=: {undocumented}"
        return
    documented = parameters_section(holder.__doc__)
    assert documented is not None, f"{qual}: no numpydoc 'Parameters' section"
    missing = [p for p in own_parameters(func) if p.lstrip("*") not in documented]
    assert not missing, f"{qual}: parameters not documented: {missing}"


FORBIDDEN = (
    re.compile(r"physics[ -]notes", re.IGNORECASE),
    re.compile(r"\.\./shared"),
    re.compile(r"(?<![\w.~])(/home/|/work/|/tmp/|/Users/|/mnt/|/root/|/opt/|[A-Z]:\\)"),
)


@pytest.mark.parametrize("path", sorted(SRC.rglob("*.py")), ids=lambda p: str(p.relative_to(SRC)))
def test_no_reference_to_unshipped_notes_or_outside_paths(path):
    text = path.read_text(encoding="utf-8")
    for pattern in FORBIDDEN:
        hit = pattern.search(text)
        assert hit is None, f"{path.relative_to(SRC)}: mentions {hit.group(0)!r}"
