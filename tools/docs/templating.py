"""The Jinja2 environment the families render their templates with: the family's own
templates/ folder first, then the shared one beside this file. The pages are Markdown,
so nothing is escaped; a name a template uses and the values lack is an error, not an
empty string; a block tag's own line leaves no blank line behind."""

from __future__ import annotations

from pathlib import Path

import jinja2

SHARED = Path(__file__).parent / "templates"


def fmt(value: float, spec: str) -> str:
    """`value` as Python's format(value, spec) gives it: {{ x|fmt("+.1f") }}."""
    return format(value, spec)


def sentence(text: str) -> str:
    """`text` with its first letter a capital, the rest as it is (Jinja2's capitalize
    lowers the rest)."""
    return text[:1].upper() + text[1:]


def environment(package_file: str) -> jinja2.Environment:
    """The environment of the family whose module is `package_file` (its __file__)."""
    here = Path(package_file).parent / "templates"
    env = jinja2.Environment(loader=jinja2.FileSystemLoader([here, SHARED]),
                             undefined=jinja2.StrictUndefined, keep_trailing_newline=True,
                             trim_blocks=True, lstrip_blocks=True, autoescape=False)
    env.filters["fmt"] = fmt
    env.filters["sentence"] = sentence
    return env
