"""The web configurator (``acdm serve``): a thin HTTP front end over the library.

Needs the ``web`` extra (FastAPI, uvicorn). The page is served from ``dist/``, a
generated folder: ``web/build.mjs`` bundles it from the repository's ``web/src`` (it is
committed, so no Node.js is needed to run; never edit it by hand).
"""
