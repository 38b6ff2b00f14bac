"""QP-solver benchmark on whole-body control problems.

* :class:`QPRecord`, :class:`QPRecorder`, :func:`load_records`: the recording
  format the controller writes with ``wbc run ... --record-qp FILE``;
* test sets (:mod:`wbc.qpbench.testsets`), solver settings and known issues
  (data files next to this module), the harness and the report, driven by
  ``wbc bench solvers``.
"""

from wbc.qpbench.problem import InvalidQPRecord, QPRecord
from wbc.qpbench.record import QPRecorder, RecordFileError, load_records, save_records

__all__ = [
    "InvalidQPRecord",
    "QPRecord",
    "QPRecorder",
    "RecordFileError",
    "load_records",
    "save_records",
]
