"""The task objects the station can put on the table, by name (a task's ``world.object``).

Each :class:`ObjectKind` says which parameter and range types describe the object, how to
draw one (seeded), how to add it to a plant, which body the camera reports as *the object*
(its pose frames the skills) and which body, if any, is the *item* a skill carries (the box
task's bar). No Drake at import time.
"""

from __future__ import annotations

import dataclasses as dc
from collections.abc import Callable
from typing import Any

from models.book import BookParams, BookRanges, book_sdf, sample_book_params
from models.box import BoxParams, BoxRanges, bar_sdf, box_sdf, sample_box_params


@dc.dataclass(frozen=True)
class ObjectKind:
    """One kind of task object (see the module docstring)."""

    name: str
    params: type
    ranges: type
    sample: Callable[..., Any]
    sdfs: Callable[[Any], list[str]]  # params -> SDFormat texts, one model each
    size: Callable[[Any], tuple[float, float, float]]  # params -> visible (x, y, z) extent
    body: str  # the body the camera reports as the object
    item: str = ""  # the body a skill carries, if any
    lid: str = ""  # a loose lid, if any

    def add(self, parser, params) -> list:
        """Add the object's models to ``parser``'s plant; returns their model instances."""
        return [parser.AddModelsFromString(text, "sdf")[0] for text in self.sdfs(params)]


OBJECT_KINDS: dict[str, ObjectKind] = {
    "book": ObjectKind("book", BookParams, BookRanges, sample_book_params,
                       lambda p: [book_sdf(p)], lambda p: (p.width, p.length, p.thickness),
                       body="book"),
    "box": ObjectKind("box", BoxParams, BoxRanges, sample_box_params,
                      lambda p: [box_sdf(p), bar_sdf(p)], lambda p: (p.width, p.length, p.height),
                      body="box_body", item="bar",
                      lid="box_lid"),
}


def object_kind(name_or_params) -> ObjectKind:
    """The kind called ``name``, or the kind whose parameter type ``params`` is."""
    if isinstance(name_or_params, str):
        if name_or_params not in OBJECT_KINDS:
            raise ValueError(f"unknown object {name_or_params!r} "
                             f"(known: {', '.join(OBJECT_KINDS)})")
        return OBJECT_KINDS[name_or_params]
    for kind in OBJECT_KINDS.values():
        if isinstance(name_or_params, kind.params):
            return kind
    raise TypeError(f"no object kind has parameters of type {type(name_or_params).__name__}")
