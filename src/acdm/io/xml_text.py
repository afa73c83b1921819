"""Indented XML text of an element tree, written without recursion.

``xml.etree.ElementTree``'s ``indent`` and ``tostring`` walk the tree recursively, so a
robot whose bodies nest more deeply than Python's recursion limit (an MJCF chain of
1,500 modules nests 1,500 ``<body>`` elements) could not be written. This writes the
same text as ``ET.indent(root, space)`` followed by ``ET.tostring(root,
encoding="unicode")`` with an explicit stack (hand-written for that reason; the escaping
rules are ElementTree's), except that indentation stops growing at
:data:`MAX_INDENT_LEVEL` levels: the text of a chain of ``n`` nested bodies stays
linear in ``n`` (a 5,000-body MJCF chain indented in full was 100 MB of spaces).

>>> root = ET.Element("a", name='x"y')
>>> _ = ET.SubElement(ET.SubElement(root, "b"), "c", v="1")
>>> root.append(ET.Comment(" note "))
>>> print(xml_text(root))
<a name="x&quot;y">
  <b>
    <c v="1" />
  </b>
  <!-- note -->
</a>
"""

from __future__ import annotations

import xml.etree.ElementTree as ET

__all__ = ["MAX_INDENT_LEVEL", "xml_text"]

#: Deepest indentation written; deeper elements are indented as deep as this.
MAX_INDENT_LEVEL = 32

_ATTRIBUTE = str.maketrans({"&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;",
                            "\r": "&#13;", "\n": "&#10;", "\t": "&#09;"})
_TEXT = str.maketrans({"&": "&amp;", "<": "&lt;", ">": "&gt;"})


def _start(element: ET.Element) -> str:
    attributes = "".join(f' {key}="{str(value).translate(_ATTRIBUTE)}"'
                         for key, value in element.attrib.items())
    return f"<{element.tag}{attributes}"


def xml_text(root: ET.Element, space: str = "  ") -> str:
    """``root`` as indented XML text (no declaration, no final line break)."""
    out: list[str] = []
    stack: list[tuple[ET.Element, int, bool]] = [(root, 0, False)]
    while stack:
        element, level, closing = stack.pop()
        if closing:
            out.append(f"\n{space * min(level, MAX_INDENT_LEVEL)}</{element.tag}>")
            continue
        if level:
            out.append(f"\n{space * min(level, MAX_INDENT_LEVEL)}")
        if element.tag is ET.Comment:  # type: ignore[comparison-overlap]
            out.append(f"<!--{element.text or ''}-->")
            continue
        children = list(element)
        text = element.text if element.text and element.text.strip() else None
        if not children and text is None:
            out.append(_start(element) + " />")
            continue
        out.append(_start(element) + ">")
        if text is not None:
            out.append(text.translate(_TEXT))
            if not children:
                out.append(f"</{element.tag}>")
                continue
        stack.append((element, level, True))
        stack.extend((child, level + 1, False) for child in reversed(children))
    return "".join(out)
