"""Figures of a run (matplotlib, Agg backend, PNG), after the paper's Figs. 6, 7, 9, 10."""

from wbc.plots.figures import make_figures

__all__ = ["make_figures"]
