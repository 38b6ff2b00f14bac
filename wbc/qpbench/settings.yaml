# Named solver-settings groups of `wbc bench solvers`, and how each backend
# spells the options they set. Data, read by wbc/qpbench/settings.py.
#
# A group sets an absolute tolerance `eps_abs`, a relative one `eps_rel` (null:
# leave the solver's default), and a per-problem `time_limit` [s]; its
# `tolerance` is what the harness checks on the residuals it computes itself
# (primal residual, dual residual, duality gap). A solve is a success when the
# solver reports a solution AND all three residuals are within `tolerance`.
groups:
  default:
    description: >-
      Each solver's own default tolerances (only the time limit is set), checked
      at 1e-5: what a velocity IK gets out of the box (1e-5 rad per tick).
    eps_abs: null
    eps_rel: null
    time_limit: 1.0
    tolerance: {primal: 1.0e-5, dual: 1.0e-5, gap: 1.0e-5}
  high_accuracy:
    description: >-
      Absolute tolerance 1e-9 and no relative tolerance asked of every solver
      that has the options, checked at 1e-8 (one order of slack for solvers
      whose stopping test scales the problem).
    eps_abs: 1.0e-9
    eps_rel: 0.0
    time_limit: 1.0
    tolerance: {primal: 1.0e-8, dual: 1.0e-8, gap: 1.0e-8}

# Option names per backend (qpsolvers forwards keyword arguments to the solver).
# `matrix: sparse` hands the backend scipy.sparse CSC matrices, built before the
# clock starts, since qpsolvers would convert dense ones inside the timed call.
# `package` is the distribution whose version the report prints.
# A list means every listed option gets the value. `fixed` options are set in
# every group (e.g. silence a banner); `group_options.<group>` only in that group.
solvers:
  clarabel:
    package: clarabel
    eps_abs: [tol_feas, tol_gap_abs]
    eps_rel: [tol_gap_rel, tol_ktratio]
    time_limit: time_limit
    matrix: sparse
  cvxopt:
    package: cvxopt
    eps_abs: [abstol, feastol]
    eps_rel: [reltol]
    time_limit: null            # no time limit option; interior point, bounded iterations
  daqp:
    package: daqp
    eps_abs: [primal_tol, dual_tol]
    eps_rel: []
    time_limit: time_limit
  ecos:
    package: ecos
    eps_abs: [feastol, abstol]
    eps_rel: []                 # reltol must be > 0 for ECOS: set per group instead
    time_limit: null
    matrix: sparse
    group_options:
      high_accuracy: {reltol: 1.0e-12}
  highs:
    package: highspy
    eps_abs: [primal_feasibility_tolerance, dual_feasibility_tolerance]
    eps_rel: []
    time_limit: time_limit
    matrix: sparse
    # HiGHS regularises P by qp_regularization_value = 1e-7, which caps its dual residual
    # near 1e-7; it is an algorithm parameter, not a tolerance, so no group lowers it
    # (at 1e-9 and below HiGHS runs to the time limit on near-singular P, e.g. the ik sets).
    fixed: {output_flag: false}
  osqp:
    package: osqp
    eps_abs: [eps_abs]
    eps_rel: [eps_rel]
    time_limit: time_limit
    matrix: sparse
    fixed: {raise_error: false}
    group_options:
      high_accuracy: {polishing: true, max_iter: 100000}
  piqp:
    package: piqp
    eps_abs: [eps_abs, eps_duality_gap_abs]
    eps_rel: [eps_rel, eps_duality_gap_rel]
    time_limit: null
    group_options:
      high_accuracy: {check_duality_gap: true}
  proxqp:
    package: proxsuite
    eps_abs: [eps_abs, eps_duality_gap_abs]
    eps_rel: [eps_rel, eps_duality_gap_rel]
    time_limit: null
    group_options:
      high_accuracy: {check_duality_gap: true}
  qpalm:
    package: qpalm
    eps_abs: [eps_abs]
    eps_rel: [eps_rel]
    time_limit: time_limit
    matrix: sparse
  quadprog:
    package: quadprog
    eps_abs: []                 # dual active set, exact up to round-off: no tolerance option
    eps_rel: []
    time_limit: null
  scs:
    package: scs
    eps_abs: [eps_abs]
    eps_rel: [eps_rel]
    time_limit: time_limit_secs
    matrix: sparse
    group_options:
      high_accuracy: {max_iters: 1000000}
