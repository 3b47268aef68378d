"""The marked blocks of a page: the sections of docs/validation.md (and of
docs/closed-loop.md) that a family other than the page's own writes. Each sits between
markers naming it and the family that writes it; a family replaces its own block, and the validation
family keeps every block when it renders the page again, so that no family's section is
lost to another's run. Blocks follow the page's own sections, in ORDER."""

from __future__ import annotations

import re

from tools.docs.templating import environment

ORDER = ("bergh-tijdeman", "orifice-laws", "ablation")
_BLOCK = re.compile(r"<!-- begin: (?P<name>[\w-]+) .*? -->\n.*?<!-- end: (?P=name) -->\n",
                    re.DOTALL)
_MARKED = environment(__file__).get_template("block.md.j2")


def blocks(text: str) -> dict[str, str]:
    """The blocks of a page by name, markers included."""
    return {m.group("name"): m.group(0) for m in _BLOCK.finditer(text)}


def assemble(page: str, found: dict[str, str]) -> str:
    """`page` without its blocks, then the blocks of `found` in ORDER."""
    base = _BLOCK.sub("", page).rstrip("\n") + "\n"
    known = [found[name] for name in ORDER if name in found]
    others = [text for name, text in found.items() if name not in ORDER]
    return base + "".join("\n" + text for text in known + others)


def keep(rendered: str, old: str) -> str:
    """The freshly rendered page with the blocks of the old one."""
    return assemble(rendered, blocks(old))


def replace(page: str, name: str, writer: str, markdown: str) -> str:
    """`page` with block `name` (written by `writer`) now holding `markdown`."""
    found = blocks(page)
    found[name] = _MARKED.render(name=name, writer=writer, markdown=markdown.rstrip())
    return assemble(page, found)
