"""Typed station configuration, loaded from YAML with Drake's ``yaml_load_typed``.

A scenario file maps names to :class:`Scenario` documents (see ``scenarios.yaml``). Unknown
keys are rejected by the loader; values are range-checked by :func:`validate_scenario`, which
names the offending field.
"""


import dataclasses as dc
import math
from pathlib import Path

import yaml
from pydrake.common.yaml import yaml_dump_typed, yaml_load_typed
from pydrake.multibody.parsing import ModelDirective
from pydrake.multibody.plant import MultibodyPlantConfig

SCENARIOS_FILE = Path(__file__).with_name("scenarios.yaml")
ARMS = ("left", "right")


@dc.dataclass
class ArmGains:
    """Cartesian impedance gains of one arm (world-aligned axes).

    ``stiffness``: [rot x, rot y, rot z (N·m/rad), trans x, y, z (N/m)], Drake's spatial order.
    Damping is ``2·damping_ratio·sqrt(K_i·Λ_ii)`` (Λ the task-space inertia) unless a skill
    sets it. The nullspace term pulls the joints towards ``posture`` (the left arm's; the right
    arm uses its mirror image, see :func:`arm_posture`).
    """

    stiffness: list[float] = dc.field(
        default_factory=lambda: [60.0, 60.0, 60.0, 1500.0, 1500.0, 1500.0]
    )
    damping_ratio: float = 1.0
    nullspace_stiffness: float = 10.0
    nullspace_damping: float = 6.0
    # Rate (Hz) of the controller's model update (M, Λ, gravity, nullspace projector).
    dynamics_rate: float = 100.0
    posture: list[float] = dc.field(
        default_factory=lambda: [-0.4347, -0.5674, 0.0, 1.7673, 0.0, -0.8068, -0.4347]
    )


@dc.dataclass
class HandGains:
    """Joint impedance of one SDH hand: τ = K (q_d − q) − D v (N·m/rad, N·m·s/rad)."""

    stiffness: float = 20.0
    damping: float = 0.3


@dc.dataclass
class ObjectPlacement:
    """Where the object starts: position of its bottom-face centre on the table, yaw in deg."""

    x: float = 0.58
    y: float = 0.0
    yaw_deg: float = 0.0


@dc.dataclass
class ItemPlacement:
    """Where an object's item (the box task's cube) starts on the table: its centre's x, y."""

    x: float = 0.45
    y: float = -0.32


@dc.dataclass
class Scenario:
    """Everything needed to build the station (see :func:`diagrams.station.make_station`).

    ``random_seed`` seeds Drake's RandomGenerator for the station context
    (:class:`skills.world.World` applies ``SetRandomContext`` with it); the station has no
    random elements by default. Experiments seed their own streams (books, poses, learner)
    from one experiment seed.
    """

    random_seed: int = 0
    plant_config: MultibodyPlantConfig = dc.field(
        default_factory=lambda: MultibodyPlantConfig(
            time_step=0.002,
            discrete_contact_approximation="lagged",
            contact_model="point",
        )
    )
    # Model directives; empty means the shipped bimanual table scene.
    directives: list[ModelDirective] = dc.field(default_factory=list)
    arms: list[str] = dc.field(default_factory=lambda: list(ARMS))
    arm_gains: ArmGains = dc.field(default_factory=ArmGains)
    hand_gains: HandGains = dc.field(default_factory=HandGains)
    # Tool centre point: offset of the controlled frame from the hand mount along its z (m);
    # the default is the fingertip-sphere centres with straight fingers.
    tcp_offset: float = 0.234
    # Add the task's object (the parameters given to the station say which: a book by
    # default; see models.objects) and where it starts; an item (if the object has one,
    # e.g. the box task's cube) starts at ``item_placement``.
    add_object: bool = True
    object_placement: ObjectPlacement = dc.field(default_factory=ObjectPlacement)
    item_placement: ItemPlacement = dc.field(default_factory=ItemPlacement)
    # Haptic logger sample rate (Hz).
    haptic_rate: float = 100.0


MIRROR = (-1.0, 1.0, -1.0, 1.0, -1.0, 1.0, -1.0)


def arm_posture(gains: ArmGains, arm: str) -> list[float]:
    """Nominal joint posture of ``arm``: the right arm mirrors the left about the x-z plane."""
    if arm == "left":
        return list(gains.posture)
    return [m * q for m, q in zip(MIRROR, gains.posture, strict=True)]


def _fail(field: str, value, why: str):
    raise ValueError(f"scenario field '{field}' = {value!r}: {why}")


def validate_scenario(s: Scenario) -> Scenario:
    """Range-check a scenario; raise ValueError naming the first bad field."""
    pc = s.plant_config
    if not (0.0 < pc.time_step <= 0.01):
        _fail("plant_config.time_step", pc.time_step, "must be in (0, 0.01] s (discrete plant)")
    for arm in s.arms:
        if arm not in ARMS:
            _fail("arms", s.arms, f"unknown arm '{arm}', expected a subset of {list(ARMS)}")
    if len(set(s.arms)) != len(s.arms) or not s.arms:
        _fail("arms", s.arms, "must list each arm at most once, at least one")
    g = s.arm_gains
    if len(g.stiffness) != 6 or any((not math.isfinite(k)) or k < 0 for k in g.stiffness):
        _fail("arm_gains.stiffness", g.stiffness, "must be 6 finite values >= 0")
    if len(g.posture) != 7:
        _fail("arm_gains.posture", g.posture, "must have 7 joint angles (rad)")
    if not (0.0 <= g.damping_ratio <= 5.0):
        _fail("arm_gains.damping_ratio", g.damping_ratio, "must be in [0, 5]")
    if g.nullspace_stiffness < 0 or g.nullspace_damping < 0:
        _fail("arm_gains.nullspace_stiffness", g.nullspace_stiffness, "gains must be >= 0")
    if not (1.0 <= g.dynamics_rate <= 1.0 / pc.time_step):
        _fail("arm_gains.dynamics_rate", g.dynamics_rate,
              f"must be in [1, {1.0 / pc.time_step:g}] Hz")
    if s.hand_gains.stiffness <= 0 or s.hand_gains.damping < 0:
        _fail("hand_gains", s.hand_gains, "stiffness must be > 0 and damping >= 0")
    if not (0.0 <= s.tcp_offset <= 0.3):
        _fail("tcp_offset", s.tcp_offset, "must be in [0, 0.3] m")
    if not (1.0 <= s.haptic_rate <= 1.0 / pc.time_step):
        _fail("haptic_rate", s.haptic_rate, f"must be in [1, {1.0 / pc.time_step:g}] Hz")
    return s


def load_scenario(
    filename: str | Path | None = None, scenario_name: str = "default"
) -> Scenario:
    """Load ``scenario_name`` from a YAML file of named scenarios (default: the shipped one)."""
    path = Path(filename) if filename is not None else SCENARIOS_FILE
    if not path.is_file():
        raise FileNotFoundError(f"scenario file not found: {path}")
    try:
        s = yaml_load_typed(
            schema=Scenario, filename=str(path), child_name=scenario_name, defaults=Scenario()
        )
    except (RuntimeError, ValueError, TypeError, KeyError) as e:
        raw = yaml.safe_load(path.read_text()) or {}
        if scenario_name not in raw:
            raise ValueError(
                f"{path}: no scenario named '{scenario_name}' (has: {sorted(raw)})"
            ) from None
        raise ValueError(f"{path} [{scenario_name}]: {_explain(e, raw[scenario_name])}") from None
    return validate_scenario(s)


def scenario_from_yaml(data: str) -> Scenario:
    """Load one scenario document from a YAML string."""
    try:
        s = yaml_load_typed(schema=Scenario, data=data, defaults=Scenario())
    except (RuntimeError, ValueError, TypeError) as e:
        raise ValueError(f"scenario YAML: {_explain(e, yaml.safe_load(data))}") from None
    return validate_scenario(s)


def _explain(error: Exception, raw) -> str:
    from tasks.typed_yaml import bad_leaf

    where = bad_leaf(raw, Scenario()) if isinstance(raw, dict) else None
    return f"bad value for field {where}: {error}" if where else str(error)


def scenario_to_yaml(s: Scenario) -> str:
    """Serialise a scenario to YAML (inverse of :func:`scenario_from_yaml`)."""
    return yaml_dump_typed(s)
