"""The module sets that ship with acdm, where the installed package keeps them
(:func:`acdm.catalog.portable.sets_folder`), for the tests that open their files by
path. Not through ``examples/modules``: that is a symbolic link in the source checkout,
which a checkout without links (Windows by default) has as a one-line text file
(``tests/test_set_paths.py``)."""

from __future__ import annotations

from acdm.catalog.portable import sets_folder

#: The folder of the shipped sets (``src/acdm/catalog/sets`` in a source checkout).
SETS = sets_folder()
#: The IMPROV set's folder (its meshes under ``STLfiles/``) and database.
IMPROV_DIR = SETS / "improv"
IMPROV = IMPROV_DIR / "modules.json"
#: The geometric-primitives set's folder and database.
PRIMITIVES_DIR = SETS / "geometric-primitives"
PRIMITIVES = PRIMITIVES_DIR / "modules.json"
