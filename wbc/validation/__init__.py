"""Test benches that validate the paper's models (``wbc.models``) on real MuJoCo data.

For tests and reports only: the benches read simulator ground truth to evaluate,
and :mod:`wbc.validation.held_box` attaches the box by weld constraints, which no
scenario may use.
"""
