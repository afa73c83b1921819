"""Reports of a robot's model: plain text, Markdown and LaTeX, and JSON-ready data."""

from typing import TYPE_CHECKING

from acdm.lazy import lazy_exports

if TYPE_CHECKING:
    from acdm.report.model_report import model_data, model_report
else:  # the names load their module on first use (acdm.lazy)
    __getattr__, __dir__ = lazy_exports(__name__, {
        "acdm.report.model_report": ["model_data", "model_report"],
    })

__all__ = ["model_data", "model_report"]
