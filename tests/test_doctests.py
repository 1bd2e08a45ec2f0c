"""Run the Examples in every igpath module's docstrings."""

import doctest
import importlib
import pkgutil

import pytest

import igpath

MODULES = sorted(
    name for _, name, _ in pkgutil.walk_packages(igpath.__path__, prefix="igpath.")
    if name != "igpath.__main__"
)


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name):
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.NORMALIZE_WHITESPACE)
    assert result.failed == 0, f"{result.failed} of {result.attempted} examples failed in {name}"


def test_there_are_examples():
    finder = doctest.DocTestFinder()
    total = sum(
        len(t.examples) for name in MODULES for t in finder.find(importlib.import_module(name))
    )
    assert total >= 10
