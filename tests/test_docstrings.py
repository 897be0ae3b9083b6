"""Every public function and class of both packages is documented (after
python-control's ``tests/docstrings_test.py``), and every module declares ``__all__``."""

import importlib
import inspect
import pkgutil

import pytest

import lemmas
import pptnc_proof

PACKAGES = (lemmas, pptnc_proof)


def _modules():
    """All importable modules of the two packages."""
    names = []
    for package in PACKAGES:
        names.append(package.__name__)
        for info in pkgutil.walk_packages(package.__path__, package.__name__ + "."):
            names.append(info.name)
    return sorted(set(names))


MODULES = _modules()


@pytest.mark.parametrize("module_name", MODULES)
def test_module_declares_all_and_docstring(module_name):
    """Each module has a docstring and an ``__all__`` listing names it defines."""
    module = importlib.import_module(module_name)
    assert module.__doc__ and module.__doc__.strip(), f"{module_name} has no docstring"
    assert hasattr(module, "__all__"), f"{module_name} has no __all__"
    for name in module.__all__:
        assert hasattr(module, name), f"{module_name}.__all__ names missing {name!r}"


@pytest.mark.parametrize("module_name", MODULES)
def test_public_callables_are_documented(module_name):
    """Each public function/class in ``__all__`` has a docstring; functions with
    parameters document them in a numpydoc ``Parameters`` section, except typer
    commands, whose every option must carry a ``help=`` text (shown by ``--help``)."""
    module = importlib.import_module(module_name)
    for name in getattr(module, "__all__", []):
        obj = getattr(module, name)
        if not (inspect.isfunction(obj) or inspect.isclass(obj)):
            continue
        if getattr(obj, "__module__", module_name) != module_name:
            continue  # documented where it is defined
        doc = inspect.getdoc(obj)
        assert doc, f"{module_name}.{name} has no docstring"
        if inspect.isfunction(obj):
            params = [p for p in inspect.signature(obj).parameters.values()
                      if p.kind not in (p.VAR_KEYWORD, p.VAR_POSITIONAL)]
            if params and _is_cli_command(params):
                for param in params:
                    assert _cli_help(param), f"{module_name}.{name}: option {param.name!r} has no help text"
            elif params:
                assert "Parameters" in doc, f"{module_name}.{name} does not document its parameters"


def _typer_info(param):
    """The typer Option/Argument declaration of a parameter, if any."""
    import typer.models

    candidates = [param.default] + list(getattr(param.annotation, "__metadata__", ()))
    for candidate in candidates:
        if isinstance(candidate, typer.models.ParameterInfo):
            return candidate
    return None


def _is_cli_command(params):
    """A typer command: every parameter is declared with typer.Option/Argument."""
    return all(_typer_info(param) is not None for param in params)


def _cli_help(param):
    """The ``help=`` text of a typer parameter (its documentation in ``--help``)."""
    info = _typer_info(param)
    return bool(info is not None and info.help and info.help.strip())


def _numpydoc_parameters(doc):
    """The names a numpydoc ``Parameters`` section documents (``a, b : float`` documents both), or None."""
    import re

    found = re.search(r"^Parameters\n-+\n(.*?)(?=^\S[^\n]*\n-{3,}\n|\Z)", doc, re.S | re.M)
    if found is None:
        return None
    names = set()
    for line in found.group(1).splitlines():
        if line and not line.startswith(" "):
            names |= {part.strip().lstrip("*") for part in line.split(" : ")[0].split(",")}
    return names


def _returns_a_value(func):
    """True when the function's own body (not a nested def) has ``return <value>``."""
    import ast
    import textwrap

    try:
        tree = ast.parse(textwrap.dedent(inspect.getsource(func)))
    except (OSError, TypeError, SyntaxError):
        return False
    stack = list(tree.body[0].body)
    while stack:
        node = stack.pop()
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef, ast.Lambda)):
            continue
        if isinstance(node, ast.Return) and node.value is not None and not (
                isinstance(node.value, ast.Constant) and node.value.value is None):
            return True
        stack.extend(ast.iter_child_nodes(node))
    return False


@pytest.mark.parametrize("module_name", MODULES)
def test_public_functions_have_full_numpydoc(module_name):
    """Full numpydoc for public functions: every parameter named in ``Parameters`` (``*args``/``**kwargs``
    by their names), and a ``Returns`` (or ``Yields``) section when the function returns a value. Typer
    commands are documented by their options' ``help=`` texts instead (checked above)."""
    import re

    module = importlib.import_module(module_name)
    for name in getattr(module, "__all__", []):
        obj = getattr(module, name)
        if not inspect.isfunction(obj) or getattr(obj, "__module__", module_name) != module_name:
            continue
        params = list(inspect.signature(obj).parameters.values())
        if params and _is_cli_command([p for p in params if p.kind not in (p.VAR_KEYWORD, p.VAR_POSITIONAL)]):
            continue
        doc = inspect.getdoc(obj) or ""
        documented = _numpydoc_parameters(doc)
        if params:
            assert documented is not None, f"{module_name}.{name} has no Parameters section"
            missing = [p.name for p in params if p.name not in documented]
            assert not missing, f"{module_name}.{name}: parameters {missing} are not documented"
        if _returns_a_value(inspect.unwrap(obj)):
            assert re.search(r"^(Returns|Yields)\n-+", doc, re.M), f"{module_name}.{name} has no Returns section"


def test_the_numpydoc_rule_has_teeth():
    """The parser sees a missing parameter and a missing Returns section."""
    def documented(a, b):
        """Do it.

        Parameters
        ----------
        a, b : int

        Returns
        -------
        int
        """
        return a + b

    def half(a, b):
        """Do it.

        Parameters
        ----------
        a : int
        """
        return a

    assert _numpydoc_parameters(inspect.getdoc(documented)) == {"a", "b"}
    assert _numpydoc_parameters(inspect.getdoc(half)) == {"a"}
    assert _returns_a_value(half) and not _returns_a_value(test_the_numpydoc_rule_has_teeth)
