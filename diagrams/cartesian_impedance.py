"""Cartesian impedance controller of one 7-DoF arm (the LWR's Cartesian impedance mode)."""

import functools

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import JacobianWrtVariable
from pydrake.systems.framework import BasicVector, LeafSystem, ValueProducer

from diagrams.control_plant import effort_limits
from diagrams.pose import pose_to_vector, rotation_error, vector_to_pose

# np.linalg.solve / np.linalg.inv minus their Python-level argument checks and errstate: the
# same LAPACK gufuncs, so bit for bit the same results. They run at every plant step, where
# (caches cold from the contact solver) the wrappers cost several times the factorisations.
# The matrices here are never singular (M is SPD, J M⁻¹ Jᵀ is regularised); a NaN state gives
# NaN torques, as before, which the plant rejects.
try:
    from numpy.linalg import _umath_linalg

    _solve = functools.partial(_umath_linalg.solve, signature="dd->d")
    _inv = functools.partial(_umath_linalg.inv, signature="d->d")
except (ImportError, AttributeError):  # pragma: no cover - a numpy without the gufuncs
    _solve, _inv = np.linalg.solve, np.linalg.inv


class CartesianImpedanceController(LeafSystem):
    """τ = Jᵀ(K e − D V + W_ff) − τ_g + N (K_n (q_n − q) − D_n v), clipped to effort limits.

    e is the SE(3) pose error of the tool centre point (TCP) in world axes ([rotation vector,
    position]), V = J v the TCP spatial velocity, N = I − Jᵀ J̄ᵀ the dynamically consistent
    nullspace projector (J̄ = M⁻¹ Jᵀ Λ), τ_g the gravity torque of arm and hand, Λ the
    task-space inertia (it sets the default damping). Gains are per axis, world-aligned, and
    can change at any time through the input ports.

    Two rates: the pose, J and V are computed from the arm state at every evaluation (every
    plant step); the model terms (M, Λ, τ_g, N) from a sample q_k of the arm's positions,
    a discrete state refreshed at ``dynamics_rate`` Hz (and at initialization), as a real
    controller's model update runs slower than its servo loop. They change little within a
    sample period (10 ms at 100 Hz) and cost most of the controller's time.

    Input ports:
        estimated_state (14): arm q (rad) and v (rad/s).
        pose_desired (7): TCP target [qw, qx, qy, qz, x, y, z] (unit quaternion, m), world.
        stiffness (6, optional): [rot x, y, z (N·m/rad), trans x, y, z (N/m)];
            default from the constructor.
        damping (6, optional): N·m·s/rad and N·s/m; default 2 ζ sqrt(K_i Λ_ii), at least
            1 N·m·s/rad and 40 N·s/m.
        wrench_feedforward (6, optional): wrench the TCP applies to the environment,
            [torque (N·m), force (N)], world axes; default 0.
    Output ports:
        torque (7): joint torques (N·m).
        ee_pose (7): measured TCP pose [qw, qx, qy, qz, x, y, z].
        ee_velocity (6): measured TCP spatial velocity [ω (rad/s), v (m/s)], world.
    """

    def __init__(
        self,
        control_plant: MultibodyPlant,
        stiffness,
        damping_ratio: float,
        posture,
        nullspace_stiffness: float,
        nullspace_damping: float,
        dynamics_rate: float = 100.0,
    ):
        super().__init__()
        self._plant = control_plant
        self._tcp = control_plant.GetFrameByName("tcp")
        self._world = control_plant.world_frame()
        self._K0 = np.asarray(stiffness, float)
        self._two_zeta = 2.0 * float(damping_ratio)
        self._q_nominal = np.asarray(posture, float)
        self._kn = float(nullspace_stiffness)
        self._dn = float(nullspace_damping)
        self._limits = effort_limits(control_plant)
        self._neg_limits = -self._limits
        # Damping floor, so that an axis with zero stiffness (force control) stays damped.
        self._D_min = np.array([1.0, 1.0, 1.0, 40.0, 40.0, 40.0])
        n = control_plant.num_positions()
        self._n = n
        self._zero3, self._zero6 = np.zeros(3), np.zeros(6)
        self._reg = 1e-6 * np.eye(6)
        self._eye_n = np.eye(n)
        self._state = self.DeclareVectorInputPort("estimated_state", 2 * n)
        # q_k: the positions the model terms are computed at (default: the posture).
        self._q_k = self.DeclareDiscreteState(self._q_nominal.copy())
        self.DeclarePeriodicDiscreteUpdateEvent(1.0 / float(dynamics_rate), 0.0, self._sample_q)
        self.DeclareInitializationDiscreteUpdateEvent(self._sample_q)
        self._pose_desired = self.DeclareVectorInputPort("pose_desired", 7)
        self._stiffness = self.DeclareVectorInputPort("stiffness", 6)
        self._damping = self.DeclareVectorInputPort("damping", 6)
        self._wrench_ff = self.DeclareVectorInputPort("wrench_feedforward", 6)
        # Everything that depends on the arm's state alone, computed once per state and shared
        # by the three outputs.
        self._kin = self.DeclareCacheEntry(
            "arm kinematics",
            ValueProducer(allocate=self._allocate_kinematics, calc=self._calc_kinematics),
            {self._state.ticket()},
        )
        # The model terms, computed once per sample q_k.
        self._dyn = self.DeclareCacheEntry(
            "arm dynamics at q_k",
            ValueProducer(allocate=self._allocate_dynamics, calc=self._calc_dynamics),
            {self.discrete_state_ticket(self._q_k)},
        )
        # Everything that depends on the setpoint inputs alone (they change at the skill
        # driver's rate, not at every plant step).
        self._setpoint = self.DeclareCacheEntry(
            "setpoint",
            ValueProducer(allocate=lambda: AbstractValue.Make(_Setpoint.empty()),
                          calc=self._calc_setpoint),
            {self._pose_desired.ticket(), self._stiffness.ticket(), self._damping.ticket(),
             self._wrench_ff.ticket()},
        )
        self.DeclareVectorOutputPort(
            "torque", n, self._calc_torque,
            {self._kin.ticket(), self._dyn.ticket(), self._setpoint.ticket()})
        self.DeclareVectorOutputPort("ee_pose", 7, self._calc_pose, {self._kin.ticket()})
        self.DeclareVectorOutputPort("ee_velocity", 6, self._calc_velocity,
                                     {self._kin.ticket()})

    # ---- the state-dependent cache entries -----------------------------------------------
    def _sample_q(self, context, discrete_state) -> None:
        discrete_state.set_value(self._q_k, self._state.Eval(context)[: self._n])

    def _allocate_kinematics(self) -> AbstractValue:
        return AbstractValue.Make(_ArmKinematics(self._plant.CreateDefaultContext()))

    def _calc_kinematics(self, context, value: AbstractValue) -> None:
        k: _ArmKinematics = value.get_mutable_value()
        plant, ctx = self._plant, k.scratch
        x = self._state.Eval(context)
        plant.SetPositionsAndVelocities(ctx, x)
        X = self._tcp.CalcPoseInWorld(ctx)
        X_34 = X.GetAsMatrix34()
        k.X, k.R, k.p = X, X_34[:, :3], X_34[:, 3]
        J = plant.CalcJacobianSpatialVelocity(
            ctx, JacobianWrtVariable.kV, self._tcp, self._zero3, self._world, self._world)
        k.q, k.v = x[: self._n], x[self._n:]
        k.J, k.V = J, J @ k.v

    def _allocate_dynamics(self) -> AbstractValue:
        return AbstractValue.Make(_ArmDynamics(self._plant.CreateDefaultContext()))

    def _calc_dynamics(self, context, value: AbstractValue) -> None:
        d: _ArmDynamics = value.get_mutable_value()
        plant, ctx = self._plant, d.scratch
        plant.SetPositions(ctx, context.get_discrete_state(self._q_k).value())
        J = plant.CalcJacobianSpatialVelocity(
            ctx, JacobianWrtVariable.kV, self._tcp, self._zero3, self._world, self._world)
        M = plant.CalcMassMatrix(ctx)
        Minv_JT = _solve(M, J.T)
        Lam = _inv(J @ Minv_JT + self._reg)  # task-space inertia Λ
        d.Lam_diag = np.maximum(Lam.diagonal(), 0.0)
        d.tau_g = plant.CalcGravityGeneralizedForces(ctx)
        # Dynamically consistent nullspace: the posture torque neither accelerates the TCP
        # nor shows up as a static TCP force.
        J_bar = Minv_JT @ Lam
        d.N = self._eye_n - J.T @ J_bar.T

    def _calc_setpoint(self, context, value: AbstractValue) -> None:
        X_d = vector_to_pose(self._pose_desired.Eval(context))
        port = self._stiffness
        K = port.Eval(context) if port.HasValue(context) else self._K0
        port = self._damping
        D = port.Eval(context) if port.HasValue(context) else None
        port = self._wrench_ff
        W_ff = port.Eval(context) if port.HasValue(context) else self._zero6
        value.set_value(_Setpoint(X_d.rotation().matrix(), X_d.translation(), K,
                                  np.maximum(K, 0.0), D, W_ff))

    # ---- outputs ------------------------------------------------------------------------
    def _calc_pose(self, context, output: BasicVector):
        output.SetFromVector(pose_to_vector(self._kin.Eval(context).X))

    def _calc_velocity(self, context, output: BasicVector):
        output.SetFromVector(self._kin.Eval(context).V)

    def _calc_torque(self, context, output: BasicVector):
        k: _ArmKinematics = self._kin.Eval(context)
        d: _ArmDynamics = self._dyn.Eval(context)
        sp: _Setpoint = self._setpoint.Eval(context)
        e = np.concatenate([rotation_error(sp.R_d, k.R), sp.p_d - k.p])
        D = sp.D
        if D is None:
            D = self._two_zeta * np.sqrt(sp.K_pos * d.Lam_diag)
            D = np.maximum(D, self._D_min)
        W = sp.K * e - D * k.V + sp.W_ff
        tau = k.J.T @ W - d.tau_g
        tau += d.N @ (self._kn * (self._q_nominal - k.q) - self._dn * k.v)
        np.maximum(tau, self._neg_limits, out=tau)
        np.minimum(tau, self._limits, out=tau)
        output.SetFromVector(tau)


class _ArmKinematics:
    """The controller's per-state quantities (a cache entry's value).

    ``scratch`` is a context of the control plant owned by this cache value (so each Context
    of the controller has its own); the rest is derived from the arm state: TCP pose (transform,
    rotation matrix, position), q and v, the TCP Jacobian J and spatial velocity V = J v.
    """

    __slots__ = ("scratch", "X", "R", "p", "q", "v", "J", "V")

    def __init__(self, scratch):
        self.scratch = scratch
        self.X = self.R = self.p = self.q = self.v = self.J = self.V = None


class _ArmDynamics:
    """The model terms at the sample q_k (a cache entry's value; its own ``scratch``): the
    non-negative diagonal of the task-space inertia Λ, the gravity torque and the nullspace
    projector N."""

    __slots__ = ("scratch", "Lam_diag", "tau_g", "N")

    def __init__(self, scratch):
        self.scratch = scratch
        self.Lam_diag = self.tau_g = self.N = None


class _Setpoint:
    """The setpoint inputs as the torque uses them (a cache entry's value): TCP target
    rotation ``R_d`` and position ``p_d``, stiffness ``K`` (input or default) and max(K, 0),
    damping ``D`` (None: from K and Λ), feed-forward wrench ``W_ff`` (input or 0)."""

    __slots__ = ("R_d", "p_d", "K", "K_pos", "D", "W_ff")

    def __init__(self, R_d, p_d, K, K_pos, D, W_ff):
        self.R_d, self.p_d, self.K, self.K_pos, self.D, self.W_ff = R_d, p_d, K, K_pos, D, W_ff

    @staticmethod
    def empty() -> "_Setpoint":
        return _Setpoint(np.eye(3), np.zeros(3), np.zeros(6), np.zeros(6), None, np.zeros(6))
