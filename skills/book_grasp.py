"""The complex skill ``book_grasp`` (``skills/library/book_grasp.yaml``) and how to evaluate it.

The paper's tabletop grasp: one hand braces the book, the other presses against the binding,
gets fingers underneath by in-hand manipulation, grasps and lifts it. It is taught for the
state ``binding`` (spine towards the robot) and must physically fail in the other states. The
skill is pure YAML phases; it uses only the camera's object frame (its -x side is the edge that
faces the robot, whichever edge that is) and measured forces (stop-on-contact guards, force
control). It never reads the hidden state.

Mechanism (why only the binding works)
--------------------------------------
The SDH fingertips are 12 mm spheres: no fingertip fits under a book lying flat (its bottom
cover is 0.5 mm above the table). The edge must be raised first, and what raises it is the
shape of the edge that faces the robot:

1. **Roll under the spine.** The left hand braces the far edge. Fingers 1 and 3 of the right
   hand stand on the table (held stiffly at table height) and press horizontally against the
   robot-facing edge (force control). They then curl while the wrist sinks and backs off, so
   the tips roll in place: the spheres' front surfaces sweep upwards across the edge and drag
   it up by friction. The binding's rounded spine meets the tip with a near-horizontal
   contact normal that turns upwards as the spine rises (its surface curves away under the
   tip), so the edge rides up over the tips and they end *under* the bottom cover (about 13 mm
   of lift for the nominal book). At the fore-edge, head and tail the tip
   meets the bottom cover's lip (1.5-3.5 mm board) with the page block recessed 3-5 mm behind
   it: the lip lies under the sphere and the sphere is held down, so the edge cannot rise, and
   the tip ends in the groove between the covers.
2. **Hook and scoop.** Curling further (wrist fixed) lifts whatever the tips are under or in:
   the binding by its bottom face, the fore-edge by the top cover's overhang, both to 4-8 cm.
   A stiff-ish push in along the bottom face (still braced) slides the tips 2-6 cm under the
   bottom face at the binding; in a groove they stop at the page block, 3-5 mm deep.
3. **Retract test.** The left hand pins the far side down (so friction keeps the book from
   following) and the right hand pulls back by 12 mm. Tips that are centimetres under the
   bottom face still carry the binding; a fingertip hooked 3-5 mm into a groove comes out and
   the edge drops onto the table. This is where the other states fail.
4. **Tip up and grasp.** The left fingertips wait as a backstop one book thickness beyond the
   far edge (the brace found it; the camera's outline gives the thickness), 0.3 book lengths
   to the side. Pushing first up, then in (compliant segments along the fingertips' arc about
   the far edge, scaled with the book's width, plus feed-forward force) rotates the book
   about its far edge without sliding it along the table, until it stands on it and touches
   the backstop (a guard on the left wrist ends the push, the camera's tilt the last segment;
   a single straight push cut inside the arc, and its
   extra inward force slid wide, heavy books 2-3 cm so they met the backstop at ~80 degrees
   and fell back); the backstop's distance keeps the standing book within a few degrees
   of vertical, inside its tipping angle atan(thickness / width), so it stands on its own.
   The right hand touches the book's near cover again (guard: the book may have run ahead),
   backs off 5 cm (so the opening fingers clear it), the left hand parks, the right hand
   opens, comes over the book, touches the spine with its thumb from above (guard), straddles
   the book and pinches it 5 cm below the spine
   (fingers on one cover, thumb on the other), lifts 6 cm and holds. In a failed state these
   phases close the hand on air (the guards just time out).

Reward: :func:`tasks.vocabulary.held_reward` on the logged ``lift`` + ``hold`` phases: the wrist
reads the book's weight while the hand is 6 cm higher (the task's ``reward.held`` thresholds).

All relative motions are offsets along the book's own axes (frame ``start_object``: the
camera's yaw, reduced modulo 90 degrees). With offsets along world axes a book lying 4-5
degrees off was pushed slightly askew: thin ones toppled over the backstop, thick ones slipped
out of the pinch (play session seed 0, roll-outs 45 and 48).

The spine matters beyond its curve: the book's cover boards end at the spine's axis
(:meth:`models.book.BookParams.boards_x_range`). With boards running the full width they
stood out in front of a thick book's spine near the table (~1 cm at 5 cm thickness); the tip
sphere then touched the spine above and the board's corner below its centre, that contact
pressed the book down, and no book thicker than ~3.7 cm was lifted. On the spine's round
underside the tips need a firmer, deeper scoop (half a thickness more, 1000 N/m) before the
flat bottom face carries the book through the retract test, and the pinch goes 5 cm below
the standing book's top (4 cm let the thumb ride up onto the spine's round).

Known limits (measured: docs/results.md, "Tabletop grasp"): narrow
books (12-15 cm wide) stand up but the straddling hand pushes them over (its thumb lands on
the round spine's crest); the heaviest thick books (~1 kg) can end with the tips too shallow
under the binding and drop at the retract test; the thinnest (~1.4 cm) fail too. The skill
takes about 32 s of simulated time.

:func:`run_trial` sets up one book in a state (with pose noise), runs the skill and returns
the force-measured reward plus the experimenter's ground truth (for tests and benchmarks only).
"""

from __future__ import annotations

import time

from skills.sampling import ObjectDraw, placed_scenario
from tasks.vocabulary import held_reward


def run_trial(task, state: str, draw: ObjectDraw, scenario=None, skill=None) -> dict:
    """Place ``draw``'s book in ``state`` of ``task`` (with its offsets), run the task's
    complex skill (or ``skill``), score it with the task's reward.

    Returns a dict with the reward's measurements, the book's true z rise (ground truth, for
    evaluation only), simulated and wall seconds, and health.
    """
    from diagrams.scenario import load_scenario
    from skills.library import get_skill
    from skills.world import World

    s = placed_scenario(scenario or load_scenario(), task, draw, state)
    wall0 = time.perf_counter()
    world = World(s, draw.params)
    z0 = float(world.object_pose().translation()[2])
    res = (skill or get_skill(task.complex_skill)).run(world)
    z1 = float(world.object_pose().translation()[2])
    rep = held_reward(res.log, task.reward.held) if res.log else None
    d = rep.details if rep else {}
    return {
        "state": state,
        "success": bool(rep and rep.success and res.healthy),
        "reason": (rep.reason if rep else "no log") if res.healthy else res.reason,
        "median_force_N": round(d.get("median_force_N", 0.0), 3),
        "lift_m": round(d.get("lift_m", 0.0), 4),
        "held_fraction": round(d.get("held_fraction", 0.0), 3),
        "book_z_rise_m": round(z1 - z0, 4),
        "healthy": bool(res.healthy),
        "sim_seconds": round(res.sim_seconds, 2),
        "skill_wall_seconds": round(res.wall_seconds, 2),
        "wall_seconds": round(time.perf_counter() - wall0, 2),
    }
