"""Turn a pydantic ``ValidationError`` into one located :class:`~acdm.errors.FileError`.

The key path of the error is pydantic's ``loc`` with pydantic's own bookkeeping
removed (union member names, discriminator tags, ``function-after[...]``,
``[key]``): only keys and list indices that exist in the document are kept, plus
the name of a missing key. The line and column come from the document.
"""

from __future__ import annotations

import difflib
import re
import types
from collections.abc import Mapping, Sequence
from typing import Annotated, Any, Literal, NoReturn, Union, get_args, get_origin

import pydantic

from acdm.documents.yamlsource import Document
from acdm.errors import FileError, quote, shorten

__all__ = ["clean_loc", "raise_validation_error"]

_INTERNAL = re.compile(r"^[\w-]+\[.*\]$|^\[key\]$")
_MAX_LISTED = 5


def clean_loc(data: object, loc: Sequence[str | int], *, missing: bool = False
              ) -> tuple[str | int, ...]:
    """Keep the elements of ``loc`` that name keys or indices present in ``data``.

    Args:
        data: The validated document data.
        loc: A pydantic error ``loc``.
        missing: Whether the error is a missing key (its last element is kept).

    >>> clean_loc({"m": {"T": {"kind": "R"}}}, ("m", "T", "R", "function-after[f()]", "kind"))
    ('m', 'T', 'kind')
    """
    out: list[str | int] = []
    current: object = data
    for i, elem in enumerate(loc):
        if isinstance(elem, str) and _INTERNAL.match(elem):
            continue
        if isinstance(current, Mapping):
            key = _find_key(current, elem)
            if key is not _NOT_FOUND:
                out.append(key)  # type: ignore[arg-type]
                current = current[key]
                continue
        elif isinstance(current, list | tuple) and isinstance(elem, int) \
                and 0 <= elem < len(current):
            out.append(elem)
            current = current[elem]
            continue
        if missing and i == len(loc) - 1:
            out.append(elem)
    return tuple(out)


_NOT_FOUND = object()


def _find_key(mapping: Mapping[Any, Any], elem: str | int) -> object:
    if elem in mapping:
        return elem
    return next((k for k in mapping if str(k) == str(elem)), _NOT_FOUND)


def _unwrap(tp: Any) -> list[Any]:
    """The concrete types behind Annotated / Optional / Union."""
    if get_origin(tp) is Annotated:
        return _unwrap(get_args(tp)[0])
    if get_origin(tp) in (Union, types.UnionType):
        return [t for arg in get_args(tp) for t in _unwrap(arg)]
    return [tp]


def _model_keys(model: type[pydantic.BaseModel] | None, loc: Sequence[str | int]) -> list[str]:
    """Valid keys of the model that sits at ``loc`` (the raw pydantic loc of a key)."""
    current: list[Any] = [model] if model is not None else []
    for elem in loc:
        following: list[Any] = []
        for tp in (t for c in current for t in _unwrap(c)):
            origin = get_origin(tp)
            if isinstance(tp, type) and issubclass(tp, pydantic.BaseModel):
                fld = tp.model_fields.get(str(elem))
                if fld is not None:
                    following.append(fld.annotation)
                elif _has_tag(tp, elem):
                    following.append(tp)  # a discriminator tag selects this member
            elif origin in (dict, Mapping):
                following.append(get_args(tp)[1])
            elif origin in (list, tuple, Sequence) and isinstance(elem, int):
                args = [a for a in get_args(tp) if a is not Ellipsis]
                following.extend(args[min(elem, len(args) - 1):][:1] if args else [])
        current = following
    names: list[str] = []
    for tp in (t for c in current for t in _unwrap(c)):
        if isinstance(tp, type) and issubclass(tp, pydantic.BaseModel):
            names.extend(n for n in tp.model_fields if n not in names)
    return names


def _has_tag(model: type[pydantic.BaseModel], elem: str | int) -> bool:
    for fld in model.model_fields.values():
        if get_origin(fld.annotation) is Literal and elem in get_args(fld.annotation):
            return True
    return False


_TYPE_WORDS = {"dict_type": "a mapping (key: value pairs)", "list_type": "a list",
               "tuple_type": "a list", "string_type": "a string", "model_type": "a mapping",
               "model_attributes_type": "a mapping"}


def _shown(value: object) -> str:
    if isinstance(value, Mapping):
        return "a mapping"
    if isinstance(value, list | tuple):
        return "a list"
    if isinstance(value, bool) or value is None:
        return "true/false" if value is not None else "null"
    return quote(value)


def _describe(err: Mapping[str, Any], model: type[pydantic.BaseModel] | None,
              key_path: tuple[str | int, ...]) -> str:
    kind, msg = err["type"], str(err["msg"])
    msg = msg.removeprefix("Value error, ").removeprefix("Assertion failed, ")
    if kind == "extra_forbidden":
        loc = err["loc"]
        valid = _model_keys(model, loc[:-1])
        key = key_path[-1] if key_path else loc[-1]
        text = f"unknown key {quote(key)}"
        close = difflib.get_close_matches(str(key), valid, n=1)
        if close:
            text += f"; did you mean {close[0]!r}?"
        return text + (f" (valid keys here: {', '.join(valid)})" if valid else "")
    if kind == "missing":
        if key_path and isinstance(key_path[-1], int):
            return f"item {key_path[-1] + 1} is missing (the list is too short)"
        return "required key is missing"
    if kind in ("union_tag_invalid", "union_tag_not_found"):
        ctx = err.get("ctx", {})
        tags = ctx.get("expected_tags")
        disc = str(ctx.get("discriminator", "")).strip("'")
        if kind == "union_tag_not_found":
            return f"required key {disc!r} is missing" + (f" (one of {tags})" if tags else "")
        return f"{disc} must be one of {tags}, got {quote(ctx.get('tag'))}"
    value = err.get("input")
    if kind in _TYPE_WORDS:
        return f"expected {_TYPE_WORDS[kind]}, got {_shown(value)}"
    if msg and msg[0].isupper() and not msg[:2].isupper():
        msg = msg[0].lower() + msg[1:]
    if isinstance(value, str | int | float | bool) and repr(value) not in msg \
            and not kind.startswith("acdm"):
        msg += f" (got {_shown(value)})"
    return msg


def _key_path(data: object, err: Mapping[str, Any]) -> tuple[str | int, ...]:
    key_path = clean_loc(data, err["loc"], missing=err["type"] == "missing")
    if err["type"] == "union_tag_invalid":
        disc = str(err.get("ctx", {}).get("discriminator", "")).strip("'")
        if disc:
            key_path = (*key_path, disc)
    return key_path


def raise_validation_error(
    doc: Document,
    exc: pydantic.ValidationError,
    error: type[FileError],
    *,
    model: type[pydantic.BaseModel] | None = None,
) -> NoReturn:
    """Raise ``exc`` as one ``error`` located in ``doc``.

    Args:
        doc: The document that was validated.
        exc: The pydantic error.
        error: The :class:`~acdm.errors.FileError` subclass to raise.
        model: The model that was validated; when given, an unknown key is reported
            with the valid keys at that place and a close match.

    Raises:
        FileError: The first error in full (key path, line, column, message), then
            ``(and N more: <key paths>)`` when there were several.
    """
    errors = exc.errors(include_url=False)
    # An unknown key is usually a misspelt one, and then also the cause of a "missing".
    errors.sort(key=lambda e: e["type"] != "extra_forbidden")
    located = [(_key_path(doc.data, e), e) for e in errors]
    if not located:  # pragma: no cover - pydantic never raises an empty error
        raise error(str(exc), path=doc.path)
    key_path, first = located[0]
    message = _describe(first, model, key_path)
    others = [shorten(".".join(str(k) for k in kp), 80) or "<root>" for kp, _ in located[1:]]
    if others:
        listed = ", ".join(others[:_MAX_LISTED]) + (", ..." if len(others) > _MAX_LISTED else "")
        message += f" (and {len(others)} more: {listed})"
    line, column = doc.locate(key_path)
    raise error(message, path=doc.path, key_path=key_path, line=line, column=column)
