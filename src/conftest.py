"""pytest's settings for the doctests of the package's sources (not shipped: setuptools
packages only ``src/acdm``).

The docstrings' examples write into ``tempfile.mkdtemp()`` folders as a user would; under
pytest each doctest's ``tempfile`` folder is its own ``tmp_path`` (pytest keeps the last
three runs' and removes older ones), so no run leaves folders behind in the system's
temporary directory.
"""

from __future__ import annotations

import tempfile

import pytest
from _pytest.doctest import DoctestItem


@pytest.fixture(autouse=True)
def _doctest_temporary_folder(request: pytest.FixtureRequest,
                              monkeypatch: pytest.MonkeyPatch) -> None:
    if isinstance(request.node, DoctestItem):
        monkeypatch.setattr(tempfile, "tempdir", str(request.getfixturevalue("tmp_path")))
