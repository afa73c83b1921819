"""The ``acdm`` command line: one thin command per library function."""
