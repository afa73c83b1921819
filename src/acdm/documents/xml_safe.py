"""Safe XML reading (defusedxml) with the line of every element, for error messages.

No document type declarations are accepted, so there is no entity expansion ("billion
laughs") and no external entity or DTD is ever fetched. Every element keeps the line
it starts on, so errors can say where the fault is.

>>> doc = parse_xml('<robot name="r">\\n  <link name="a"/>\\n</robot>', "r.urdf")
>>> doc.root.tag, doc.line(doc.root.find("link"))
('robot', 2)
>>> parse_xml("<robot>", "bad.urdf")
Traceback (most recent call last):
...
acdm.errors.UrdfError: bad.urdf:1:8: malformed XML: no element found
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

from defusedxml import DefusedXmlException
from defusedxml.ElementTree import DefusedXMLParser

from acdm.errors import UrdfError, quote
from acdm.exact import input_problem

__all__ = ["MAX_XML_BYTES", "MAX_XML_ELEMENTS", "XmlDocument", "parse_xml"]

#: Largest XML text read (bytes): far above any robot description, far below trouble.
MAX_XML_BYTES = 64 * 1024 * 1024
#: Most elements in one document, counted while it is parsed: a URDF link with its
#: inertial, visual and collision parts and its joint has about 20, so this admits
#: 10,000 such links.
MAX_XML_ELEMENTS = 200_000


class _TooManyElements(Exception):
    """Raised by the tree builder to stop the parser at the element over the limit."""

    def __init__(self, line: int, column: int) -> None:
        super().__init__(line, column)
        self.line = line
        self.column = column


class _LineBuilder(ET.TreeBuilder):
    """A tree builder that records the line each element starts on."""

    def __init__(self) -> None:
        super().__init__()
        self.lines: dict[int, int] = {}
        self.parser: Any = None
        self.count = 0

    def start(self, tag: Any, attrs: Any) -> ET.Element:
        self.count += 1
        expat = self.parser.parser if self.parser is not None else None
        if self.count > MAX_XML_ELEMENTS:
            raise _TooManyElements(int(getattr(expat, "CurrentLineNumber", 0)),
                                   int(getattr(expat, "CurrentColumnNumber", -1)) + 1)
        element = super().start(tag, attrs)
        if expat is not None:
            self.lines[id(element)] = int(expat.CurrentLineNumber)
        return element


@dataclass(frozen=True)
class XmlDocument:
    """A parsed XML document.

    Attributes:
        root: The root element.
        path: File name used in messages.
        lines: Start line of every element (by ``id``).
    """

    root: ET.Element
    path: str
    lines: dict[int, int] = field(repr=False)
    _keep: tuple[ET.Element, ...] = field(default=(), repr=False)

    def line(self, element: ET.Element | None) -> int | None:
        """The 1-based line ``element`` starts on (``None`` if unknown)."""
        return None if element is None else self.lines.get(id(element))

    def fail(self, message: str, key_path: Sequence[str | int],
             element: ET.Element | None = None) -> UrdfError:
        """An error at ``element`` (its line) with ``key_path``."""
        return UrdfError(message, path=self.path, key_path=key_path, line=self.line(element))

    def number(self, element: ET.Element, attr: str, key_path: Sequence[str | int],
               default: float | None = None) -> float:
        """Attribute ``attr`` as a finite float (``default`` when absent)."""
        text = element.get(attr)
        if text is None:
            if default is None:
                raise self.fail(f"missing attribute {quote(attr)}", key_path, element)
            return default
        return self.to_float(text.strip(), key_path, element)

    def numbers(self, element: ET.Element, attr: str, count: int,
                key_path: Sequence[str | int], default: Sequence[float] | None = None
                ) -> tuple[float, ...]:
        """Attribute ``attr`` as ``count`` whitespace-separated finite floats."""
        text = element.get(attr)
        if text is None:
            if default is None:
                raise self.fail(f"missing attribute {quote(attr)}", key_path, element)
            return tuple(default)
        items = text.split()
        if len(items) != count:
            raise self.fail(f"{attr}={quote(text)} needs {count} numbers, got {len(items)}",
                            key_path, element)
        return tuple(self.to_float(item, key_path, element) for item in items)

    def to_float(self, text: str, key_path: Sequence[str | int], element: ET.Element) -> float:
        """``text`` as a finite float; a clear error otherwise (NaN and inf refused)."""
        try:
            value = float(text)
        except ValueError:
            raise self.fail(f"{quote(text)} is not a number", key_path, element) from None
        if not math.isfinite(value):
            raise self.fail(f"{quote(text)} is not a finite number", key_path, element)
        problem = input_problem(value)
        if problem is not None:
            raise self.fail(problem, key_path, element)
        return value


def parse_xml(text: str | bytes, path: str = "<string>") -> XmlDocument:
    """Parse ``text`` safely (no DTD, no entities, no external resources).

    Raises:
        UrdfError: malformed XML (with line and column), a document type declaration
            or entity (refused), a text longer than :data:`MAX_XML_BYTES`, or more
            than :data:`MAX_XML_ELEMENTS` elements (refused at the first one over).
    """
    data = text.encode("utf-8") if isinstance(text, str) else text
    if len(data) > MAX_XML_BYTES:
        raise UrdfError(f"XML text of {len(data)} bytes is larger than the "
                        f"{MAX_XML_BYTES} bytes acdm reads", path=path)
    builder = _LineBuilder()
    parser = DefusedXMLParser(target=builder, forbid_dtd=True, forbid_entities=True,
                              forbid_external=True)
    builder.parser = parser
    try:
        parser.feed(data)
        root = parser.close()
    except ET.ParseError as exc:
        line, column = exc.position
        message = str(exc).split(":")[0]
        raise UrdfError(f"malformed XML: {message}", path=path, line=line,
                        column=column + 1) from None
    except _TooManyElements as exc:
        raise UrdfError(f"more than {MAX_XML_ELEMENTS} XML elements; a robot description "
                        "needs far fewer", path=path, line=exc.line or None,
                        column=exc.column or None) from None
    except DefusedXmlException as exc:
        raise UrdfError(f"refused: the XML has a document type declaration or entities "
                        f"({type(exc).__name__}); robot descriptions need neither",
                        path=path) from None
    except (LookupError, UnicodeError) as exc:  # an unknown or wrong encoding declared
        raise UrdfError(f"the XML text cannot be decoded: {quote(str(exc), 120)}; write it "
                        "in UTF-8 (encoding=\"utf-8\")", path=path, line=1) from None
    return XmlDocument(root=root, path=path, lines=builder.lines,
                       _keep=tuple(root.iter()))
