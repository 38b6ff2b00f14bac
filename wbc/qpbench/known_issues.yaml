# Known limitations of QP backends (as wrapped by qpsolvers 4.x), kept as data.
#
# Each entry names solvers, a problem feature (`when`, one of the features that
# wbc/qpbench/known_issues.py computes: P_not_positive_definite,
# infinite_bounds, empty_inequalities, empty_equalities, no_constraints,
# redundant_equalities, warm_start) and an action:
#   note: run the solver, and annotate its result rows and the report;
#   skip: do not call the solver (it would hang or crash the process); the row
#         is written with status `known_issue` and counts as a failure.
issues:
  - solvers: [quadprog]
    when: P_not_positive_definite
    action: note
    reason: >-
      Goldfarb-Idnani dual active set starts from the unconstrained minimum and
      needs a Cholesky factor of P; qpsolvers raises "matrix P is not positive definite".
  - solvers: [ecos]
    when: P_not_positive_definite
    action: note
    reason: >-
      qpsolvers casts the QP to a second-order cone program through a Cholesky
      factor of P, which needs P positive definite.
  - solvers: [ecos]
    when: infinite_bounds
    action: note
    reason: the ECOS wrapper rejects infinite values in h, lb or ub.
  - solvers: [clarabel, ecos, highs, piqp, quadprog]
    when: warm_start
    action: note
    reason: >-
      the qpsolvers wrapper ignores the primal warm start (initvals), so warm
      and cold rows measure the same solve.
  - solvers: [daqp, quadprog]
    when: redundant_equalities
    action: note
    reason: >-
      active-set methods need linearly independent active constraints; a
      rank-deficient A (e.g. a higher level's optimum repeated as equality) may fail.
