# lean_against_wall: stand the book that book_grasp holds on its fore-edge with a cover against
# the wall board (scene bimanual_table_placements: front face at world x = 0.86, facing the
# robot, y -0.62..-0.22, 8 cm high), let go and withdraw. The skill hierarchy of the paper
# (Hangl et al. 2016, Fig. 6): a complex skill that needs the grasp of book_grasp.
#
# Mechanism. After book_grasp the right hand points down and pinches the standing book 1-4 cm
# below its binding, fingers 1 and 3 on the robot-side cover, the thumb on the far one; the
# fore-edge hangs 11-15 cm below the fingertips, so it lands flat when the book is set down.
# The pinch is a hinge: three contacts on one line along the book's length, so the book swings
# about it, held only by friction, and hangs anywhere from 10 deg towards the robot to 13 deg
# away from it (the grasp leaves it so; thick heavy books lean away).
#  1. carry: lift, move (world-fixed target: the wall is fixed furniture) to 0.12-0.15 m in
#     front of the wall, the hand pitched 15 deg so the book's top leans towards the robot
#     (the hinge's friction mostly follows), and lower it (compliant in z) until the
#     fore-edge touches the table (guard: the wrist stops carrying the weight, Fz > 1 N); then
#     5 mm up.
#  2. square: move towards the wall, compliant in x. The fore-edge, leading because of the
#     pitch, meets the foot of the wall first; pushing on, the hinge turns the book until its
#     cover lies flat on the wall's face (vertical, the fore-edge flat) and the push is resisted
#     (guard: Fx < -6 N, more than the hinge's friction). A book whose top led would meet the
#     wall's top edge first and be pushed over it: the pitch makes the fore-edge lead for every
#     in-hand angle of the task's books.
#  3. set down (guard on the table) and let go thumb first: the thumb, on the wall side but above
#     the low wall, opens out over it while fingers 1 and 3 still press the book onto the wall;
#     then they open. Releasing the robot-side fingers first instead lets the thumb's
#     saturated push (its +30 deg command is ~74 deg from where the book holds it) shove the
#     book towards the robot, and it falls flat.
#  4. withdraw straight up and back. The book stands on its fore-edge at the wall, vertical or
#     resting on the wall's top edge, 0-1.5 cm in front of its face.
# Why the wall is low (8 cm): the finger on the wall-side cover (the thumb) sits 1-4 cm below the
# top edge and stands out 2 cm from the cover; a wall taller than the pinch meets the thumb
# first and keeps the book off it, and the thumb then cannot open. Pushing the top of a
# book that stands at the low wall tips it over the wall's edge (tried: a nudge after the
# release put thin and wide books at 50-60 deg), so the skill leaves it standing.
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
    right: {frame: start, xyz: [0, 0, 0.03], stiffness: [60, 60, 60, 1500, 1500, 1500]}
- name: carry
  duration: 2.0
  arms:
    right: {frame: world, xyz: [0.64, -0.42, 1.0], rpy: [0, 165, 0]}
- name: lower
  duration: 1.5
  arms:
    right: {frame: start, xyz: [0, 0, -0.2], stiffness: [60, 60, 60, 1500, 1500, 400]}
  guard: {arm: right, axis: 2, above: 1.0}
- name: hover
  duration: 0.4
  arms:
    right: {frame: start, xyz: [0, 0, 0.005], stiffness: [60, 60, 60, 1500, 1500, 1500]}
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
    right: {frame: start, xyz: [0, 0, 0.12], stiffness: [60, 60, 60, 1500, 1500, 1500]}
- name: retreat
  duration: 0.8
  arms:
    right: {frame: start, xyz: [-0.10, 0, 0.03]}
- name: hold
  duration: 1.0
  log: true
  arms:
    right: {hold: true}
