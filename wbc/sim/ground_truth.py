"""Simulator ground truth, for evaluation and tests ONLY (never for the controller).

Contact forces of MuJoCo's own contacts (``mj_contactForce``), the centre of
pressure of the foot contacts, the object's true pose and mass, the robot's
true centre of mass.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from wbc.models._common import cross_rows
from wbc.robot.mujoco_model import MujocoModel


@dataclass(frozen=True)
class ContactForce:
    """One MuJoCo contact.

    Attributes:
        position: contact point in the world [m], shape (3,).
        force: force applied to body ``body1`` by ``body2`` [N], world frame, shape (3,).
        body1: MuJoCo body id of the first geom's body.
        body2: MuJoCo body id of the second geom's body.
    """

    position: np.ndarray
    force: np.ndarray
    body1: int
    body2: int


class GroundTruth:
    """Read-only access to the simulator's true state.

    Args:
        mm: the MuJoCo model.
        data: the live MuJoCo data (read, never written).
    """

    def __init__(self, mm: MujocoModel, data: mujoco.MjData) -> None:
        self.mm = mm
        self.data = data
        self._feet: dict[tuple[str, ...], np.ndarray] = {}  # by sides: is a foot, per body

    def contacts(self) -> list[ContactForce]:
        """Every active contact, with its force in the world frame."""
        m, d = self.mm.model, self.data
        out = []
        wrench = np.zeros(6)
        for i in range(d.ncon):
            c = d.contact[i]
            if c.efc_address < 0:  # excluded or inactive
                continue
            mujoco.mj_contactForce(m, d, i, wrench)
            frame = c.frame.reshape(3, 3)  # rows: normal, tangent1, tangent2 (world)
            # mj_contactForce: force of geom1 on geom2 in the contact frame; negate for body1.
            f_on_2 = frame.T @ wrench[:3]
            out.append(
                ContactForce(
                    position=c.pos.copy(),
                    force=-f_on_2,
                    body1=int(m.geom_bodyid[c.geom1]),
                    body2=int(m.geom_bodyid[c.geom2]),
                )
            )
        return out

    def foot_contacts(self, side: str) -> list[tuple[np.ndarray, np.ndarray]]:
        """Contacts on one foot (``"left"``/``"right"``): (point [m], force on the foot [N])."""
        return self._foot_contacts(side, self.contacts())

    def _foot_contacts(
        self, side: str, contacts: list[ContactForce]
    ) -> list[tuple[np.ndarray, np.ndarray]]:
        bodies = set(self.mm.foot_bodies[side])
        out = []
        for c in contacts:
            if c.body1 in bodies:
                out.append((c.position, c.force))
            elif c.body2 in bodies:
                out.append((c.position, -c.force))
        return out

    def foot_cop(self, sides: tuple[str, ...] = ("left", "right")) -> np.ndarray | None:
        """Centre of pressure [m], shape (3,), of the foot contacts of ``sides``; None if none.

        The ground is assumed flat at z = 0; the CoP is the point of the ground where the
        contact forces' horizontal moment vanishes. Only the feet's contacts are read (the
        runner asks every tick: reading them all cost 0.2 ms a tick in the carry).
        """
        m, d = self.mm.model, self.data
        n = d.ncon
        if n == 0:
            return None
        feet = self._feet.get(sides)
        if feet is None:
            feet = self._feet[sides] = np.zeros(m.nbody, dtype=bool)
            feet[[b for side in sides for b in self.mm.foot_bodies[side]]] = True
        con = d.contact  # each field read once: MuJoCo builds its array at every access
        b1 = m.geom_bodyid[con.geom1]
        b2 = m.geom_bodyid[con.geom2]
        frames, points = con.frame, con.pos
        on1, on2 = feet[b1], feet[b2]
        rows = np.flatnonzero((on1 | on2) & (con.efc_address >= 0))
        if rows.size == 0:
            return None
        local = np.empty((rows.size, 3))
        wrench = np.zeros(6)
        for k, i in enumerate(rows.tolist()):
            mujoco.mj_contactForce(m, d, i, wrench)
            local[k] = wrench[:3]  # force of geom1 on geom2, in the contact frame
        # to the world (frame rows: normal, tangents), and onto the foot
        F = np.einsum("kij,ki->kj", frames[rows].reshape(-1, 3, 3), local)
        F[~(on2[rows] & ~on1[rows])] *= -1.0
        fz = float(F[:, 2].sum())
        if fz <= 1e-9:
            return None
        torque = cross_rows(points[rows], F).sum(axis=0)  # about the world origin
        # The moment about (x, y, 0) has zero x and y components.
        return np.array([-torque[1] / fz, torque[0] / fz, 0.0])

    def robot_com(self) -> np.ndarray:
        """Robot centre of mass [m], shape (3,), from MuJoCo."""
        return self.data.subtree_com[self.mm.root_body_id].copy()

    def base_pose(self) -> tuple[np.ndarray, np.ndarray]:
        """Pelvis (free-flyer body) position [m] and rotation matrix, shapes (3,), (3, 3)."""
        b = self.mm.root_body_id
        return self.data.xpos[b].copy(), self.data.xmat[b].reshape(3, 3).copy()

    @property
    def object_mass(self) -> float | None:
        """True object mass [kg] in MuJoCo, or None without object."""
        b = self.mm.object_body
        return None if b is None else float(self.mm.model.body_mass[b])

    def object_pose(self) -> tuple[np.ndarray, np.ndarray] | None:
        """Object box centre [m] and rotation matrix, or None without object."""
        b = self.mm.object_body
        if b is None:
            return None
        return self.data.xpos[b].copy(), self.data.xmat[b].reshape(3, 3).copy()

    def object_com(self) -> np.ndarray | None:
        """Object centre of gravity in the world [m], shape (3,), or None."""
        b = self.mm.object_body
        return None if b is None else self.data.xipos[b].copy()
