"""Reports of a robot's model: plain text, Markdown and LaTeX, and JSON-ready data."""

from acdm.report.model_report import model_data, model_report

__all__ = ["model_data", "model_report"]
