# drop_into_box: put the book that book_grasp holds into the open bin (scene
# bimanual_table_placements: bin centre at world (0.50, -0.47) on the table, inside 0.28 x
# 0.36 m, floor top z = 0.76, rim z = 0.89). The skill hierarchy of the paper (Hangl et al.
# 2016, Fig. 6): a complex skill that needs the grasp of book_grasp.
#
# Mechanism: after book_grasp the right hand points down and pinches the standing book near its
# binding (fingers 1 and 3 on the robot-side cover, the thumb on the far one), the fore-edge
# hanging 11-15 cm below the fingertips, the book's centre ~9 cm beyond the TCP (+x). The hand
# lifts it clear of the rim and carries it (world-fixed target: the bin is fixed furniture; the
# world frame also turns the hand back to the nominal heading) so the book hangs over the far
# half of the bin, lowers it, compliant in z, until the fore-edge meets the floor (guard: the
# wrist no longer carries the book's weight and feels the floor, world Fz > 1 N), drags the top
# 5 cm towards the robot (the pinch acts as a hinge: the book tips about its fore-edge
# towards the robot's side of the bin, where there is room for its width), opens wide and
# withdraws upwards. The book falls flat onto the floor (or, if wider than the room, leans on
# the near wall), its centre well below the rim.
# The release must open wider than "open": in the pinch the thumb is held out at about -44 deg by
# the book (its command of +30 deg saturates the finger's torque), fingers 1 and 3 at +25 deg; an
# "open" command (-10 deg) would still squeeze the book.
# Only world-fixed targets, relative moves and measured forces are used (no camera frame: the
# standing book's camera yaw, the heading of its binding-to-fore-edge axis projected on the
# table, is meaningless while that axis points down). Never the book's true pose.
# Logged: the final hold (the wrist reads ~0 N once the book is let go); the benchmark
# (benchmarks/placements.py) judges success by ground truth for now.
name: drop_into_box
kind: complex
description: carry the held book over the open bin, lower it to the floor, open wide, withdraw
requires_grasp: true
produces_grasp: false
phases:
- name: lift
  duration: 1.0
  arms:
    right: {frame: start, xyz: [0, 0, 0.135], stiffness: stiff}
- name: carry
  duration: 2.0
  arms:
    right: {frame: world, xyz: [0.49, -0.47, 1.08]}
- name: lower
  duration: 1.6
  arms:
    right: {frame: world, xyz: [0.49, -0.47, 0.80], stiffness: [60, 60, 60, 1500, 1500, 400]}
  guard: {arm: right, axis: 2, above: 1.0}
- name: tip
  duration: 0.8
  arms:
    right: {frame: start, xyz: [-0.05, 0, 0]}
- name: release
  duration: 0.6
  arms:
    right: {frame: start, xyz: [0, 0, 0], hand_deg: [0, -20, 0, -70, 0, -20, 0]}
- name: withdraw
  duration: 1.0
  arms:
    right: {frame: start, xyz: [0, 0, 0.18], stiffness: stiff}
- name: hold
  duration: 1.0
  log: true
  arms:
    right: {hold: true}
