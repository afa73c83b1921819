"""Reading YAML/JSON as data with locations (acdm.documents.yamlsource) and validation errors."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated, Literal

import pydantic
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from acdm.documents import Document, load_document, raise_validation_error, yamlsource
from acdm.documents.validation import clean_loc
from acdm.errors import CatalogError, FileError

TEXT = """\
name: demo
modules:
  Type4:
    kind: R
    envelope: [180, 180, 360]
    surfaces:
      2:
        rpy: [0, pi/2, 0]
"""


def test_data_and_locations() -> None:
    doc = load_document(TEXT)
    assert doc.path == "<string>"
    assert doc.data == {"name": "demo", "modules": {"Type4": {
        "kind": "R", "envelope": [180, 180, 360], "surfaces": {2: {"rpy": [0, "pi/2", 0]}}}}}
    assert doc.locations[("name",)] == (1, 1)
    assert doc.locations[("modules", "Type4")] == (3, 3)
    assert doc.locations[("modules", "Type4", "envelope", 2)] == (5, 26)
    assert doc.locations[("modules", "Type4", "surfaces", 2, "rpy", 1)] == (8, 18)


def test_locate_uses_deepest_known_prefix() -> None:
    doc = load_document(TEXT)
    assert doc.locate(("modules", "Type4", "kind")) == (4, 5)
    assert doc.locate(("modules", "Type4", "mass", "x")) == (3, 3)
    assert doc.locate(("modules", "Type4", "surfaces", "2", "rpy")) == (8, 9)  # "2" finds 2
    assert doc.locate(()) == (None, None)
    assert doc.locate(("nothing",)) == (None, None)


def test_mapping_is_used_as_data() -> None:
    data = {"a": 1}
    doc = load_document(data)
    assert doc.data is data and doc.path == "<mapping>" and doc.locate(("a",)) == (None, None)


def test_paths_str_and_pathlike(tmp_path: Path) -> None:
    file = tmp_path / "cat.yaml"
    file.write_text("a: 1\n", encoding="utf-8")
    for source in (file, str(file)):
        doc = load_document(source)
        assert doc.data == {"a": 1} and doc.path == str(file)
    with pytest.raises(FileError, match="file not found"):
        load_document(tmp_path / "a: b")  # a Path is always a path
    other = tmp_path / "noext"
    other.write_text("b: 2\n", encoding="utf-8")
    assert load_document(str(other)).data == {"b": 2}


def test_text_versus_path() -> None:
    assert load_document("a: 1").data == {"a": 1}  # ':' -> YAML text
    with pytest.raises(FileError, match="file not found"):
        load_document("no-such-file")
    with pytest.raises(FileError, match="file not found") as info:
        load_document("missing/dir/cat.yaml")
    assert info.value.path == "missing/dir/cat.yaml"
    with pytest.raises(FileError, match="empty"):
        load_document("   ")


def test_error_class_is_configurable() -> None:
    with pytest.raises(CatalogError):
        load_document("a: [", error=CatalogError)
    with pytest.raises(CatalogError) as info:
        load_document("a: 1\na: 2\n", error=CatalogError, name="cat.yaml")
    assert info.value.path == "cat.yaml"


def test_yaml_12_core_scalars() -> None:
    doc = load_document("a: yes\nb: on\nc: 1e-3\nd: 2020-01-01\ne: ~\nf: 0x1F\ng: 007\n"
                        "h: true\ni: -2.5\nj: ''\nk: 1_000\nl: Null\n")
    assert doc.data == {"a": "yes", "b": "on", "c": 0.001, "d": "2020-01-01", "e": None,
                        "f": 31, "g": 7, "h": True, "i": -2.5, "j": "", "k": "1_000", "l": None}


@pytest.mark.parametrize(("text", "line", "column", "fragment"), [
    ("a: 1\nb:\n  c: 2\n  c: 3\n", 4, 3, "duplicate key 'c' (first at line 3, again at line 4)"),
    ("{1: a, '1': b}", 1, 8, "duplicate key '1'"),
    ("a: .inf\n", 1, 4, "non-finite"),
    ("a: [1, -.Inf]\n", 1, 8, "non-finite"),
    ("a: .nan\n", 1, 4, "non-finite"),
    ("a: 1e999\n", 1, 4, "non-finite"),
    ("a: !!float nan\n", 1, 4, "non-finite"),
    ("a: !!python/object:os.system x\n", 1, 4, "'!!python/object:os.system' is not allowed"),
    ("a: !!python/name:os.system\n", 1, 4, "not allowed"),
    ("a: !!binary aGk=\n", 1, 4, "'!!binary' is not allowed"),
    ("a: !!set {x}\n", 1, 4, "'!!set' is not allowed"),
    ("a: !local x\n", 1, 4, "'!local' is not allowed"),
    ("a: !!int 12x\n", 1, 4, "cannot read '12x'"),
    ("<<: {a: 1}\nb: 2\n", 1, 1, "merge keys"),
    ("[1]: 2\n", 1, 1, "a key must be a plain string or integer"),
    ("true: 2\n", 1, 1, "a key must be a string or an integer"),
    ("1.5: 2\n", 1, 1, "a key must be a string or an integer"),
    ("a: &x [*x]\n", 1, 8, "recursive YAML alias"),
    ("- 1\n- 2\n", 1, 1, "top level must be a mapping"),
    ("just text\n", 1, 1, "top level must be a mapping"),
    ("a: [1, 2\n", 2, 1, "invalid YAML"),
    ("a: b: c\n", 1, 5, "invalid YAML: mapping values are not allowed"),
    ("a: 1\n---\nb: 2\n", 2, 1, "single document"),
    ("a: *nope\n", 1, 4, "undefined alias"),
    ("a:\n\tb: 1\n", 2, 1, "invalid YAML"),
    ("x: \x07\n", 1, 4, "not allowed in YAML"),
])
def test_yaml_errors(text: str, line: int, column: int, fragment: str) -> None:
    with pytest.raises(FileError) as info:
        load_document(text)
    assert fragment in info.value.message
    assert (info.value.line, info.value.column) == (line, column)
    assert info.value.path == "<string>"


def test_error_key_path() -> None:
    with pytest.raises(FileError) as info:
        load_document("m:\n  T:\n    rpy: [0, .nan, 0]\n")
    assert info.value.key_path == ("m", "T", "rpy", 1)
    assert str(info.value).startswith("<string>:3:14: m.T.rpy.1: non-finite")


def test_aliases_allowed_up_to_the_limit() -> None:
    doc = load_document("a: &x [1, 2]\nb: *x\nc: *x\n")
    assert doc.data == {"a": [1, 2], "b": [1, 2], "c": [1, 2]}
    many = "a: &x 1\n" + "".join(f"k{i}: *x\n" for i in range(yamlsource.MAX_ALIASES))
    assert len(load_document(many).data) == yamlsource.MAX_ALIASES + 1  # type: ignore[arg-type]
    with pytest.raises(FileError, match="more than 100 YAML aliases"):
        load_document(many + "extra: *x\n")


def test_billion_laughs_is_refused() -> None:
    lines = ["l0: &l0 [x, x, x, x, x, x, x, x, x, x]"]
    for i in range(1, 9):
        lines.append(f"l{i}: &l{i} [" + ", ".join([f"*l{i - 1}"] * 10) + "]")
    with pytest.raises(FileError, match="more than 100000 values"):
        load_document("\n".join(lines) + "\n")


def test_nesting_limit() -> None:
    depth = yamlsource.MAX_DEPTH
    assert load_document("a: " + "[" * (depth - 2) + "]" * (depth - 2))
    with pytest.raises(FileError, match="nested more than"):
        load_document("a: " + "[" * depth + "]" * depth)
    with pytest.raises(FileError, match="nested more than"):
        load_document("a: " + "[" * 50_000 + "]" * 50_000)  # no RecursionError


def test_file_errors(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    with pytest.raises(FileError, match="is a directory"):
        load_document(tmp_path)
    bad = tmp_path / "bad.yaml"
    bad.write_bytes(b"a: 1\nb: \xff\n")
    with pytest.raises(FileError, match="not UTF-8") as info:
        load_document(bad)
    assert info.value.line == 2
    bom = tmp_path / "bom.yaml"
    bom.write_bytes(b"\xef\xbb\xbfa: 1\n")
    assert load_document(bom).data == {"a": 1}
    monkeypatch.setattr(yamlsource, "MAX_BYTES", 8)
    big = tmp_path / "big.yaml"
    big.write_text("a: 123456789\n")
    with pytest.raises(FileError, match="larger than 8 bytes"):
        load_document(big)


# -- JSON ---------------------------------------------------------------------------------

def write(tmp_path: Path, text: str, name: str = "cat.json") -> Path:
    file = tmp_path / name
    file.write_text(text, encoding="utf-8")
    return file


def test_json_data_and_locations(tmp_path: Path) -> None:
    data = {"modules": {"T": {"envelope": [1, 2.5, 3e2], "name": "\u00e9"}}}
    file = write(tmp_path, json.dumps(data, indent="\t"))
    doc = load_document(file)
    assert doc.data == data
    assert doc.locate(("modules", "T", "envelope", 1)) == (6, 5)
    assert doc.locate(("modules", "T", "name")) == (9, 4)


def test_json_keeps_json_semantics(tmp_path: Path) -> None:
    doc = load_document(write(tmp_path, '{"a": "\\ud83d\\ude00", "b": 1e3, "c": "yes"}'))
    assert doc.data == {"a": "\U0001f600", "b": 1000.0, "c": "yes"}


@pytest.mark.parametrize(("text", "line", "fragment"), [
    ('{\n  "a": 1,\n  "a": 2\n}', 3, "duplicate key 'a' (first at line 2, again at line 3)"),
    ('{\n  "a": NaN\n}', 2, "non-finite number NaN"),
    ('{"a": [1, -Infinity]}', 1, "non-finite number -Infinity"),
    ('{\n"a": 1e999}', 2, "non-finite"),
    ('{"a": [1, 2,]}', 1, "invalid JSON"),
    ('{\n  "a": 1\n  "b": 2\n}', 3, "invalid JSON: Expecting ',' delimiter"),
    ("[1, 2]", 1, "top level must be a mapping"),
])
def test_json_errors(tmp_path: Path, text: str, line: int, fragment: str) -> None:
    with pytest.raises(FileError) as info:
        load_document(write(tmp_path, text))
    assert fragment in info.value.message
    assert info.value.line == line
    assert info.value.path.endswith("cat.json")


def test_json_nesting_limits(tmp_path: Path) -> None:
    with pytest.raises(FileError, match="nested"):
        load_document(write(tmp_path, '{"a": ' + "[" * 100 + "]" * 100 + "}"))
    with pytest.raises(FileError, match="nested more than 64"):
        load_document(write(tmp_path, '{"a": ' + "[" * 100_000 + "]" * 100_000 + "}"))


@settings(max_examples=150, deadline=None)
@given(st.text(alphabet=st.sampled_from(list("ab:-[]{},&*!'\"\n\t #1.e|>?%@~")), max_size=40))
def test_fuzz_yaml_text_gives_document_or_file_error(text: str) -> None:
    try:
        doc = load_document("k: v\n" + text)
    except FileError as err:
        assert err.path == "<string>"
    else:
        assert isinstance(doc.data, dict)


# -- validation errors --------------------------------------------------------------------

class _Leaf(pydantic.BaseModel):
    model_config = pydantic.ConfigDict(extra="forbid")
    rpy: tuple[float, float, float]
    mass: float = 1.0


class _R(pydantic.BaseModel):
    model_config = pydantic.ConfigDict(extra="forbid")
    kind: Literal["R"]
    surfaces: dict[int, _Leaf] = {}

    @pydantic.field_validator("surfaces", mode="after")
    @classmethod
    def _check(cls, v: dict[int, _Leaf]) -> dict[int, _Leaf]:
        return v


class _L(pydantic.BaseModel):
    model_config = pydantic.ConfigDict(extra="forbid")
    kind: Literal["L"]


class _File(pydantic.BaseModel):
    model_config = pydantic.ConfigDict(extra="forbid")
    modules: dict[str, Annotated[_R | _L, pydantic.Field(discriminator="kind")]]


def _raise(doc: Document) -> FileError:
    try:
        _File.model_validate(doc.data)
    except pydantic.ValidationError as exc:
        with pytest.raises(CatalogError) as info:
            raise_validation_error(doc, exc, CatalogError, model=_File)
        return info.value
    raise AssertionError("no validation error")


def test_validation_error_key_path_and_line() -> None:
    doc = load_document("modules:\n  Type4:\n    kind: R\n    surfaces:\n"
                        "      2: {rpy: [0, x, 0]}\n", name="cat.yaml")
    err = _raise(doc)
    assert err.key_path == ("modules", "Type4", "surfaces", 2, "rpy", 1)
    assert err.dotted == "modules.Type4.surfaces.2.rpy.1"
    assert (err.line, err.column) == (5, 20)
    assert str(err).startswith("cat.yaml:5:20: modules.Type4.surfaces.2.rpy.1: input should")
    assert "(got 'x')" in err.message


def test_validation_error_lists_the_others() -> None:
    doc = load_document("modules:\n  A: {kind: R, surfaces: {1: {rpy: [0, 0]}}}\n"
                        "  B: {kind: Q}\n  C: {}\n")
    err = _raise(doc)
    assert err.message.endswith("(and 2 more: modules.B.kind, modules.C)")
    assert err.key_path == ("modules", "A", "surfaces", 1, "rpy", 2)
    assert err.message.startswith("item 3 is missing (the list is too short)")


def test_unknown_key_suggests_and_lists() -> None:
    doc = load_document("modules:\n  A:\n    kind: R\n    surfacez: {}\n")
    err = _raise(doc)
    assert err.key_path == ("modules", "A", "surfacez")
    assert "unknown key 'surfacez'; did you mean 'surfaces'?" in err.message
    assert "valid keys here: kind, surfaces" in err.message
    assert err.line == 4


def test_unknown_key_reported_before_missing() -> None:
    doc = load_document("modules:\n  A:\n    kind: R\n    surfaces: {1: {rpi: [0, 0, 0]}}\n")
    err = _raise(doc)
    assert err.key_path == ("modules", "A", "surfaces", 1, "rpi")
    assert "did you mean 'rpy'?" in err.message and "and 1 more" in err.message


def test_discriminator_errors() -> None:
    err = _raise(load_document("modules:\n  A: {kind: Q}\n"))
    assert err.key_path == ("modules", "A", "kind")
    assert "kind must be one of 'R', 'L', got 'Q'" in err.message
    err = _raise(load_document("modules:\n  A: {surfaces: {}}\n"))
    assert err.key_path == ("modules", "A") and "'kind' is missing" in err.message


def test_missing_key_is_named() -> None:
    err = _raise(load_document("modules:\n  A: {kind: R, surfaces: {3: {mass: 2}}}\n"))
    assert err.key_path == ("modules", "A", "surfaces", 3, "rpy")
    assert err.message.startswith("required key is missing")
    assert err.line == 2


def test_mapping_errors_have_key_path_without_line() -> None:
    err = _raise(load_document({"modules": {"A": {"kind": "R", "surfaces": {1: {}}}}}))
    assert err.key_path == ("modules", "A", "surfaces", 1, "rpy")
    assert err.line is None and err.path == "<mapping>"


def test_clean_loc_drops_pydantic_noise() -> None:
    data = {"m": {"T": {"kind": "R", "xs": [1, 2]}}}
    loc = ("m", "T", "R", "function-after[_check(), dict[int,_Leaf]]", "xs", 1, "[key]")
    assert clean_loc(data, loc) == ("m", "T", "xs", 1)
    assert clean_loc(data, ("m", "T", "mass"), missing=True) == ("m", "T", "mass")
    assert clean_loc(data, ("m", "T", "tagged-union[A,B]", "mass")) == ("m", "T")
