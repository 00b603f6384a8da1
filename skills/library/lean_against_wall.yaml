# lean_against_wall: stand the book that book_grasp holds on its fore-edge with a cover flat
# against the wall (scene bimanual_table_placements: front face at world x = 0.86, facing the
# robot, y -0.62..-0.22, 0.25 m high, with a 6 cm slot at y -0.45..-0.39), let go, withdraw.
# The skill hierarchy of the paper (Hangl et al. 2016, Fig. 6): a complex skill that needs the
# grasp of book_grasp.
#
# Mechanism. After book_grasp the right hand points down and pinches the standing book 1-4 cm
# below its binding, fingers 1 and 3 on the robot-side cover, the thumb on the far one; the
# fore-edge hangs 11-15 cm below the fingertips, so it lands flat when the book is set down.
# The pinch is a hinge (its contacts lie on one line along the book's length): the book swings
# about it, held only by friction, and hangs 10 deg towards to 20 deg away from the robot.
#  1. carry (world-fixed target: the wall is fixed furniture; the thumb, at the hand's y, in
#     front of the wall's slot) to 0.12-0.15 m in front of the wall; lower it, compliant in z,
#     until the fore-edge touches the table (guard: the wrist stops carrying the weight,
#     Fz > 1 N); 5 mm back up.
#  2. square: move towards the wall, compliant in x, until the push is resisted (guard
#     Fx < -6 N, above the hinge's friction). The thumb goes into the slot; the cover meets the
#     boards with its bottom (book leaning towards the robot) or its top (leaning away). Bottom
#     first: pushing on turns the book in the hinge until the cover lies flat on the wall
#     (vertical). Top first: the book stays leaning on the wall at its in-hand angle.
#  3. set down (guard on the table) and let go thumb first: the thumb opens out in the slot while
#     fingers 1 and 3 still press the book onto the wall; then they open. Releasing the
#     robot-side fingers first instead lets the thumb's saturated push (its +30 deg command is
#     ~74 deg from where the book holds it) shove the book towards the robot; it falls flat.
#  4. withdraw straight up and back. The book stands on its fore-edge against the wall, vertical
#     or leaning on it by up to its in-hand angle.
# Why the slot: the thumb on the wall-side cover stands out 2 cm from it; a plain wall meets the
# thumb first, keeps the book 2-3 cm off and stops the thumb from opening. Tried before: a wall
# lower than the pinch (8 cm; the hand passes over it): a book whose top leads is pushed over its
# edge, and a book leaning on a low edge slides out beyond ~18 deg (the contact is level with its
# centre of mass).
# Only world-fixed targets, relative moves and measured forces are used (no camera frame: the
# standing book's camera yaw, the heading of its binding-to-fore-edge axis projected on the
# table, is meaningless while that axis points down). Never the book's true pose.
# Logged: the final hold (the wrist reads ~0 N once the book is let go); the benchmark
# (benchmarks/placements.py) judges success by ground truth for now.
name: lean_against_wall
kind: complex
description: stand the held book on its fore-edge flat against the low wall, release thumb first, withdraw
requires_grasp: true
produces_grasp: false
phases:
- name: lift
  duration: 0.6
  arms:
    right: {frame: start, xyz: [0, 0, 0.03], stiffness: stiff}
- name: carry
  duration: 2.0
  arms:
    right: {frame: world, xyz: [0.64, -0.42, 1.0]}
- name: lower
  duration: 1.5
  arms:
    right: {frame: start, xyz: [0, 0, -0.2], stiffness: [60, 60, 60, 1500, 1500, 400]}
  guard: {arm: right, axis: 2, above: 1.0}
- name: hover
  duration: 0.4
  arms:
    right: {frame: start, xyz: [0, 0, 0.005], stiffness: stiff}
- name: square
  duration: 3.0
  arms:
    right: {frame: start, xyz: [0.20, 0, 0], stiffness: [60, 60, 60, 300, 1500, 1500]}
  guard: {arm: right, axis: 0, below: -6.0}
- name: set_down
  duration: 0.8
  arms:
    right: {frame: start, xyz: [0, 0, -0.03], stiffness: [60, 60, 60, 300, 1500, 400]}
  guard: {arm: right, axis: 2, above: 1.0}
- name: release_thumb
  duration: 0.4
  arms:
    right: {frame: start, xyz: [0, 0, 0], hand_deg: [0, 30, 30, -60, 0, 30, 30]}
- name: release_fingers
  duration: 0.4
  arms:
    right: {frame: start, xyz: [0, 0, 0], hand_deg: [0, -10, 0, -60, 0, -10, 0]}
- name: withdraw
  duration: 1.0
  arms:
    right: {frame: start, xyz: [0, 0, 0.12], stiffness: stiff}
- name: retreat
  duration: 0.8
  arms:
    right: {frame: start, xyz: [-0.10, 0, 0.03]}
- name: hold
  duration: 1.0
  log: true
  arms:
    right: {hold: true}
