"""The arm controller's cache entries: the outputs share one kinematics computation per state,
the model terms one per sample q_k (a discrete state refreshed at ``dynamics_rate``), ee_pose /
ee_velocity do not depend on the setpoint inputs, and the torque equals the control law
written out directly (bit for bit)."""

import numpy as np
import pytest
from pydrake.multibody.tree import JacobianWrtVariable
from pydrake.systems.analysis import Simulator

from diagrams.pose import pose_vector, rotation_error, vector_to_pose
from diagrams.station import make_station

DOWN = [0.0, np.pi, 0.0]


@pytest.fixture(scope="module")
def station(default_scenario):
    return make_station(default_scenario)


@pytest.fixture()
def ctrl(station):
    c = station.GetSubsystemByName("left_arm_controller")
    ctx = c.CreateDefaultContext()
    x = np.concatenate([c._q_nominal, np.linspace(-0.2, 0.3, 7)])
    c.GetInputPort("estimated_state").FixValue(ctx, x)
    c.GetInputPort("pose_desired").FixValue(ctx, pose_vector([0.45, 0.15, 0.95], DOWN))
    return c, ctx


def reference_torque(c, x, pose_d, K=None, D=None, W_ff=None, q_k=None):
    """The control law of CartesianImpedanceController's docstring, from scratch; the model
    terms (M, Λ, gravity, nullspace) at ``q_k`` (default: the state's own positions)."""
    plant, n = c._plant, c._n
    ctx = plant.CreateDefaultContext()
    plant.SetPositionsAndVelocities(ctx, x)
    q, v = x[:n], x[n:]
    q_k = q if q_k is None else q_k
    kctx = plant.CreateDefaultContext()
    plant.SetPositions(kctx, q_k)
    J_k = plant.CalcJacobianSpatialVelocity(kctx, JacobianWrtVariable.kV, plant.GetFrameByName(
        "tcp"), np.zeros(3), plant.world_frame(), plant.world_frame())
    tcp, world = plant.GetFrameByName("tcp"), plant.world_frame()
    X = tcp.CalcPoseInWorld(ctx)
    X_d = vector_to_pose(pose_d)
    J = plant.CalcJacobianSpatialVelocity(ctx, JacobianWrtVariable.kV, tcp, np.zeros(3),
                                          world, world)
    e = np.concatenate([rotation_error(X_d.rotation().matrix(), X.rotation().matrix()),
                        X_d.translation() - X.translation()])
    K = c._K0 if K is None else K
    M = plant.CalcMassMatrix(kctx)
    Minv_JT = np.linalg.solve(M, J_k.T)
    Lam = np.linalg.inv(J_k @ Minv_JT + 1e-6 * np.eye(6))
    if D is None:
        D = c._two_zeta * np.sqrt(np.maximum(K, 0.0) * np.maximum(np.diag(Lam), 0.0))
        D = np.maximum(D, c._D_min)
    W = K * e - D * (J @ v) + (np.zeros(6) if W_ff is None else W_ff)
    tau = J.T @ W - plant.CalcGravityGeneralizedForces(kctx)
    N = np.eye(n) - J_k.T @ (Minv_JT @ Lam).T
    tau += N @ (c._kn * (c._q_nominal - q) - c._dn * v)
    return np.clip(tau, -c._limits, c._limits), pose_d, J @ v


@pytest.mark.parametrize("inputs", ["defaults", "all optional inputs"])
def test_torque_matches_the_control_law_bit_for_bit(ctrl, inputs):
    c, ctx = ctrl
    x = c.GetInputPort("estimated_state").Eval(ctx)
    pose_d = c.GetInputPort("pose_desired").Eval(ctx)
    opt = {}
    if inputs != "defaults":
        opt = {"K": np.array([50.0, 60, 70, 800, 900, 0]), "D": np.array([5.0, 5, 5, 80, 80, 80]),
               "W_ff": np.array([0.0, 0.1, 0, 1.0, 0, -5])}
        c.GetInputPort("stiffness").FixValue(ctx, opt["K"])
        c.GetInputPort("damping").FixValue(ctx, opt["D"])
        c.GetInputPort("wrench_feedforward").FixValue(ctx, opt["W_ff"])
    tau, _, V = reference_torque(c, x, pose_d, **opt)
    np.testing.assert_array_equal(c.GetOutputPort("torque").Eval(ctx), tau)
    np.testing.assert_array_equal(c.GetOutputPort("ee_velocity").Eval(ctx), V)


def test_outputs_share_one_state_computation(ctrl):
    c, ctx = ctrl
    calls = []

    class Counting(type(c)):
        def _calc_kinematics(self, context, value):
            calls.append(context.get_time())
            super()._calc_kinematics(context, value)

    k = Counting(c._plant, c._K0, c._two_zeta / 2.0, c._q_nominal, c._kn, c._dn)
    kctx = k.CreateDefaultContext()
    k.GetInputPort("pose_desired").FixValue(kctx, c.GetInputPort("pose_desired").Eval(ctx))
    x = c.GetInputPort("estimated_state").Eval(ctx).copy()
    for step in range(3):  # a fresh state: one computation for all three outputs
        x[0] += 0.01
        k.GetInputPort("estimated_state").FixValue(kctx, x)
        for name in ("torque", "ee_pose", "ee_velocity", "torque"):
            k.GetOutputPort(name).Eval(kctx)
        assert len(calls) == step + 1
    # the model terms stay at the sample q_k (the default: the posture) until it is refreshed
    np.testing.assert_array_equal(k.GetOutputPort("torque").Eval(kctx), reference_torque(
        c, x, c.GetInputPort("pose_desired").Eval(ctx), q_k=c._q_nominal)[0])
    assert not np.array_equal(x[:7], c._q_nominal)


def test_pose_outputs_ignore_the_setpoint_inputs(ctrl):
    c, ctx = ctrl
    c.GetOutputPort("ee_pose").Eval(ctx)
    c.GetOutputPort("torque").Eval(ctx)
    c.GetInputPort("pose_desired").FixValue(ctx, pose_vector([0.5, 0.1, 0.9], DOWN))
    c.GetInputPort("stiffness").FixValue(ctx, np.full(6, 10.0))
    assert not c._kin.is_out_of_date(ctx)
    assert not c.GetOutputPort("ee_pose").cache_entry().is_out_of_date(ctx)
    assert c.GetOutputPort("torque").cache_entry().is_out_of_date(ctx)
    x = c.GetInputPort("estimated_state").Eval(ctx).copy()
    c.GetInputPort("estimated_state").FixValue(ctx, x)
    assert c._kin.is_out_of_date(ctx)


def test_each_context_has_its_own_scratch(ctrl):
    """Two contexts of one controller do not share the plant context they compute on."""
    c, ctx = ctrl
    other = c.CreateDefaultContext()
    x = c.GetInputPort("estimated_state").Eval(ctx)
    c.GetInputPort("estimated_state").FixValue(other, x + 0.05)
    c.GetInputPort("pose_desired").FixValue(other, c.GetInputPort("pose_desired").Eval(ctx))
    tau_other = c.GetOutputPort("torque").Eval(other).copy()
    pose = c.GetOutputPort("ee_pose").Eval(ctx).copy()
    tau = c.GetOutputPort("torque").Eval(ctx)
    assert c._kin.Eval(ctx).scratch is not c._kin.Eval(other).scratch
    np.testing.assert_array_equal(tau, reference_torque(
        c, x, c.GetInputPort("pose_desired").Eval(ctx))[0])
    assert not np.array_equal(tau, tau_other)
    np.testing.assert_array_equal(pose, c.GetOutputPort("ee_pose").Eval(ctx))


def test_model_terms_follow_the_sample_of_q(ctrl):
    """The periodic update samples q into q_k; the torque then uses the model at the new q."""
    c, ctx = ctrl
    x = c.GetInputPort("estimated_state").Eval(ctx).copy()
    x[:7] += 0.05
    c.GetInputPort("estimated_state").FixValue(ctx, x)
    pose_d = c.GetInputPort("pose_desired").Eval(ctx)
    stale = c.GetOutputPort("torque").Eval(ctx).copy()
    np.testing.assert_array_equal(stale, reference_torque(c, x, pose_d, q_k=c._q_nominal)[0])
    sim = Simulator(c, ctx)
    sim.Initialize()  # the initialization event samples q
    np.testing.assert_array_equal(ctx.get_discrete_state(0).value(), x[:7])
    fresh = c.GetOutputPort("torque").Eval(ctx)
    np.testing.assert_array_equal(fresh, reference_torque(c, x, pose_d)[0])
    assert not np.array_equal(fresh, stale)


def test_dynamics_rate_is_the_update_period(station):
    c = station.GetSubsystemByName("left_arm_controller")
    assert c.GetUniquePeriodicDiscreteUpdateAttribute().period_sec() == pytest.approx(0.01)
