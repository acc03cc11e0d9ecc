"""The valid names an error message lists, the likeliest first."""

import difflib
from typing import Iterable


def closest_first(name: str, choices: Iterable[str]) -> list[str]:
    """`choices` with the names close to `name` first (difflib's ratio, the closest first), then
    the others in their given order."""
    choices = list(dict.fromkeys(choices))
    close = difflib.get_close_matches(name, choices, n=len(choices), cutoff=0.6)
    return close + [c for c in choices if c not in close]


def unknown(kind: str, name: str, choices: Iterable[str]) -> str:
    """The message of an unknown name: "unknown joint 'elbw'; joints: elbow, ...", closest first."""
    return f"unknown {kind} {name!r}; {kind}s: {', '.join(closest_first(name, choices))}"
