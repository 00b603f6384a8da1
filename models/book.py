"""Parametric book: one rigid body with covers, a recessed page block and a rounded spine.

The book is what the haptic sensing actions feel: sliding a fingertip along the
edge that faces the robot meets a different profile at each edge.

- binding (spine): a cylinder that bulges a little beyond the cover boards' width; the
  boards end at its axis (the joints), so at the binding the spine is the outermost surface
  at every height, as on a real book whose covers are hinged to a rounded spine;
- fore-edge (the state open): two cover boards overhanging the page block, i.e. a groove;
- head and tail: the same groove, with the spine's end flush with the covers at one end
  (its left or right end, seen from the robot, tells head from tail).

Book frame B (critical, every skill relies on it)::

          +y (head)
            ^
     +------|------+   binding edge at x = -width/2, fore-edge at x = +width/2,
     |(     |      |   tail at y = -length/2, head at y = +length/2,
     |(     o----> +x  origin o: centre of the bottom face (z = 0 is the table plane
     |(            |   when the book lies on the table), +z up through the front cover.
     +-------------+
     spine (tail at the bottom of the sketch)

The body is a single rigid link named ``params.name`` (default ``book``) in a model of the
same name; its inertia is that of a solid box of the outer dimensions with the given mass.
"""

from __future__ import annotations

import dataclasses as dc
import math
import re

import numpy as np

_NAME_RE = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")

COVER_RGBA = "0.45 0.06 0.07 1"
PAGES_RGBA = "0.95 0.93 0.86 1"
SPINE_RGBA = "0.28 0.03 0.04 1"


@dc.dataclass
class BookParams:
    """Dimensions (m), mass (kg) and friction coefficients of one book.

    ``thickness`` is the overall thickness, from the bottom contact plane to the top one.
    ``spine_radius`` defaults to ``thickness / 2 - foot_height`` (a fully rounded spine).
    ``spine_bulge`` is how far the spine sticks out beyond the cover boards at the binding.
    ``foot_height``: the covers carry small sphere "feet" at their eight corners that stand out
    by this much; a book lying on the table rests on four of them (see :func:`book_sdf`).
    ``contact_stiffness`` (N/m) and ``hunt_crossley_dissipation`` (s/m) are the point-contact
    properties of every geometry of the book.
    """

    width: float = 0.17
    length: float = 0.24
    thickness: float = 0.03
    cover_thickness: float = 0.0025
    overhang: float = 0.004
    spine_radius: float | None = None
    spine_bulge: float = 0.002
    foot_height: float = 0.0005
    mass: float = 0.5
    mu_cover: float = 0.5
    mu_pages: float = 0.3
    mu_spine: float = 0.5
    contact_stiffness: float = 2.0e4
    hunt_crossley_dissipation: float = 2.0
    name: str = "book"

    def __post_init__(self):
        _check_range("width", self.width, 0.05, 0.5)
        _check_range("length", self.length, 0.05, 0.5)
        _check_range("thickness", self.thickness, 0.005, 0.15)
        _check_range("foot_height", self.foot_height, 0.0, 0.002)
        if self.spine_radius is None:
            self.spine_radius = self.thickness / 2 - self.foot_height
        _check_range("cover_thickness", self.cover_thickness, 0.0005, 0.01)
        if self.thickness - 2 * (self.cover_thickness + self.foot_height) < 0.002:
            _fail("cover_thickness", self.cover_thickness,
                  f"two covers must leave >= 2 mm of pages in thickness {self.thickness}")
        _check_range("overhang", self.overhang, 0.0, 0.02)
        _check_range(
            "spine_radius", self.spine_radius, 0.001, self.thickness / 2 - self.foot_height
        )
        _check_range("spine_bulge", self.spine_bulge, 0.0, 0.5 * self.spine_radius)
        _check_range("mass", self.mass, 0.01, 5.0)
        for field in ("mu_cover", "mu_pages", "mu_spine"):
            _check_range(field, getattr(self, field), 0.01, 2.0)
        _check_range("contact_stiffness", self.contact_stiffness, 1.0e2, 1.0e8)
        _check_range("hunt_crossley_dissipation", self.hunt_crossley_dissipation, 0.0, 100.0)
        if not isinstance(self.name, str) or not _NAME_RE.match(self.name):
            _fail("name", self.name, "must be an identifier ([A-Za-z_][A-Za-z0-9_]*)")
        if self.pages_x_range()[1] - self.pages_x_range()[0] < 0.01:
            _fail("width", self.width, "leaves less than 1 cm of page block beside the spine")
        if self.length - 2 * self.overhang < 0.01:
            _fail("overhang", self.overhang, f"too large for length {self.length}")

    # Derived geometry, all in the book frame B.
    def spine_center_x(self) -> float:
        """x of the spine cylinder's axis (its outermost point is at -width/2 - bulge)."""
        return -self.width / 2 + self.spine_radius - self.spine_bulge

    def boards_x_range(self) -> tuple[float, float]:
        """Cover boards from the spine's axis (the joint) to the fore-edge.

        Boards that ran the full width would stand out in front of the spine near the table
        and the top (by up to its radius less the bulge: ~1 cm on a 5 cm book), a profile no
        rounded-spine book has; a fingertip pushing on that corner presses the book down.
        """
        return self.spine_center_x(), self.width / 2

    def pages_x_range(self) -> tuple[float, float]:
        """Page block from the spine's axis to the fore-edge, recessed by ``overhang``."""
        return self.spine_center_x(), self.width / 2 - self.overhang


@dc.dataclass
class BookRanges:
    """Uniform sampling ranges (lo, hi) for :func:`sample_book_params`.

    ``spine_radius_fraction`` scales the largest radius ``thickness / 2 - foot_height``
    (1 = fully round spine). The defaults
    span small paperbacks to larger hardcovers of moderate size and weight.
    """

    width: tuple[float, float] = (0.15, 0.19)
    length: tuple[float, float] = (0.21, 0.26)
    thickness: tuple[float, float] = (0.02, 0.04)
    cover_thickness: tuple[float, float] = (0.0015, 0.003)
    overhang: tuple[float, float] = (0.003, 0.005)
    spine_radius_fraction: tuple[float, float] = (0.7, 1.0)
    mass: tuple[float, float] = (0.35, 0.8)
    mu_cover: tuple[float, float] = (0.35, 0.6)
    mu_pages: tuple[float, float] = (0.25, 0.4)
    mu_spine: tuple[float, float] = (0.35, 0.6)

    def __post_init__(self):
        check_range_pairs(self)


def sample_book_params(
    rng: np.random.Generator, ranges: BookRanges | None = None, name: str = "book"
) -> BookParams:
    """Draw one book uniformly from ``ranges`` (defaults: :class:`BookRanges`)."""
    r = ranges if ranges is not None else BookRanges()

    def u(pair):
        return float(rng.uniform(pair[0], pair[1]))

    thickness = u(r.thickness)
    foot = BookParams.foot_height
    spine_radius = u(r.spine_radius_fraction) * (thickness / 2 - foot)
    return BookParams(
        width=u(r.width),
        length=u(r.length),
        thickness=thickness,
        cover_thickness=u(r.cover_thickness),
        overhang=u(r.overhang),
        spine_radius=spine_radius,
        spine_bulge=min(0.002, 0.25 * spine_radius),
        foot_height=foot,
        mass=u(r.mass),
        mu_cover=u(r.mu_cover),
        mu_pages=u(r.mu_pages),
        mu_spine=u(r.mu_spine),
        name=name,
    )


def book_sdf(params: BookParams | None = None) -> str:
    """SDFormat text of the book: model and link both named ``params.name``.

    Collision geometries (names): ``bottom_cover`` and ``top_cover`` boards (from the spine's
    axis to the fore-edge, :meth:`BookParams.boards_x_range`, x length x cover_thickness),
    ``pages`` (recessed by ``overhang`` at head, tail and fore-edge, between the covers,
    friction ``mu_pages``), ``spine`` (cylinder along y at the binding, friction ``mu_spine``)
    and eight feet ``pad_<lower|upper>_<spine|fore>_<tail|head>``: 1 mm spheres
    in the cover corners standing out ``foot_height`` beyond the boards. Resting on a table
    the book stands on its four bottom feet (four steady point contacts; a box on a box gives
    only one, jumping, contact point and the book would rock); the boards hover
    ``foot_height`` (0.5 mm) above the surface and the frame origin is on it.
    """
    p = params if params is not None else BookParams()
    w, L, t, c = p.width, p.length, p.thickness, p.cover_thickness
    g = p.foot_height
    m = p.mass
    ixx = m * (L * L + t * t) / 12
    iyy = m * (w * w + t * t) / 12
    izz = m * (w * w + L * L) / 12
    x0, x1 = p.pages_x_range()
    pages_size = (x1 - x0, L - 2 * p.overhang, t - 2 * (c + g))
    pages_pose = ((x0 + x1) / 2, 0.0, t / 2)
    b0, b1 = p.boards_x_range()

    def props(mu):
        return (
            "        <drake:proximity_properties>\n"
            f"          <drake:point_contact_stiffness>{_f(p.contact_stiffness)}"
            "</drake:point_contact_stiffness>\n"
            f"          <drake:hunt_crossley_dissipation>{_f(p.hunt_crossley_dissipation)}"
            "</drake:hunt_crossley_dissipation>\n"
            f"          <drake:mu_dynamic>{_f(mu)}</drake:mu_dynamic>\n"
            f"          <drake:mu_static>{_f(mu)}</drake:mu_static>\n"
            "        </drake:proximity_properties>"
        )

    def piece(name, pose, shape, mu, rgba, visual=True):
        pose_s = " ".join(_f(v) for v in pose)
        text = (
            f'      <collision name="{name}">\n'
            f"        <pose>{pose_s}</pose>\n"
            f"        <geometry>{shape}</geometry>\n"
            f"{props(mu)}\n"
            "      </collision>\n"
        )
        if visual:
            text += (
                f'      <visual name="{name}_visual">\n'
                f"        <pose>{pose_s}</pose>\n"
                f"        <geometry>{shape}</geometry>\n"
                f"        <material><diffuse>{rgba}</diffuse></material>\n"
                "      </visual>\n"
            )
        return text

    def box(sx, sy, sz):
        return f"<box><size>{_f(sx)} {_f(sy)} {_f(sz)}</size></box>"

    # Corner pads: small spheres inside the cover boards, tangent to the outer faces. A box
    # resting on a box yields a single, jumping point contact; the pads give four steady ones.
    pad_r = 0.001
    pads = ""
    for iz, z in (("lower", pad_r), ("upper", t - pad_r)):
        for ix, x in (("spine", b0 + pad_r), ("fore", b1 - pad_r)):
            for iy, y in (("tail", -L / 2 + pad_r), ("head", L / 2 - pad_r)):
                pads += piece(
                    f"pad_{iz}_{ix}_{iy}", (x, y, z, 0, 0, 0),
                    f"<sphere><radius>{_f(pad_r)}</radius></sphere>", p.mu_cover, COVER_RGBA,
                    visual=False,
                )
    bx, board = (b0 + b1) / 2, box(b1 - b0, L, c)
    spine = (
        f"<cylinder><radius>{_f(p.spine_radius)}</radius><length>{_f(L)}</length></cylinder>"
    )
    body = (
        piece("bottom_cover", (bx, 0, g + c / 2, 0, 0, 0), board, p.mu_cover, COVER_RGBA)
        + piece("top_cover", (bx, 0, t - g - c / 2, 0, 0, 0), board, p.mu_cover, COVER_RGBA)
        + piece("pages", (*pages_pose, 0, 0, 0), box(*pages_size), p.mu_pages, PAGES_RGBA)
        + piece(
            "spine",
            (p.spine_center_x(), 0, t / 2, math.pi / 2, 0, 0),
            spine,
            p.mu_spine,
            SPINE_RGBA,
        )
        + pads
    )
    return (
        '<?xml version="1.0"?>\n'
        '<sdf version="1.9" xmlns:drake="http://drake.mit.edu">\n'
        f'  <model name="{p.name}">\n'
        f'    <link name="{p.name}">\n'
        "      <inertial>\n"
        f"        <pose>0 0 {_f(t / 2)} 0 0 0</pose>\n"
        f"        <mass>{_f(m)}</mass>\n"
        "        <inertia>\n"
        f"          <ixx>{_f(ixx)}</ixx><iyy>{_f(iyy)}</iyy><izz>{_f(izz)}</izz>\n"
        "          <ixy>0</ixy><ixz>0</ixz><iyz>0</iyz>\n"
        "        </inertia>\n"
        "      </inertial>\n"
        f"{body}"
        "    </link>\n"
        "  </model>\n"
        "</sdf>\n"
    )


def add_book(parser, params: BookParams | None = None):
    """Add the book to ``parser``'s plant; returns its model instance."""
    (instance,) = parser.AddModelsFromString(book_sdf(params), "sdf")
    return instance


def _f(x: float) -> str:
    return f"{float(x):.9g}"


def _finite(x) -> bool:
    try:
        return math.isfinite(float(x))
    except (TypeError, ValueError):
        return False


def check_range_pairs(ranges) -> None:
    """Every field of a ranges dataclass a finite (lo, hi) pair with lo <= hi (stored as
    floats); errors name the class and the field."""
    kind = type(ranges).__name__
    for f in dc.fields(ranges):
        value = getattr(ranges, f.name)
        try:
            lo, hi = (float(v) for v in value)
        except (TypeError, ValueError):
            _fail(f.name, value, "must be a (lo, hi) pair of numbers", kind=kind)
        if not (_finite(lo) and _finite(hi) and lo <= hi):
            _fail(f.name, value, "needs finite lo <= hi", kind=kind)
        setattr(ranges, f.name, (lo, hi))


def _fail(field, value, why, kind="BookParams"):
    raise ValueError(f"{kind}.{field} = {value!r}: {why}")


def _check_range(field, value, lo, hi):
    if isinstance(value, bool) or not _finite(value):
        _fail(field, value, "must be a finite number")
    if not (lo <= float(value) <= hi):
        _fail(field, value, f"must be in [{lo:g}, {hi:g}]")
