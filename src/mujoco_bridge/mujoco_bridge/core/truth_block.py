"""Ground truth of a block of ticks: MjData copied each tick, the arithmetic done once per block.

``BipedSim.ground_truth`` builds a GroundTruth every tick, which costs a recorded in-process
tick about a fifth of its time. A recorder that writes many ticks at once only needs the
raw elements of each tick (one gather, ``MjGather``); ``TruthBlock.truth`` then computes the
same fields for all of them with array operations, in the same order of floating-point
operations as ``ground_truth`` (``test_block_recording.py`` compares the bags of both).
"""

from __future__ import annotations

import ctypes
from dataclasses import dataclass

import mujoco
import numpy as np
from numpy.typing import NDArray

from mujoco_bridge.core.robot import FEET
from mujoco_bridge.core.sim import BipedSim

F64 = NDArray[np.float64]


@dataclass
class GroundTruthBlock:
    """GroundTruth's recorded fields with a leading tick axis (``n`` ticks)."""

    trunk_position_m: F64  # (n, 3)
    trunk_quat_wxyz: F64  # (n, 4)
    trunk_linear_velocity_m_s: F64  # (n, 3), world
    trunk_angular_velocity_rad_s: F64  # (n, 3), world
    com_position_m: F64  # (n, 3)
    push_force_n: F64  # (n,)
    foot_force_n: dict[str, F64]  # (n, 3) each, world
    foot_torque_nm: dict[str, F64]  # (n, 3) each, about the ankle, world


class MjGather:
    """Chosen elements of several MjData arrays, gathered into one row with one ``np.take``.

    MuJoCo allocates mjData's fixed arrays (qpos, qvel, xpos, sensordata, ...) in one buffer
    (``nbuffer`` bytes), so one float64 view over the part that holds them addresses every
    element; the picks become indices into it. Should an array lie outside that buffer (another
    MuJoCo's layout), each array is gathered on its own instead: the same row, more calls."""

    def __init__(self, data: mujoco.MjData, picks: dict[str, tuple[str, NDArray[np.intp]]],
                 one_view: bool = True) -> None:
        """``picks``: {column name: (MjData array name, flat element indices)}; ``one_view`` False:
        gather each array on its own (what happens anyway when they do not share the buffer)."""
        self._data = data  # the views below do not keep it alive
        arrays = {name: getattr(data, name) for name, _ in picks.values()}
        self.columns: dict[str, slice] = {}
        at = 0
        for column, (_, idx) in picks.items():
            self.columns[column] = slice(at, at + len(idx))
            at += len(idx)
        self.width = at
        starts = {n: a.__array_interface__["data"][0] for n, a in arrays.items()}
        base = min(starts.values())
        fits = one_view and all(a.dtype == np.float64 and a.flags.c_contiguous and (starts[n] - base) % 8 == 0
                   and starts[n] + a.nbytes <= base + data.nbuffer for n, a in arrays.items())
        self._span: NDArray[np.float64] | None = None
        self._parts: list[tuple[NDArray[np.float64], NDArray[np.intp], slice]] = []
        if fits:
            count = max((starts[n] + a.nbytes - base) // 8 for n, a in arrays.items())
            span = np.ctypeslib.as_array((ctypes.c_double * count).from_address(base))
            span.flags.writeable = False
            self._span = span
            self._index = np.concatenate([(starts[n] - base) // 8 + idx for n, idx in picks.values()]).astype(np.intp)
        else:
            self._parts = [(arrays[n].reshape(-1), idx, self.columns[c]) for c, (n, idx) in picks.items()]

    def into(self, row: NDArray[np.float64]) -> None:
        """The picked elements now, into ``row`` (``width`` floats, contiguous)."""
        if self._span is not None:
            self._span.take(self._index, out=row)
        else:
            for src, idx, cols in self._parts:
                src.take(idx, out=row[cols])


class TruthBlock:
    """Copies what ``ground_truth`` reads from ``sim.data`` at each ``capture``, up to ``capacity`` ticks."""

    def __init__(self, sim: BipedSim, capacity: int) -> None:
        d, ix = sim.data, sim.truth_index
        self.index = ix
        feet, ankles, trunk = list(ix.foot_bodies), list(ix.ankle_joints), ix.trunk

        def rows_of(array: str, items: list[int]) -> tuple[str, NDArray[np.intp]]:
            width = getattr(d, array).shape[1]
            return array, (np.array(items)[:, None] * width + np.arange(width)).ravel().astype(np.intp)

        picks = {
            "qpos": ("qpos", np.arange(d.qpos.size, dtype=np.intp)),
            "qvel": ("qvel", np.arange(d.qvel.size, dtype=np.intp)),
            "foot_wrench": rows_of("cfrc_ext", feet),  # FEET order, torque then force
            "com": rows_of("subtree_com", [trunk]),
            "ankle_anchor": rows_of("xanchor", ankles),
            "trunk_position": rows_of("xpos", [trunk]),
            "com_sensor": ("sensordata", np.arange(ix.com_adr, ix.com_adr + 3, dtype=np.intp)),
            "push": ("xfrc_applied", np.array([trunk * 6], dtype=np.intp)),
        }
        if ix.is_3d:
            picks["trunk_xmat"] = rows_of("xmat", [trunk])
        self.gather = MjGather(d, picks)
        self.rows = np.zeros((capacity, self.gather.width))

    def capture(self, row: int) -> None:
        """The simulation's current state into ``row``."""
        self.gather.into(self.rows[row])

    def move(self, src_row: int, dst_row: int) -> None:
        self.rows[dst_row] = self.rows[src_row]

    def truth(self, n: int) -> GroundTruthBlock:
        """The first ``n`` rows' ground truth (as ``BipedSim.ground_truth`` would have given)."""
        ix, rows = self.index, self.rows[:n]

        def col(name: str) -> NDArray[np.float64]:
            return rows[:, self.gather.columns[name]]

        qpos, qvel, com = col("qpos"), col("qvel"), col("com")
        wrenches, anchors = col("foot_wrench").reshape(n, 2, 6), col("ankle_anchor").reshape(n, 2, 3)
        forces, torques = {}, {}
        for k, foot in enumerate(FEET):
            w = wrenches[:, k]  # torque, then force, about the subtree CoM
            tx, ty, tz, fx, fy, fz = w.T
            lx, ly, lz = (com - anchors[:, k]).T
            forces[foot] = w[:, 3:6]
            # moved from the CoM to the ankle: + lever x force (ground_truth's operation order)
            torques[foot] = np.stack((tx + ly * fz - lz * fy, ty + lz * fx - lx * fz, tz + lx * fy - ly * fx), -1)
        if ix.is_3d:
            quat = qpos[:, 3:7]
            m = col("trunk_xmat").reshape(n, 3, 3)
            omega = np.matmul(m, qvel[:, 3:6, None])[..., 0]  # body-frame rates to world
            linear = qvel[:, 0:3]
        else:
            half = 0.5 * qpos[:, ix.root_pitch_qpos]
            zero = np.zeros(n)
            quat = np.stack((np.cos(half), zero, np.sin(half), zero), -1)
            x, z, pitch = ix.root_dofs
            omega = np.stack((zero, qvel[:, pitch], zero), -1)
            linear = np.stack((qvel[:, x], zero, qvel[:, z]), -1)
        return GroundTruthBlock(
            trunk_position_m=col("trunk_position"),
            trunk_quat_wxyz=quat,
            trunk_linear_velocity_m_s=linear,
            trunk_angular_velocity_rad_s=omega,
            com_position_m=col("com_sensor"),
            push_force_n=col("push")[:, 0],
            foot_force_n=forces,
            foot_torque_nm=torques,
        )
