"""What the inventory and task readers share: strict pydantic models, located errors,
and the safe reading of numbers (``pi/2``, ``90 deg``, ``1/3``).

Nothing from a file is evaluated as code: numbers given as text go through
:func:`acdm.exact.parse_real`.
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping
from typing import Any, NoReturn

from pydantic import BaseModel, ConfigDict, Field, StrictFloat, StrictInt, StrictStr
from pydantic import ValidationError as PydanticValidationError

from acdm.documents.validation import raise_validation_error
from acdm.documents.yamlsource import Document, load_document
from acdm.errors import FileError, ParseError
from acdm.exact import input_problem, parse_input

__all__ = ["Number", "PoseSpec", "RangeSpec", "Reader", "Strict", "read_document"]

#: A number as a file may write it: an int, a float, or text such as ``pi/2``.
Number = StrictInt | StrictFloat | StrictStr

KeyPath = tuple[str | int, ...]


class Strict(BaseModel):
    """Base of the file schemas: unknown keys are errors, values are frozen."""

    model_config = ConfigDict(extra="forbid", frozen=True)


class RangeSpec(Strict):
    """``{min, max}`` of a count."""

    min: StrictInt = Field(ge=0)
    max: StrictInt = Field(ge=0)


def _zeros() -> list[Number]:
    return [0, 0, 0]


class PoseSpec(Strict):
    """``{xyz, rpy}`` of a pose (each defaults to zeros)."""

    xyz: list[Number] = Field(default_factory=_zeros, min_length=3, max_length=3)
    rpy: list[Number] = Field(default_factory=_zeros, min_length=3, max_length=3)


class Reader:
    """Turns validated values into floats and raises errors located in the document."""

    def __init__(self, doc: Document) -> None:
        self.doc = doc

    def fail(self, message: str, key_path: KeyPath) -> NoReturn:
        """Raise a :class:`~acdm.errors.FileError` at ``key_path`` (with line/column)."""
        line, column = self.doc.locate(key_path)
        raise FileError(message, path=self.doc.path, key_path=key_path, line=line,
                        column=column)

    def number(self, value: Number, key_path: KeyPath, *, angle: bool = False,
               degrees: bool = False) -> float:
        """``value`` as a float; text is read by the safe reader.

        Args:
            value: The value from the file.
            key_path: Where it is (for the error message).
            angle: Read as an angle (``deg``/``rad`` suffixes allowed).
            degrees: A bare angle number is in degrees (the file's ``units.angle``).
        """
        try:
            if isinstance(value, str):
                text = value.strip()
                real = parse_input(text, angle=angle)
                explicit = angle and text.endswith(("deg", "°", "rad"))
                result = float(real)
                if angle and degrees and not explicit and not real.pi:
                    result = math.radians(result)
                return result
            problem = input_problem(value) if isinstance(value, int | float) else None
            if problem is not None:
                raise ValueError(problem)
            result = math.radians(float(value)) if angle and degrees else float(value)
        except (ParseError, ValueError, OverflowError) as exc:
            what = "an angle such as 0, pi/2 or 90 deg" if angle else "a number such as 12.5"
            detail = exc.message if isinstance(exc, ParseError) else str(exc)
            self.fail(f"{detail}; expected {what}", key_path)
        if not math.isfinite(result):
            self.fail("expected a finite number", key_path)
        return result

    def vector(self, values: list[Number], key_path: KeyPath, *, angle: bool = False,
               degrees: bool = False) -> tuple[float, ...]:
        """Each item of ``values`` through :meth:`number`."""
        return tuple(self.number(v, (*key_path, i), angle=angle, degrees=degrees)
                     for i, v in enumerate(values))


def read_document(source: str | os.PathLike[str] | Mapping[str, Any], model: type[Strict],
                  what: str, required: str | tuple[str, ...]) -> tuple[Document, Any]:
    """Load ``source`` and validate it against ``model``.

    Args:
        source: A path, YAML text or a mapping.
        model: The pydantic schema.
        what: What the file is, for messages (``"inventory"``).
        required: A key every such file has (or one of several keys); its absence
            suggests the wrong file.

    Raises:
        FileError: With the file, key path and line of the first problem.
    """
    doc = load_document(source, error=FileError)
    keys = (required,) if isinstance(required, str) else required
    if not isinstance(doc.data, Mapping) or not any(k in doc.data for k in keys):
        which = " or ".join(repr(k) for k in keys)
        raise FileError(f"a design {what} file needs a {which} key (is this the right "
                        "file?)", path=doc.path)
    try:
        spec = model.model_validate(doc.data)
    except PydanticValidationError as exc:
        raise_validation_error(doc, exc, FileError, model=model)
    return doc, spec
