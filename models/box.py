"""Parametric food box with a removable telescoping lid, and a small bar to put in it.

Two models: ``box`` (two FREE links, no joint: ``box_body`` and ``box_lid``) and ``bar``
(one link ``bar``). Section through the closed box at y = 0 (x-z plane; the y-z section
looks the same)::

     ________________________________   top board (lid_wall thick), its top face at top_z()
    |  __________o_L_______________  |  o_L on the wall tops' plane: z = lid_rest_z()
    | | |  ^ +z                  | | |  4 lid feet under the board, on the wall corners
    | | |  |                     | | |  skirt (lid_wall thick): lid_clearance outside
    | | |  |     inner()         | | |  the walls' outer faces, its lower edge at
    | | |  |                     | | |  z = skirt_gap
      | |__|_____________________| |    walls and bottom board: ``wall`` thick
      |____|_______________________|
    ==*====o_B----> +x=============*==  z = 0: the plane the body's 4 feet touch

Box-body frame B: origin o_B at the centre of the plane its four bottom feet touch (the
table), z up, x along ``width``, y along ``length``. The bar's frame is at its centre.
Lid frame L: origin o_L at the centre of the plane its feet touch (the wall tops), axes
parallel to B. Every resting contact is made by 1 mm sphere feet standing out
``foot_height`` beyond the boards (``models/README.md``: a box on a box gives one jumping
point contact): body on the table, lid on the wall corners, lid set aside on the table (feet
under the skirt's corners), bar on any face (feet at its 8 corners).
"""

from __future__ import annotations

import dataclasses as dc

import numpy as np

from models.book import _f, _fail, _finite, check_range_pairs

BODY_RGBA = "0.72 0.55 0.35 1"  # cardboard
LID_RGBA = "0.45 0.52 0.60 1"  # blue-grey
BAR_RGBA = "0.80 0.10 0.10 1"
FOOT_RADIUS = 0.001

Vec3 = tuple[float, float, float]


@dc.dataclass
class BoxParams:
    """Dimensions (m), masses (kg) and friction of the box, its lid and the bar.

    ``height`` runs from the foot plane to the wall tops; the closed box is
    ``top_z() = height + foot_height + lid_wall`` tall. The item is a bar of square section
    ``item_size`` (x, z) and ``item_length`` (y), sized for the SDH's parallel grasp (fingers
    1 and 3 are 66 mm apart); its feet stand out ``foot_height`` beyond it.
    ``contact_stiffness`` (N/m) and ``hunt_crossley_dissipation`` (s/m) apply to every
    geometry. The lid closes over the bar only if ``item_size + 2 * foot_height <= height -
    wall`` (not checked: the task never puts a lid back).
    """

    length: float = 0.18
    width: float = 0.125
    height: float = 0.045
    wall: float = 0.004
    mass: float = 0.2
    lid_mass: float = 0.05
    lid_clearance: float = 0.002
    lid_wall: float = 0.002
    skirt_gap: float = 0.008
    mu: float = 0.45
    mu_lid: float = 0.45
    item_size: float = 0.035
    item_length: float = 0.085
    item_mass: float = 0.1
    mu_item: float = 0.7
    foot_height: float = 0.0005
    contact_stiffness: float = 2.0e4
    hunt_crossley_dissipation: float = 2.0

    def __post_init__(self):
        for field, lo, hi in (
            ("length", 0.05, 0.5), ("width", 0.05, 0.5), ("height", 0.015, 0.3),
            ("wall", 0.002, 0.02), ("mass", 0.01, 5.0), ("lid_mass", 0.005, 2.0),
            ("lid_clearance", 0.0005, 0.01), ("lid_wall", 0.001, 0.01),
            ("skirt_gap", 0.002, 0.3), ("mu", 0.01, 2.0), ("mu_lid", 0.01, 2.0),
            ("item_size", 0.01, 0.3), ("item_length", 0.01, 0.3), ("item_mass", 0.005, 2.0),
            ("mu_item", 0.01, 2.0),
            ("foot_height", 0.0001, 0.001), ("contact_stiffness", 1.0e2, 1.0e8),
            ("hunt_crossley_dissipation", 0.0, 100.0),
        ):
            _check(field, getattr(self, field), lo, hi)
        if min(self.inner()) < 0.02:
            _fail("wall", self.wall, f"leaves < 2 cm inside width {self.width} x length "
                  f"{self.length}", kind="BoxParams")
        if self.height - 2 * self.wall < 0.005:
            _fail("height", self.height, f"must exceed 2 * wall + 5 mm (wall = {self.wall})",
                  kind="BoxParams")
        if self.lid_wall + self.foot_height < 2 * FOOT_RADIUS:
            _fail("lid_wall", self.lid_wall, f"lid_wall + foot_height must be >= "
                  f"{2 * FOOT_RADIUS:g} (the lid's feet sit in its top board)", kind="BoxParams")
        if self.skirt_gap >= self.height - 0.005:
            _fail("skirt_gap", self.skirt_gap, f"the skirt must cover >= 5 mm of the walls "
                  f"(height = {self.height})", kind="BoxParams")
        if self.item_size >= self.inner()[0] - 0.01:
            _fail("item_size", self.item_size, f"must be < inner width {self.inner()[0]:g} "
                  "- 1 cm", kind="BoxParams")
        if self.item_length >= self.inner()[1] - 0.01:
            _fail("item_length", self.item_length, f"must be < inner length "
                  f"{self.inner()[1]:g} - 1 cm", kind="BoxParams")

    # Derived geometry (box-body frame B unless stated).
    def lid_rest_z(self) -> float:
        """z of the lid frame (the plane its feet touch) when the lid rests on the walls."""
        return self.height

    # Where a supervisor sets the parts down: just above their rest (they settle onto it).
    def lid_set_z(self) -> float:
        """z of the lid frame above the box-body frame when it is put on (0.5 mm above rest)."""
        return self.lid_rest_z() + 5e-4

    def lid_aside_z(self) -> float:
        """z of the lid frame above the table when it is put down alone (on its rim)."""
        return self.lid_rest_z() - self.skirt_gap + 5e-4

    def item_set_z(self) -> float:
        """z of the bar's centre above the table when it is put down (1 mm above rest)."""
        return self.item_size / 2 + 1e-3

    def top_z(self) -> float:
        """z of the closed box's top face."""
        return self.height + self.foot_height + self.lid_wall

    def lid_outer(self) -> tuple[float, float]:
        """Outer (x, y) size of the lid."""
        rim = 2 * (self.lid_clearance + self.lid_wall)
        return self.width + rim, self.length + rim

    def inner(self) -> tuple[float, float]:
        """Inner (x, y) size of the body."""
        return self.width - 2 * self.wall, self.length - 2 * self.wall


@dc.dataclass
class BoxRanges:
    """Uniform sampling ranges (lo, hi) for :func:`sample_box_params` (common food boxes)."""

    length: tuple[float, float] = (0.16, 0.20)
    width: tuple[float, float] = (0.11, 0.14)
    height: tuple[float, float] = (0.040, 0.050)
    mass: tuple[float, float] = (0.12, 0.30)
    lid_mass: tuple[float, float] = (0.03, 0.08)
    lid_clearance: tuple[float, float] = (0.0015, 0.0025)
    skirt_gap: tuple[float, float] = (0.006, 0.010)
    mu: tuple[float, float] = (0.35, 0.6)
    mu_lid: tuple[float, float] = (0.35, 0.6)
    item_size: tuple[float, float] = (0.033, 0.037)
    item_length: tuple[float, float] = (0.08, 0.09)
    item_mass: tuple[float, float] = (0.05, 0.15)
    mu_item: tuple[float, float] = (0.6, 0.9)

    def __post_init__(self):
        check_range_pairs(self)


def sample_box_params(rng: np.random.Generator, ranges: BoxRanges | None = None) -> BoxParams:
    """Draw one box uniformly from ``ranges`` (defaults: :class:`BoxRanges`); other fields
    keep their defaults."""
    r = ranges if ranges is not None else BoxRanges()
    return BoxParams(**{
        f.name: float(rng.uniform(*getattr(r, f.name))) for f in dc.fields(BoxRanges)
    })


def box_sdf(params: BoxParams | None = None) -> str:
    """SDFormat text of model ``box``: free links ``box_body`` and ``box_lid`` (no joint).

    ``box_body`` collisions: ``bottom`` board, walls ``wall_<px|nx|py|ny>``, feet
    ``foot_<px|nx>_<py|ny>`` under the bottom corners. ``box_lid``: ``top`` board, skirt
    ``skirt_<px|nx|py|ny>``, feet ``foot_<px|nx>_<py|ny>`` under the top board, on the
    wall-top corners, and ``rim_foot_<px|nx>_<py|ny>`` under the skirt's lower corners (set
    down on the table, the lid stands on them, its frame at ``height - skirt_gap +
    foot_height``). Default poses: body at the model origin, lid resting on it
    (``lid_rest_z``).
    """
    p = params if params is not None else BoxParams()
    w, L, t, g = p.width, p.length, p.wall, p.foot_height
    hw = p.height - g - t  # wall height above the bottom board
    zw = g + t + hw / 2
    body_boards = [
        ("bottom", (0, 0, g + t / 2), (w, L, t)),
        ("wall_px", (w / 2 - t / 2, 0, zw), (t, L, hw)),
        ("wall_nx", (-w / 2 + t / 2, 0, zw), (t, L, hw)),
        ("wall_py", (0, L / 2 - t / 2, zw), (w - 2 * t, t, hw)),
        ("wall_ny", (0, -L / 2 + t / 2, zw), (w - 2 * t, t, hw)),
    ]
    r = FOOT_RADIUS
    body_feet = _feet(w / 2 - r, L / 2 - r, r)
    # Lid frame L: origin on the plane of the wall tops.
    c, s = p.lid_clearance, p.lid_wall
    ox, oy = p.lid_outer()
    hs = g + p.height - p.skirt_gap  # skirt from its lower edge up to the top board
    zs = g - hs / 2
    lid_boards = [
        ("top", (0, 0, g + s / 2), (ox, oy, s)),
        ("skirt_px", (w / 2 + c + s / 2, 0, zs), (s, oy, hs)),
        ("skirt_nx", (-w / 2 - c - s / 2, 0, zs), (s, oy, hs)),
        ("skirt_py", (0, L / 2 + c + s / 2, zs), (w + 2 * c, s, hs)),
        ("skirt_ny", (0, -L / 2 - c - s / 2, zs), (w + 2 * c, s, hs)),
    ]
    # Feet under the top board on the wall-top corners, and under the skirt's lower corners
    # (the lid set down on the table beside the box rests on those).
    lid_feet = _feet(w / 2 - t / 2, L / 2 - t / 2, r) + _feet(
        ox / 2 - r, oy / 2 - r, p.skirt_gap - p.height - g + r, prefix="rim_foot")
    return _sdf("box", [
        _link(p, "box_body", (0, 0, 0), p.mass, body_boards, body_feet, p.mu, BODY_RGBA),
        _link(p, "box_lid", (0, 0, p.lid_rest_z()), p.lid_mass, lid_boards, lid_feet,
              p.mu_lid, LID_RGBA),
    ])


def bar_sdf(params: BoxParams | None = None) -> str:
    """SDFormat text of model ``bar``: link ``bar`` (frame at its centre) with collision
    ``bar`` and eight feet ``foot_<px|nx>_<py|ny>_<pz|nz>`` at the corners, standing out
    ``foot_height``; default pose: resting on the model frame's xy plane."""
    p = params if params is not None else BoxParams()
    a, L, g = p.item_size, p.item_length, p.foot_height
    k, kl = a / 2 + g - FOOT_RADIUS, L / 2 + g - FOOT_RADIUS
    feet = _feet(k, kl, -k, "_nz") + _feet(k, kl, k, "_pz")
    boards = [("bar", (0, 0, 0), (a, L, a))]
    return _sdf("bar", [
        _link(p, "bar", (0, 0, a / 2 + g), p.item_mass, boards, feet, p.mu_item, BAR_RGBA)
    ])


def add_box(parser, params: BoxParams | None = None) -> tuple:
    """Add models ``box`` and ``bar`` to ``parser``'s plant; returns their instances."""
    (box,) = parser.AddModelsFromString(box_sdf(params), "sdf")
    (bar,) = parser.AddModelsFromString(bar_sdf(params), "sdf")
    return box, bar


# --------------------------------------------------------------------------- helpers


def _check(field: str, value, lo: float, hi: float) -> None:
    if isinstance(value, bool) or not _finite(value):
        _fail(field, value, "must be a finite number", kind="BoxParams")
    if not (lo <= float(value) <= hi):
        _fail(field, value, f"must be in [{lo:g}, {hi:g}]", kind="BoxParams")


def _feet(x: float, y: float, z: float, suffix: str = "", prefix: str = "foot"
          ) -> list[tuple[str, Vec3]]:
    return [(f"{prefix}_{ix}_{iy}{suffix}", (sx * x, sy * y, z))
            for ix, sx in (("px", 1), ("nx", -1)) for iy, sy in (("py", 1), ("ny", -1))]


def _inertial(mass: float, boards: list[tuple[str, Vec3, Vec3]]) -> str:
    """Solid boards with ``mass`` spread by volume; inertia about the common COM."""
    pos = np.array([b[1] for b in boards], float)
    size = np.array([b[2] for b in boards], float)
    m = mass * size.prod(axis=1) / size.prod(axis=1).sum()
    com = np.where(np.abs(m @ pos / mass) < 1e-12, 0.0, m @ pos / mass)
    d = pos - com
    inertia = np.zeros((3, 3))
    for mi, di, si in zip(m, d, size, strict=True):
        inertia += np.diag(mi * ((si**2).sum() - si**2) / 12)
        inertia += mi * (di @ di * np.eye(3) - np.outer(di, di))
    inertia[np.abs(inertia) < 1e-15] = 0.0
    i = [_f(v) for v in (inertia[0, 0], inertia[1, 1], inertia[2, 2],
                         inertia[0, 1], inertia[0, 2], inertia[1, 2])]
    return (
        "      <inertial>\n"
        f"        <pose>{' '.join(_f(v) for v in com)} 0 0 0</pose>\n"
        f"        <mass>{_f(mass)}</mass>\n"
        f"        <inertia><ixx>{i[0]}</ixx><iyy>{i[1]}</iyy><izz>{i[2]}</izz>"
        f"<ixy>{i[3]}</ixy><ixz>{i[4]}</ixz><iyz>{i[5]}</iyz></inertia>\n"
        "      </inertial>\n"
    )


def _link(p: BoxParams, name: str, pose: Vec3, mass: float,
          boards: list[tuple[str, Vec3, Vec3]], feet: list[tuple[str, Vec3]], mu: float,
          rgba: str) -> str:
    props = (
        "        <drake:proximity_properties>\n"
        f"          <drake:point_contact_stiffness>{_f(p.contact_stiffness)}"
        "</drake:point_contact_stiffness>\n"
        f"          <drake:hunt_crossley_dissipation>{_f(p.hunt_crossley_dissipation)}"
        "</drake:hunt_crossley_dissipation>\n"
        f"          <drake:mu_dynamic>{_f(mu)}</drake:mu_dynamic>\n"
        f"          <drake:mu_static>{_f(mu)}</drake:mu_static>\n"
        "        </drake:proximity_properties>\n"
    )

    def element(kind: str, gname: str, at: Vec3, shape: str, extra: str) -> str:
        return (f'      <{kind} name="{gname}">\n'
                f"        <pose>{' '.join(_f(v) for v in at)} 0 0 0</pose>\n"
                f"        <geometry>{shape}</geometry>\n{extra}      </{kind}>\n")

    text = ""
    for gname, at, size in boards:
        shape = f"<box><size>{' '.join(_f(v) for v in size)}</size></box>"
        text += element("collision", gname, at, shape, props)
        text += element("visual", f"{gname}_visual", at, shape,
                        f"        <material><diffuse>{rgba}</diffuse></material>\n")
    sphere = f"<sphere><radius>{_f(FOOT_RADIUS)}</radius></sphere>"
    for gname, at in feet:
        text += element("collision", gname, at, sphere, props)
    return (f'    <link name="{name}">\n'
            f"      <pose>{' '.join(_f(v) for v in pose)} 0 0 0</pose>\n"
            f"{_inertial(mass, boards)}{text}    </link>\n")


def _sdf(model: str, links: list[str]) -> str:
    return ('<?xml version="1.0"?>\n<sdf version="1.9" xmlns:drake="http://drake.mit.edu">\n'
            f'  <model name="{model}">\n{"".join(links)}  </model>\n</sdf>\n')
