"""Benchmarks run by ``wbc bench NAME``.

Each benchmark is a module ``wbc.bench.<name>`` listed in :data:`BENCHMARKS`,
exposing ``add_arguments(parser)`` and ``run(args) -> int``. Benchmarks print a
table and save JSON with ``--json FILE``; they never assert on time.
"""

#: name -> (module, one-line help)
BENCHMARKS: dict[str, tuple[str, str]] = {
    "ik": ("wbc.bench.ik", "per-tick time of the carry stack: wbc engines vs placo vs pink"),
    "gait": ("wbc.bench.gait", "walking pattern generators: planning time and ZMP errors"),
    "solvers": ("wbc.bench.solvers", "QP backends on recorded whole-body control problems"),
    "scenario": ("wbc.bench.scenario", "the whole carry_box run per solver backend"),
}
