"""The web configurator (``acdm serve``): a thin HTTP front end over the library.

Needs the ``web`` extra (FastAPI, uvicorn). The page's built files are in ``static/``
(built from ``web/`` in the repository; no Node.js needed to run).
"""
