"""A griffe extension for the API reference: the docstrings' Sphinx roles as links, and
their doctests as code.

acdm's docstrings are Google style, and name other objects with Sphinx roles
(``:class:`~acdm.robots.serial.Robot```, ``:meth:`fkine```), which mkdocstrings
renders as literal text. This extension rewrites each role, before rendering, into an
*optional* autorefs cross-reference: a link where the object is on the API page, plain
code where it is not (mkdocs-autorefs then warns of nothing, so the strict build stays
meaningful). A doctest outside an ``Examples:`` section (most of acdm's) would render
as nested block quotes; each such block becomes a ``pycon`` code block. Written by hand
because no maintained griffe extension reads Sphinx roles
inside Google-style docstrings (griffe's Sphinx parser takes whole Sphinx docstrings).
"""

from __future__ import annotations

import html
import re
from typing import Any

import griffe

#: ``:role:`target``` or ``:role:`~target```, or ``:role:`title <target>```.
ROLE = re.compile(r":(?:py:)?(?:class|func|meth|attr|mod|data|exc|obj|const):"
                  r"`(?P<tilde>~?)(?P<body>[^`]+)`")
_TITLED = re.compile(r"^(?P<title>.+?)\s*<(?P<target>[^>]+)>$")


def convert(text: str, context: str | None = None) -> str:
    """``text`` with every Sphinx role an optional autorefs link.

    ``context`` is the dotted path relative names are looked up in (the class of a
    method's docstring); a name with a dot or starting with ``acdm`` is taken as given.

    >>> convert(":class:`~acdm.robots.serial.Robot` and :meth:`fkine`", "acdm.robots.Robot")
    '<autoref identifier="acdm.robots.serial.Robot" optional><code>Robot</code></autoref> \
and <autoref identifier="acdm.robots.Robot.fkine" optional><code>fkine</code></autoref>'
    """
    def link(match: re.Match[str]) -> str:
        body = match["body"].strip()
        titled = _TITLED.match(body)
        target = (titled["target"] if titled else body).strip().removesuffix("()")
        if titled:
            title = titled["title"]
        elif match["tilde"]:
            title = target.rsplit(".", 1)[-1]
        else:
            title = target
        identifier = target.lstrip(".")
        if context and "." not in identifier and not identifier.startswith("acdm"):
            identifier = f"{context}.{identifier}"
        return (f'<autoref identifier="{html.escape(identifier)}" optional>'
                f"<code>{html.escape(title)}</code></autoref>")

    return ROLE.sub(link, text)


#: A doctest block at the docstring's top level: ``>>>`` lines and their output, up to a
#: blank line.
_DOCTEST = re.compile(r"^>>> .*(?:\n(?!\s*$).*)*", re.MULTILINE)


def fence_doctests(text: str) -> str:
    r"""``text`` with every top-level doctest block in a ``pycon`` fence.

    >>> out = fence_doctests("Twice.\n\n" + ">" * 3 + " 1 + 1\n2\n\nDone.")
    >>> out.splitlines()
    ['Twice.', '', '```pycon', '>>> 1 + 1', '2', '```', '', 'Done.']
    """
    return _DOCTEST.sub(lambda m: f"```pycon\n{m.group(0)}\n```", text)


class SphinxRoles(griffe.Extension):
    """Rewrite the roles of every docstring griffe loads (see :func:`convert`)."""

    def on_instance(self, *, obj: griffe.Object, **kwargs: Any) -> None:
        if obj.docstring is None:
            return
        context = obj.path if obj.is_class or obj.is_module else (
            obj.parent.path if obj.parent is not None else None)
        obj.docstring.value = fence_doctests(convert(obj.docstring.value, context))
