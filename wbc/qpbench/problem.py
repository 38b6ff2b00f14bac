"""The recorded QP of the benchmark: :class:`QPRecord`, defined in :mod:`wbc.ik.qp_record`.

The IK's cascade builds the records it records, so the type sits in :mod:`wbc.ik`
(a lower layer, see :mod:`wbc.layers`); it keeps its name here for the benchmark.
"""

from wbc.ik.qp_record import TAG_FIELDS, InvalidQPRecord, Meta, QPRecord

__all__ = ["TAG_FIELDS", "InvalidQPRecord", "Meta", "QPRecord"]
