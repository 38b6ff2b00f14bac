"""Walking pattern generation for a humanoid carrying an object (Harada et al. 2005, eqs. 16-20).

Pure numpy/scipy: footsteps -> ZMP reference -> augmented-CoM trajectory
(analytic or preview control) -> robot CoM (eq. 18) and feet, sampled at any dt.
"""

from wbc.gait.analytic import AnalyticCoM, particular_coeffs, solve_analytic_com
from wbc.gait.footsteps import FootstepPlan, Side, plan_footsteps, plan_footsteps_to, steps_needed
from wbc.gait.plan import CarriedObject, GaitPlan, GaitPlanner, GaitSamples, Generator
from wbc.gait.preview import PreviewCoM, PreviewController
from wbc.gait.swing import FeetSamples, feet_trajectories
from wbc.gait.zmp_reference import GaitTiming, Phase, ZmpReference, build_zmp_reference

__all__ = [
    "AnalyticCoM",
    "CarriedObject",
    "FeetSamples",
    "FootstepPlan",
    "GaitPlan",
    "GaitPlanner",
    "GaitSamples",
    "GaitTiming",
    "Generator",
    "Phase",
    "PreviewCoM",
    "PreviewController",
    "Side",
    "ZmpReference",
    "build_zmp_reference",
    "feet_trajectories",
    "particular_coeffs",
    "plan_footsteps",
    "plan_footsteps_to",
    "solve_analytic_com",
    "steps_needed",
]
