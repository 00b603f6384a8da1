# book_grasp: the bimanual tabletop grasp, taught for the state "binding" (the book's spine
# faces the robot). The left hand braces, the right hand gets two fingers under the robot-facing
# edge by in-hand rolling, tips the book up onto its far edge and grasps it from above.
# It uses only the camera's object frame (the robot-facing edge is its -x side, whichever edge
# it is) and measured forces (guards); it never reads which edge is the binding.
# Relative moves (frame start_object) are offsets along the book's own axes, so a book lying
# a few degrees off is still pushed along its edges. Full explanation: skills/book_grasp.py.
#
# Why it works only at the binding (contact physics, not a lookup):
#  1. roll: the right fingertips (1 and 3; 12 mm spheres) are held on the table, stiff in z,
#     and pressed against the edge (force control in x). The fingers curl while the wrist
#     sinks and backs off so that the tips roll in place; their front surface sweeps upwards
#     across the edge and drags it up by friction. The rounded spine lets the edge ride up over
#     the tips: they end under the bottom cover. At the fore-edge, head and tail the tip sits
#     on the bottom cover's lip with the page block recessed behind it; the lip lies under the
#     tip, which is held down, so the edge cannot rise and the tip ends in the groove.
#  2. hook + scoop: curling further (wrist still) lifts whatever the tips are under or in (both
#     cases, 4-8 cm); a stiff-ish push in along the bottom face (the brace holding the book)
#     slides the tips 2-6 cm under the bottom face at the binding; in a groove they stop at the
#     page block, 3-5 mm deep.
#  3. retract test: the left hand pins the far side down (friction stops the book following)
#     and the right hand pulls back 12 mm. Under the binding the tips are still under the
#     bottom face and the book stays on them; a fingertip hooked 3-5 mm into a groove comes
#     out and the edge falls. Everything after this only completes the grasp of a book that
#     rests on the fingers: otherwise it closes the hand on air and the reward reads no load.
#  4. tilt up + grasp: the left fingertips wait as a backstop one thickness beyond the far edge (found
#     by the brace); pushing up, then in (along the arc) rotates the book about its far edge,
#     without sliding it, until it stands on it and touches the backstop (guard on the left
#     wrist), within a few degrees of vertical for every thickness, so it then stands on its
#     own. The right hand touches the standing book's near cover again (guard), backs off 5 cm,
#     the left hand parks, the right hand opens,
#     comes over the book, touches the spine with its thumb from above (guard), straddles the
#     book and pinches it 5 cm below the spine (fingers on one cover, thumb on the other),
#     lifts it 6 cm and holds it (logged).
# Book size: moves that depend on it are scaled by the camera outline (per_depth, per_thickness,
# anchor; skills/phases.py): the tilt arc by the depth (the book's width from the near edge to
# the far one), the backstop by the thickness (the standing book's far cover) and by the length
# (it must meet the book, not pass its end), the thumb's touch and the straddle by half the
# thickness. The brace presses down 8 N so that its fingertips stay on the table against a thin
# book's edge (without it they rode up over a 1.3 cm book and the push slid the book away).
# The scoop pushes half a thickness deeper and twice as stiff (1000 N/m) as it did for the
# nominal books: on a thick book the flat bottom face begins at the spine's axis, up to 2.5 cm
# in from the edge, and a heavy one (~1 kg) stopped the softer push with the tips still on the
# spine's round underside, from which the retract test pulled them out. Measured over the
# wider books by benchmarks/grasp.py --task book_grasp (docs/results.md, "Tabletop grasp"):
# light, narrow books (under 0.25 kg, ~12.5 cm wide: they ride up on the fingers in the
# scoop) and the heaviest thick ones are the weak part.
# Reward: tasks.vocabulary.held_reward on the logged lift+hold (wrist |F| = the book's weight).
name: book_grasp
kind: complex
description: bimanual tabletop book grasp at the binding (roll under, tip up, pinch, lift)
requires_grasp: false
produces_grasp: true
phases:
# ---- brace: the left fingertips (flat hand) against the far edge -------------------------------
- name: approach
  duration: 0.8
  arms:
    left: {xyz: [0.20, 0.0, 0.08], hand: flat, stiffness: stiff}
    right: {xyz: [-0.20, 0.0, 0.06], hand_deg: [0, 0, 0, 60, 60, 0, 0],
            stiffness: stiff}
- name: lower
  duration: 0.8
  arms:
    left: {xyz: [0.19, 0.0, 0.016]}
    right: {xyz: [-0.20, 0.0, 0.013]}
- name: brace_find
  duration: 2.4
  arms:
    left: {xyz: [0.02, 0.0, 0.016], stiffness: [60, 60, 60, 300, 1500, 1500]}
  guard: {arm: left, axis: 0, above: 0.7}
- name: brace
  duration: 0.5
  arms:
    left: {frame: start_object, xyz: [-0.004, 0, 0], stiffness: [60, 60, 60, 3000, 1500, 1500],
           wrench: [0, 0, 0, 0, 0, -8]}
# ---- right fingertips (thumb curled away) on the table, against the robot-facing edge ----------
- name: find_edge
  duration: 2.4
  arms:
    right: {xyz: [0.0, 0.0, 0.013], stiffness: [60, 60, 60, 300, 1500, 1500]}
  guard: {arm: right, axis: 0, below: -0.7}
- name: press_edge
  duration: 0.6
  arms:
    right: {frame: start_object, xyz: [0, 0, -0.002], stiffness: free_x,
            wrench: [0, 0, 0, 15, 0, 0]}
# ---- 1. roll in place: curl fingers 1, 3 while the wrist sinks (tip height constant) ----------
- name: roll_1
  duration: 0.6
  arms:
    right: {frame: start_object, xyz: [0, 0, -0.005], hand_deg: [0, 10, 10, 60, 60, 10, 10],
            stiffness: free_x, wrench: [0, 0, 0, 15, 0, 0]}
- name: roll_2
  duration: 0.6
  arms:
    right: {frame: start_object, xyz: [0, 0, -0.013], hand_deg: [0, 20, 20, 60, 60, 20, 20],
            stiffness: free_x, wrench: [0, 0, 0, 15, 0, 0]}
- name: roll_3
  duration: 0.6
  arms:
    right: {frame: start_object, xyz: [0, 0, -0.022], hand_deg: [0, 30, 30, 60, 60, 30, 30],
            stiffness: free_x, wrench: [0, 0, 0, 15, 0, 0]}
- name: roll_4
  duration: 0.6
  arms:
    right: {frame: start_object, xyz: [0, 0, -0.027], hand_deg: [0, 40, 40, 60, 60, 40, 40],
            stiffness: free_x, wrench: [0, 0, 0, 15, 0, 0]}
- name: roll_5
  duration: 0.4
  arms:
    right: {frame: start_object, xyz: [0, 0, -0.015], hand_deg: [0, 45, 45, 60, 60, 45, 45],
            stiffness: free_x, wrench: [0, 0, 0, 15, 0, 0]}
# A guard that fires at once: the target snaps to the measured pose (x was force-controlled).
- name: resync_1
  duration: 0.1
  arms:
    right: {hold: true}
  guard: {arm: right, axis: 2, above: -1000}
- name: stiffen_1
  duration: 0.3
  arms:
    right: {frame: start_object, xyz: [0, 0, 0], stiffness: stiff}
# ---- 2. hook (curl further, wrist still) and scoop (push in along the bottom face) -------------
- name: hook
  duration: 1.2
  arms:
    right: {frame: start_object, xyz: [0, 0, 0], hand_deg: [0, 60, 60, 60, 60, 60, 60]}
- name: scoop
  duration: 1.2
  arms:
    right: {frame: start_object, xyz: [0.03, 0, -0.015], per_thickness: [0.5, 0, 0],
            stiffness: [60, 60, 60, 1000, 1500, 1500]}
- name: resync_2
  duration: 0.1
  arms:
    right: {hold: true}
  guard: {arm: right, axis: 2, above: -1000}
- name: stiffen_2
  duration: 0.3
  arms:
    right: {frame: start_object, xyz: [0, 0, 0], stiffness: stiff}
# ---- 3. retract test: pin the far side, pull the fingers back 12 mm --------------------------------
- name: unbrace
  duration: 0.4
  arms:
    left: {frame: start_object, xyz: [0.02, 0, 0.0]}
- name: pin_up
  duration: 0.4
  arms:
    left: {frame: start_object, xyz: [0.0, 0, 0.05]}
- name: pin_over
  duration: 0.5
  arms:
    left: {frame: start_object, xyz: [-0.055, 0, 0]}
- name: pin
  duration: 0.6
  arms:
    left: {frame: start_object, xyz: [0, 0, 0], stiffness: free_z,
           wrench: [0, 0, 0, 0, 0, -8]}
- name: retract
  duration: 0.6
  arms:
    right: {frame: start_object, xyz: [-0.012, 0, 0]}
- name: settle
  duration: 0.5
  arms:
    right: {hold: true}
- name: resync_left
  duration: 0.1
  arms:
    left: {hold: true}
  guard: {arm: left, axis: 2, above: -1000}
- name: unpin
  duration: 0.5
  arms:
    left: {frame: start_object, xyz: [0, 0, 0.05], stiffness: stiff}
# One thickness beyond the far edge (3.5 cm - 3.5 cm from the pin) and 0.3 lengths along it.
- name: to_backstop
  duration: 0.7
  arms:
    left: {frame: start_object, xyz: [0.035, 0, 0.01], anchor: [0, 0.6, 0],
           per_thickness: [1.0, 0, 0]}
- name: backstop
  duration: 0.5
  arms:
    left: {frame: start_object, xyz: [0, 0, -0.04]}
# ---- 4. tilt the book up about its far edge (up and in) until it stands on it -----------------
# The left fingertips wait just beyond where the standing book's far cover will be: the guard
# ends the push when the book touches them (it then stands on its own, within a few degrees of
# vertical for every thickness). The push follows the fingertips' arc about the far edge (its
# radius is the book's depth: per_depth) in segments (first mostly up, then mostly in): one straight push cuts inside the arc, and its
# extra inward force slid wide, heavy books 2-3 cm along the table, so that they met the
# backstop at ~80 deg and fell back.
- name: tilt_up
  duration: 1.5
  arms:
    right: {frame: start_object, per_depth: [0.324, 0, 0.47],
            stiffness: [60, 60, 60, 200, 1500, 400],
            wrench: [0, 0, 0, 1, 0, 3]}
  guard: {arm: left, axis: 0, above: 0.7}
- name: tilt_up_b
  duration: 1.5
  arms:
    right: {frame: start_object, per_depth: [0.559, 0, 0.235],
            stiffness: [60, 60, 60, 200, 1500, 400],
            wrench: [0, 0, 0, 2, 0, 2]}
  guard: {arm: left, axis: 0, above: 0.7}
# Wide, heavy books lag the compliant push: finish the arc until the camera sees the face
# standing (the guard ends it at once if it already stands; a force guard here let a thin book
# already at the backstop be pushed on over it).
- name: tilt_up_c
  duration: 1.0
  arms:
    right: {frame: start_object, per_depth: [0.15, 0, 0],
            stiffness: [60, 60, 60, 200, 1500, 400],
            wrench: [0, 0, 0, 2, 0, 0]}
  guard: {signal: tilt, above: 86.0}
- name: resync_3
  duration: 0.1
  arms:
    right: {hold: true}
  guard: {arm: right, axis: 2, above: -1000}
# ---- grasp the standing book from above: back off, open, over the spine, down, pinch -----------
# The book may have run ahead onto the backstop: touch its near face again.
- name: find_face
  duration: 1.2
  arms:
    right: {frame: start_object, xyz: [0.06, 0, 0], stiffness: [60, 60, 60, 300, 1500, 1500]}
  guard: {arm: right, axis: 0, below: -0.7}
# Back off 5 cm before opening: the opening fingers must clear the standing book.
- name: back_off
  duration: 0.6
  arms:
    right: {frame: start_object, xyz: [-0.05, 0, 0], stiffness: stiff}
- name: leave_backstop
  duration: 0.5
  arms:
    left: {frame: start_object, xyz: [0.04, 0.04, 0.10]}
- name: park_left
  duration: 0.5
  arms:
    left: {xyz: [0.08, 0.28, 0.22]}
- name: up_open
  duration: 1.4
  arms:
    right: {frame: start_object, xyz: [0, 0, 0.23], hand: open}
# Find the top of the standing book: the (open) thumb comes down on it from above. Where is
# taken from the camera, read again (the standing book's near cover is the frame's origin):
# the thumb (5.3 cm beyond the TCP along x) over the middle of the spine, 8 cm above the
# book's top. Placed relative to where the hand had met the near cover, the thumb came down
# anywhere from the spine's near edge (a tall, thin book was pushed over) to its far one (on a
# 5 cm book the fingers then landed on the spine). The straddle then takes the thumb 2 cm past
# the far cover, the fingers stay in front of the near one.
- name: over_spine
  duration: 0.7
  reobserve: true
  arms:
    right: {frame: object, xyz: [-0.053, 0, 0.08], per_thickness: [0.5, 0, 0],
            per_depth: [0, 0, 0.5]}
- name: touch_spine
  duration: 2.0
  arms:
    right: {frame: start_object, xyz: [0, 0, -0.16], stiffness: [60, 60, 60, 1500, 1500, 400]}
  guard: {arm: right, axis: 2, above: 0.7}
- name: clear_spine
  duration: 0.4
  arms:
    right: {frame: start_object, xyz: [0, 0, 0.02], stiffness: stiff}
- name: straddle
  duration: 0.6
  arms:
    right: {frame: start_object, xyz: [0.02, 0, 0], per_thickness: [0.5, 0, 0]}
# 5 cm below the spine's top: the covers begin at the spine's axis, so on a thick book the
# upper 2 cm are its round; a pinch 4 cm down let the thumb ride up onto it (nominal books,
# benchmarks/grasp.py --n 20 --seed 11 --states binding: 14/20 held at 4 cm, 19/20 at 5 cm).
# (Cleared 2 cm above the touch, down 7 cm: a 1 cm clearance let the thumb's side push a
# narrow book over during the straddle.)
- name: descend
  duration: 0.8
  arms:
    right: {frame: start_object, xyz: [0, 0, -0.07]}
- name: close
  duration: 1.0
  arms:
    right: {frame: start_object, xyz: [0, 0, 0], hand_deg: [0, 30, 30, 30, 30, 30, 30]}
# ---- lift and hold: logged for the force-measured reward --------------------------------------
- name: lift
  duration: 1.5
  log: true
  arms:
    right: {frame: start_object, xyz: [0, 0, 0.06]}
- name: hold
  duration: 1.5
  log: true
  arms:
    right: {hold: true}
