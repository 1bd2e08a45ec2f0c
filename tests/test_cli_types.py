"""The argparse argument types every subcommand shares."""

import argparse

import pytest

from igpath.cli_types import positive_int


def test_positive_int_takes_whole_numbers_from_one():
    assert positive_int("1") == 1 and positive_int("250") == 250


@pytest.mark.parametrize("text, message", [("0", "must be >= 1"), ("-3", "must be >= 1"),
                                           ("2.5", "expected a whole number"),
                                           ("x", "expected a whole number")])
def test_positive_int_names_what_is_wrong(text, message):
    with pytest.raises(argparse.ArgumentTypeError, match=message):
        positive_int(text)
