"""The native JSON scenario format."""

from __future__ import annotations

import json
import os
from pathlib import Path

from ..errors import InvalidInputError
from ..scenario import Scenario
from .atomic import write_atomic

__all__ = ["read_scenario", "write_scenario", "parse_json", "read_text"]


def parse_json(text: str, what: str) -> object:
    """Decode JSON text, turning every decoding problem into an InvalidInputError.

    Parameters
    ----------
    text : str
        The file's content.
    what : str
        The file's name, for messages.

    Returns
    -------
    object
        The decoded value.
    """
    try:
        # NaN and Infinity are not JSON; refuse them rather than plan with them.
        return json.loads(text, parse_constant=_reject_constant)
    except json.JSONDecodeError as exc:
        raise InvalidInputError(
            f"{what}: not valid JSON ({exc.msg} at line {exc.lineno})") from None
    except InvalidInputError as exc:  # a NaN or Infinity constant
        raise InvalidInputError(f"{what}: {exc}") from None
    except ValueError as exc:  # an integer longer than Python converts (4,300 digits)
        raise InvalidInputError(
            f"{what}: a number igpath cannot read ({str(exc)[:80]})") from None
    except RecursionError:
        raise InvalidInputError(f"{what}: JSON nested too deeply") from None


def _reject_constant(name: str) -> float:
    raise InvalidInputError(f"JSON constant {name} is not a number igpath accepts")


def read_text(path: str | os.PathLike[str]) -> str:
    """Read a text file, turning I/O and decoding errors into InvalidInputError."""
    try:
        return Path(path).read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InvalidInputError(f"{path}: no such file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise InvalidInputError(f"{path}: cannot be read ({exc})") from None


def read_scenario(path: str | os.PathLike[str]) -> Scenario:
    """Read a JSON scenario file.

    Parameters
    ----------
    path : path-like
        The file.

    Returns
    -------
    Scenario

    Raises
    ------
    InvalidInputError
        If the file is missing, not JSON, or not a valid scenario; the message names the file.
    """
    data = parse_json(read_text(path), str(path))
    try:
        return Scenario.from_dict(data)
    except InvalidInputError as exc:
        raise InvalidInputError(f"{path}: {exc}") from None


def write_scenario(scenario: Scenario, path: str | os.PathLike[str]) -> None:
    """Write a scenario as JSON (atomically).

    Parameters
    ----------
    scenario : Scenario
        The scenario.
    path : path-like
        Destination.
    """
    write_atomic(path, json.dumps(scenario.to_dict(), indent=1) + "\n")
