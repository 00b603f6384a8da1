"""A persistent simulated world (station + skill driver) that runs skills one after another."""

import time

import numpy as np
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.math import SpatialVelocity
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder, EventStatus
from pydrake.systems.primitives import ConstantVectorSource

from diagrams.pose import yaw_of
from diagrams.scenario import Scenario
from diagrams.station import make_station, table_height
from skills.driver import SkillDriver
from skills.phases import Program
from tasks.vocabulary import HapticLog, SkillRun


class World:
    """Station + driver + simulator; the object stays wherever the last skill left it.

    ``object_params``: the task's object (``models.book.BookParams`` by default, or
    ``models.box.BoxParams``: the box, its lid and the cube; see ``models.objects``).
    ``meshcat``: visualize (and allow recording) in this Meshcat. The experimenter's
    ground truth (:meth:`object_pose`, :meth:`body_pose`) is for evaluation and studies,
    never for skills; skills see the cameras (:meth:`views`).
    """

    def __init__(self, scenario: Scenario, object_params=None, meshcat=None,
                 settle: float = 0.3):
        from models.book import BookParams
        from models.objects import object_kind

        self.scenario = scenario
        self.object_params = object_params if object_params is not None else BookParams()
        self.kind = object_kind(self.object_params) if scenario.add_object else None
        builder = DiagramBuilder()
        station = builder.AddNamedSystem("station", make_station(scenario, meshcat,
                                                                 self.object_params))
        driver = builder.AddNamedSystem(
            "driver", SkillDriver(scenario.arms, scenario.arm_gains.stiffness)
        )
        for a in scenario.arms:
            for port in ("ee_pose", "wrench"):
                builder.Connect(station.GetOutputPort(f"{a}_arm.{port}"),
                                driver.GetInputPort(f"{a}_arm.{port}"))
            for port in ("pose_desired", "stiffness", "wrench_feedforward"):
                builder.Connect(driver.GetOutputPort(f"{a}_arm.{port}"),
                                station.GetInputPort(f"{a}_arm.{port}"))
            builder.Connect(driver.GetOutputPort(f"{a}_hand.position_desired"),
                            station.GetInputPort(f"{a}_hand.position_desired"))
        # The cameras' views: from the station when it has the object (or item), else zeros.
        self._views = [role for role in ("object", "item")
                       if station.HasOutputPort(f"{role}.visible_pose")]
        for source, sink, size in (("object.visible_pose", "object_pose", 4),
                                   ("item.visible_pose", "item_pose", 4),
                                   ("object.visible_size", "object_size", 3),
                                   ("object.visible_tilt", "object_tilt", 1)):
            if station.HasOutputPort(source):
                builder.Connect(station.GetOutputPort(source), driver.GetInputPort(sink))
            else:
                zero = builder.AddSystem(ConstantVectorSource(np.zeros(size)))
                builder.Connect(zero.get_output_port(), driver.GetInputPort(sink))
        self.diagram = builder.Build()
        self.station, self.driver = station, driver
        self.meshcat = meshcat
        self.plant = station.GetSubsystemByName("plant")
        self.logger = station.GetSubsystemByName("haptic_logger")
        self.simulator = Simulator(self.diagram)
        self.simulator.set_target_realtime_rate(0.0)
        self.context = self.simulator.get_mutable_context()
        from pydrake.common import RandomGenerator

        self.diagram.SetRandomContext(self.context, RandomGenerator(scenario.random_seed))
        self._station_ctx = station.GetMyContextFromRoot(self.context)
        self._plant_ctx = self.plant.GetMyContextFromRoot(self.context)
        self._driver_ctx = driver.GetMyMutableContextFromRoot(self.context)
        poses = {a: station.GetOutputPort(f"{a}_arm.ee_pose").Eval(self._station_ctx)
                 for a in scenario.arms}
        self._driver_ctx.SetAbstractState(0, driver.idle_memory(poses))
        self.simulator.Initialize()
        self.table_z = table_height(self.plant, self._plant_ctx)
        self.healthy, self.reason = True, ""
        if settle > 0:
            self._advance(settle)

    # ---- ground truth (experimenter only) -----------------------------------------------
    def body_pose(self, name: str) -> RigidTransform:
        """True pose of a body in world (experimenter's ground truth, not for skills)."""
        return self.plant.EvalBodyPoseInWorld(self._plant_ctx, self.plant.GetBodyByName(name))

    def object_pose(self) -> RigidTransform:
        """True pose of the object's body (the book, the box) in world."""
        return self.body_pose(self.kind.body)

    def object_yaw_deg(self) -> float:
        """True object yaw in degrees, (−180, 180]."""
        return float(np.rad2deg(yaw_of(self.object_pose())))

    def set_body_poses(self, poses: dict[str, RigidTransform]) -> None:
        """Put bodies at ``poses`` (a supervisor's hand), at rest."""
        for name, X in poses.items():
            body = self.plant.GetBodyByName(name)
            self.plant.SetFreeBodyPose(self._plant_ctx, body, X)
            self.plant.SetFreeBodySpatialVelocity(
                self._plant_ctx, body, SpatialVelocity(np.zeros(3), np.zeros(3)))
        # Re-initialise so the plant's sampled outputs (and lagged contact data) are
        # recomputed for the new state.
        self.simulator.Initialize()

    def on_table(self, x: float, y: float, yaw_deg: float = 0.0, z: float = 1e-4
                 ) -> RigidTransform:
        """A pose ``z`` above the table top at (x, y) with ``yaw_deg``."""
        return RigidTransform(RotationMatrix.MakeZRotation(np.deg2rad(yaw_deg)),
                              [x, y, self.table_z + z])

    def set_object_pose(self, x: float, y: float, yaw_deg: float) -> None:
        """Place the object's body flat on the table (a supervisor's hand), at rest."""
        self.set_body_poses({self.kind.body: self.on_table(x, y, yaw_deg)})

    def views(self) -> dict:
        """What the cameras see now: ``object`` and ``item`` ([x, y, z, yaw mod pi]), the
        object's outline ``object_size`` ([x, y, z] extent, m) and ``object_up`` (cosine of
        its tilt: 1 upright, -1 upside down)."""
        out = {role: [float(v) for v in self.station.GetOutputPort(
            f"{role}.visible_pose").Eval(self._station_ctx)] for role in self._views}
        if self.kind is not None:
            out["object_size"] = [float(v) for v in self.station.GetOutputPort(
                "object.visible_size").Eval(self._station_ctx)]
            out["object_up"] = float(self.object_pose().rotation().matrix()[2, 2])
        return out

    def ee_pose(self, arm: str) -> np.ndarray:
        return self.station.GetOutputPort(f"{arm}_arm.ee_pose").Eval(self._station_ctx)

    # ---- running ------------------------------------------------------------------------
    def _advance(self, duration: float, until_done: bool = False) -> None:
        """Simulate ``duration`` s, or until the driver is done (``until_done``).

        A Simulator monitor, called after every step, ends the advance as soon as the driver
        reports done, and checks the state for divergence every 0.25 simulated seconds and at
        the end; a diverged or failed simulation marks the world unhealthy (with a reason)
        instead of raising.
        """
        check_period = 0.25
        plant, plant_ctx = self.plant, self._plant_ctx

        def divergence() -> str:
            x = plant.GetPositionsAndVelocities(plant_ctx)
            if not np.all(np.isfinite(x)):
                return "simulation diverged: non-finite state"
            if np.abs(plant.GetVelocities(plant_ctx)).max() > 50.0:
                return "simulation diverged: velocity above 50"
            return ""

        t = self.context.get_time()
        next_check = t + check_period
        memory, driver_ctx = self.driver.memory, self._driver_ctx

        def monitor(root_context):
            nonlocal next_check
            if until_done and memory(driver_ctx).done:
                return EventStatus.ReachedTermination(self.driver, "skill done")
            if root_context.get_time() >= next_check:
                next_check += check_period
                reason = divergence()
                if reason:
                    self.healthy, self.reason = False, reason
                    return EventStatus.ReachedTermination(self.diagram, reason)
            return EventStatus.DidNothing()

        self.simulator.set_monitor(monitor)
        try:
            self.simulator.AdvanceTo(t + duration)
        except RuntimeError as e:
            self.healthy, self.reason = False, f"simulation failed: {e}"[:300]
            return
        finally:
            self.simulator.clear_monitor()
        if self.healthy:
            reason = divergence()
            if reason:
                self.healthy, self.reason = False, reason

    def run(self, program: Program, name: str = "skill") -> SkillRun:
        """Run a program to its end; returns the haptic log of its logged phases."""
        wall = time.perf_counter()
        if not self.healthy:
            return SkillRun(name, {}, False, f"world unhealthy: {self.reason}")
        t0 = self.context.get_time()
        self.logger.clear(self.context)
        self.driver.start(self._driver_ctx, program)
        # Advance until the driver reports done (guards can shorten phases), at most to the
        # program's nominal end.
        self._advance(program.total_duration() + 0.05, until_done=True)
        mem = self.driver.memory(self._driver_ctx)
        log = self._windowed(self.logger.log(self.context), mem.windows, t0)
        obj = [] if mem.object is None else [float(v) for v in mem.object]
        return SkillRun(name, log, self.healthy, self.reason, self.context.get_time() - t0,
                        time.perf_counter() - wall, list(mem.events), obj,
                        views_after=self.views() if self.healthy else {})

    @staticmethod
    def _windowed(log: HapticLog, windows, t0: float) -> HapticLog:
        if not windows:
            return {a: {**d, "t": d["t"] - t0} for a, d in log.items()}
        out = {}
        for a, d in log.items():
            keep = np.zeros(len(d["t"]), bool)
            for w0, w1 in windows:
                keep |= (d["t"] >= w0) & (d["t"] <= (w1 if w1 is not None else np.inf))
            out[a] = {k: (v[keep] - windows[0][0] if k == "t" else v[keep])
                      for k, v in d.items()}
        return out
