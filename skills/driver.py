"""The skill driver: a LeafSystem that turns a :class:`~skills.phases.Program` into setpoints."""

import copy

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix
from pydrake.systems.framework import BasicVector, LeafSystem

from diagrams.pose import pose_to_vector, vector_to_pose
from skills.phases import (
    HAND_POSTURES,
    IDLE_HAND,
    ArmTarget,
    Phase,
    Program,
    min_jerk,
    phase_condition,
)


def _slerp(q0: np.ndarray, q1: np.ndarray, s: float) -> np.ndarray:
    if np.dot(q0, q1) < 0:
        q1 = -q1
    d = float(np.clip(np.dot(q0, q1), -1.0, 1.0))
    if d > 0.9995:
        q = q0 + s * (q1 - q0)
    else:
        th = np.arccos(d)
        q = (np.sin((1 - s) * th) * q0 + np.sin(s * th) * q1) / np.sin(th)
    return q / np.linalg.norm(q)


# Frames whose targets are offsets from the arm's target when the phase starts.
RELATIVE_FRAMES = ("start", "start_object")


def robot_aligned_yaw(yaw: float) -> float:
    """The object frame skills use: the camera's yaw reduced modulo 90° to [−45°, 45°).

    Its −x side is the object edge that faces the robot, whichever edge that is.
    """
    return float((yaw + np.pi / 4) % (np.pi / 2) - np.pi / 4)


def outline_in_object_frame(size, yaw: float) -> np.ndarray:
    """The body outline's extents along the skills' object frame: the camera's yaw ``yaw``
    reduced modulo 90° (:func:`robot_aligned_yaw`) turns the frame by 0 or ±90° from the
    body's, in which case its x and y extents swap."""
    size = np.asarray(size, float).copy()
    turn = (yaw - robot_aligned_yaw(yaw)) % np.pi
    if abs(turn - np.pi / 2) < np.pi / 4:
        size[[0, 1]] = size[[1, 0]]
    return size


def _copy_arrays(d: dict | None) -> dict | None:
    return None if d is None else {k: v.copy() for k, v in d.items()}


class ArmCommand:
    """What the driver commands one arm now: TCP target ``pose`` (pose vector), stiffness
    ``K`` (6), feed-forward wrench ``W`` (6), ``hand`` joint targets (7, rad)."""

    __slots__ = ("pose", "K", "W", "hand")

    def __init__(self, pose: np.ndarray, K: np.ndarray, W: np.ndarray, hand: np.ndarray):
        self.pose, self.K, self.W, self.hand = pose, K, W, hand

    def copy(self) -> "ArmCommand":
        return ArmCommand(self.pose.copy(), self.K.copy(), self.W.copy(), self.hand.copy())

    def __getitem__(self, key: str) -> np.ndarray:  # read access as in the old dict memory
        return getattr(self, key)


class DriverMemory:
    """The driver's run-time memory: its one abstract state.

    ``program`` (None when idle), ``phase`` (index; −1 before the first tick), ``t0`` (start
    of the phase, s), ``cmd`` ({arm: :class:`ArmCommand`}), ``pose_from``/``pose_to`` and
    ``hand_from``/``hand_to`` ({arm: array}: the current phase's interpolation ends),
    ``object`` and ``item`` (the cameras' [x, y, z, yaw] of the object and of its item, the
    skill's frames ``object`` and ``item``; None until read), ``object_size`` (the outline's
    extent along the ``object`` frame's axes), ``windows``
    ([[t_start, t_end or None]] of the logged phases), ``events`` ([(name, t)]), ``done``,
    ``felt`` ({arm: TCP z} when the last ``measure`` phase ended; None before), ``load``
    (the load the hands carried then, N; None before), ``turn`` (the change of the camera's
    yaw between its last two reads, modulo 90° in [−45°, 45°), deg; None before the second).

    Drake copies abstract state on every update (``Value.Clone``/``SetFrom`` use deepcopy);
    ``__deepcopy__`` copies exactly the mutable parts (arrays, lists, dicts) and shares the
    program, which is immutable once running (see ``Program.__deepcopy__``). Item access
    (``m["done"]``, ``m["cmd"]["left"]["pose"]``) reads the fields like the old dict memory.
    """

    __slots__ = ("program", "phase", "t0", "cmd", "pose_from", "pose_to", "hand_from",
                 "hand_to", "object", "object_size", "item", "windows", "events", "done",
                 "felt", "load", "turn")
    _ALIASES = {"from": "pose_from", "to": "pose_to"}

    def __init__(self, cmd: dict[str, ArmCommand]):
        self.program: Program | None = None
        self.phase, self.t0 = 0, 0.0
        self.cmd = cmd
        self.pose_from = self.pose_to = self.hand_from = self.hand_to = None
        self.object: np.ndarray | None = None
        self.object_size: np.ndarray | None = None
        self.item: np.ndarray | None = None
        self.windows: list[list] = []
        self.events: list[tuple[str, float]] = []
        self.done = True
        self.felt: dict[str, float] | None = None
        self.load: float | None = None
        self.turn: float | None = None

    def __deepcopy__(self, memo) -> "DriverMemory":
        m = DriverMemory.__new__(DriverMemory)
        m.program, m.phase, m.t0, m.done = self.program, self.phase, self.t0, self.done
        m.cmd = {a: c.copy() for a, c in self.cmd.items()}
        m.pose_from, m.pose_to = _copy_arrays(self.pose_from), _copy_arrays(self.pose_to)
        m.hand_from, m.hand_to = _copy_arrays(self.hand_from), _copy_arrays(self.hand_to)
        m.object = None if self.object is None else self.object.copy()
        m.object_size = None if self.object_size is None else self.object_size.copy()
        m.item = None if self.item is None else self.item.copy()
        m.windows = [list(w) for w in self.windows]
        m.events = list(self.events)  # (str, float) tuples
        m.felt = None if self.felt is None else dict(self.felt)
        m.load, m.turn = self.load, self.turn
        return m

    def __getitem__(self, key: str):
        return getattr(self, self._ALIASES.get(key, key))


class SkillDriver(LeafSystem):
    """Runs skill programs phase by phase, at ``period`` seconds, reacting to wrist forces.

    All run-time memory (program, phase index, phase start, targets, the object's pose at the
    start of the skill, which phases were logged) lives in one abstract state of the Context,
    a :class:`DriverMemory`.

    Input ports, per arm ``a``:
        a_arm.ee_pose (7), a_arm.wrench (6): the station's measurements.
    and ``object_pose`` (4), ``item_pose`` (4): the cameras' [x, y, z, yaw mod π] of the
    object and of the item a skill carries (zeros where there is none); ``object_size`` (3):
    the camera outline's extent along the object body's axes (for ``anchor``);
    ``object_tilt`` (1): the camera's slant of the object's face from level (deg, for
    ``tilt`` guards).
    Output ports, per arm ``a``:
        a_arm.pose_desired (7), a_arm.stiffness (6), a_arm.wrench_feedforward (6),
        a_hand.position_desired (7, rad).
    """

    def __init__(self, arms, default_stiffness, period: float = 0.01):
        super().__init__()
        self._arms = list(arms)
        self._K0 = np.asarray(default_stiffness, float)
        self._in = {}
        for a in self._arms:
            self._in[a] = (
                self.DeclareVectorInputPort(f"{a}_arm.ee_pose", 7),
                self.DeclareVectorInputPort(f"{a}_arm.wrench", 6),
            )
        self._obj = self.DeclareVectorInputPort("object_pose", 4)
        self._item = self.DeclareVectorInputPort("item_pose", 4)
        self._size = self.DeclareVectorInputPort("object_size", 3)
        self._tilt = self.DeclareVectorInputPort("object_tilt", 1)
        self._state = self.DeclareAbstractState(AbstractValue.Make(self.idle_memory()))
        self.DeclarePeriodicUnrestrictedUpdateEvent(period, 0.0, self._update)
        deps = {self.abstract_state_ticket(self._state)}
        for a in self._arms:
            for port, size, key in (("arm.pose_desired", 7, "pose"), ("arm.stiffness", 6, "K"),
                                    ("arm.wrench_feedforward", 6, "W"),
                                    ("hand.position_desired", 7, "hand")):
                self.DeclareVectorOutputPort(
                    f"{a}_{port}", size, lambda c, o, a=a, key=key: self._out(c, o, a, key),
                    deps)

    # ---- memory -------------------------------------------------------------------------
    def idle_memory(self, poses: dict | None = None) -> DriverMemory:
        """Memory of a driver that holds each arm at ``poses`` (pose vectors)."""
        cmd = {}
        for a in self._arms:
            pose = poses[a] if poses else pose_to_vector(RigidTransform())
            cmd[a] = ArmCommand(np.asarray(pose, float), self._K0.copy(), np.zeros(6),
                                np.deg2rad(HAND_POSTURES[IDLE_HAND]))
        return DriverMemory(cmd)

    def memory(self, context) -> DriverMemory:
        return context.get_abstract_state(self._state).get_value()

    def start(self, context, program: Program) -> None:
        """Begin ``program`` at the context's time (the object pose is read at the next tick)."""
        m = copy.deepcopy(self.memory(context))
        m.program, m.phase, m.t0 = program, -1, context.get_time()
        m.object = m.item = None
        m.windows, m.events, m.done, m.felt, m.load, m.turn = [], [], False, None, None, None
        context.get_mutable_abstract_state(self._state).set_value(m)

    # ---- update -------------------------------------------------------------------------
    def _world_force(self, context, arm: str) -> np.ndarray:
        pose_port, wrench_port = self._in[arm]
        R = vector_to_pose(pose_port.Eval(context)).rotation().matrix()
        return R @ wrench_port.Eval(context)[3:]

    def _goal(self, target: ArmTarget, m: DriverMemory, arm: str) -> np.ndarray:
        if target.rpy:
            rpy = RollPitchYaw(np.deg2rad(target.rpy))
        else:
            relative = target.frame in RELATIVE_FRAMES
            rpy = RollPitchYaw([0.0, 0.0, 0.0] if relative else [0, np.pi, 0])
        if target.frame == "world":
            X = RigidTransform(rpy, target.xyz)
        elif target.frame in ("object", "item", "object_axes"):
            x, y, z, yaw = m.item if target.frame == "item" else m.object
            # object_axes: the object's centre with the robot's axes, i.e. the object frame
            # turned to the nearest axis (a target there squares a book lying askew)
            yaw = 0.0 if target.frame == "object_axes" else robot_aligned_yaw(yaw)
            X_WO = RigidTransform(RotationMatrix.MakeZRotation(yaw), [x, y, z])
            X = X_WO @ RigidTransform(rpy, self._offset(target, m))
        elif target.frame in RELATIVE_FRAMES:
            X0 = vector_to_pose(m.cmd[arm].pose)
            d = np.asarray(target.xyz, float)
            if target.frame == "start_object":  # the offset along the object's axes
                d = RotationMatrix.MakeZRotation(robot_aligned_yaw(m.object[3])) @ \
                    self._offset(target, m)
            X = RigidTransform(X0.rotation() @ RotationMatrix(rpy), X0.translation() + d)
        else:
            raise ValueError(f"unknown reference frame '{target.frame}'")
        return pose_to_vector(X)

    @staticmethod
    def _offset(target: ArmTarget, m: DriverMemory) -> np.ndarray:
        """``xyz`` grown with the camera outline, along the object axes: ``anchor`` half
        extents, ``per_depth`` depths and ``per_thickness`` thicknesses (only the object
        frames allow them; in ``object`` the anchor thus shifts the frame's origin)."""
        d = np.asarray(target.xyz, float)
        if any(target.anchor) or any(target.per_depth) or any(target.per_thickness):
            size = m.object_size
            d = d + (0.5 * np.asarray(target.anchor, float) * size
                     + np.asarray(target.per_depth, float) * size[0]
                     + np.asarray(target.per_thickness, float) * size[2])
        return d

    def _observe(self, m: DriverMemory, context) -> None:
        before = None if m.object is None else float(m.object[3])
        m.object = np.array(self._obj.Eval(context))
        if before is not None:
            m.turn = float(np.degrees(robot_aligned_yaw(float(m.object[3]) - before)))
        m.item = np.array(self._item.Eval(context))
        m.object_size = outline_in_object_frame(self._size.Eval(context), m.object[3])

    def _enter(self, m: DriverMemory, index: int, t: float, context) -> None:
        prog: Program = m.program
        m.phase, m.t0 = index, t
        if index >= len(prog.phases):
            m.done = True
            return
        phase: Phase = prog.phases[index]
        if phase.reobserve:
            self._observe(m, context)
        if not phase_condition(phase.when, m.object_size, m.felt, m.turn):
            m.events.append((f"skip:{phase.name}", t))
            self._enter(m, index + 1, t, context)
            return
        m.events.append((phase.name, t))
        m.pose_from = {a: m.cmd[a].pose.copy() for a in self._arms}
        m.hand_from = {a: m.cmd[a].hand.copy() for a in self._arms}
        m.pose_to, m.hand_to = {}, {}
        for a in self._arms:
            tgt = phase.arms.get(a)
            cmd = m.cmd[a]
            if tgt is None or tgt.hold:
                m.pose_to[a] = cmd.pose.copy()
                m.hand_to[a] = cmd.hand.copy()
                continue
            m.pose_to[a] = self._goal(tgt, m, a)
            if tgt.stiffness:
                cmd.K = np.asarray(tgt.stiffness, float)
            cmd.W = np.asarray(tgt.wrench, float)
            if tgt.wrench_per_load:
                cmd.W = cmd.W + np.asarray(tgt.wrench_per_load, float) * (m.load or 0.0)
            if tgt.hand_deg:
                m.hand_to[a] = np.deg2rad(tgt.hand_deg)
            elif tgt.hand:
                m.hand_to[a] = np.deg2rad(HAND_POSTURES[tgt.hand])
            else:
                m.hand_to[a] = cmd.hand.copy()
        if phase.log:
            m.windows.append([t, None])

    def _update(self, context, state):
        # ``state`` holds Drake's copy of the context's state: the memory is updated in place.
        m: DriverMemory = state.get_mutable_abstract_state(self._state).get_value()
        if m.done:
            return
        t = context.get_time()
        if m.object is None:
            self._observe(m, context)
        prog: Program = m.program
        if m.phase < 0:
            self._enter(m, 0, t, context)
        while not m.done:
            phase = prog.phases[m.phase]
            tau = t - m.t0
            fired = False
            g = phase.guard
            if g is not None and tau > 0.0:
                f = (float(self._tilt.Eval(context)[0]) if g.signal == "tilt"
                     else self._world_force(context, g.arm)[g.axis])
                fired = (g.above is not None and f > g.above) or (
                    g.below is not None and f < g.below)
            if tau + 1e-9 < phase.duration and not fired:
                s = min_jerk(tau / max(phase.duration, 1e-9))
                for a in self._arms:
                    p0, p1 = m.pose_from[a], m.pose_to[a]
                    cmd = m.cmd[a]
                    cmd.pose = np.concatenate(
                        [_slerp(p0[:4], p1[:4], s), p0[4:] + s * (p1[4:] - p0[4:])])
                    h0, h1 = m.hand_from[a], m.hand_to[a]
                    cmd.hand = h0 + s * (h1 - h0)
                break
            # Phase over: hold where the target got to (on a guard) or reached.
            if not fired:
                for a in self._arms:
                    m.cmd[a].pose = m.pose_to[a].copy()
                    m.cmd[a].hand = m.hand_to[a].copy()
            else:
                if g.signal == "force":
                    # Stop on contact: the guarded arm's target becomes where it is now.
                    m.cmd[g.arm].pose = np.array(self._in[g.arm][0].Eval(context))
                m.events.append((f"guard:{phase.name}", t))
            if phase.log and m.windows:
                m.windows[-1][1] = t
            if phase.measure:
                m.felt = {a: float(self._in[a][0].Eval(context)[6]) for a in self._arms}
                m.load = -float(sum(self._world_force(context, a)[2] for a in self._arms))
            self._enter(m, m.phase + 1, t, context)

    def _out(self, context, output: BasicVector, arm: str, key: str):
        output.SetFromVector(getattr(self.memory(context).cmd[arm], key))
