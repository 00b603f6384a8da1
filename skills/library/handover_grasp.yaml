# handover_grasp: a second grasp that works whatever edge faces the robot (paper Fig. 6). The
# book is squeezed between one fingertip of each hand, lifted so that it hangs, stood up on the
# edge that faced the robot, and handed over to a right-hand pinch of its top edge, the edge
# that faced away. Which edge the right hand ends up holding therefore depends on the state:
# the binding only in state open (tabletop grasp: always the binding).
# Only the camera (object frame, outline, the face's tilt) and measured forces are used; never
# which edge is which.
#
#  1. squeeze + hang (as flip): left finger 3 and right finger 1 straight, the other fingers
#     bent back; the tips squeeze the book's left and right edges (object frame +-y, 14 N of
#     force control, zero y stiffness) 1.5 cm from the far edge (anchor on the camera's
#     outline). Lifting 0.27 m makes the book hang from the line through the tips: its centre
#     of mass swings below it, the robot-facing edge down; the tips' friction holds it 65-90 deg
#     from level (steeper for the head/tail, whose extent along x is the length).
#  2. set down + stand up: lower until the left wrist no longer carries the book (guard); the
#     book stands on its robot-facing edge, leaning away. Both tips move towards the robot,
#     still squeezing, until the camera sees the face vertical (tilt guard, 89 deg): the book
#     turns about its bottom edge.
#  3. hand-off: the right tip becomes a spring at its measured pose (2 mm preload) and the left
#     squeezes with only 1 N, so that when the right tip backs off (slowly, 2 cm) the left's
#     push does not slide the standing book along the table; the left then holds it with a
#     1 mm spring. Larger left forces slid the book off; without a hold it falls.
#  4. pinch from above (as book_grasp's last step): the right hand goes up, over the book's
#     top relative to where its tip was (the top is just above the tips), 0.4 of the outline's
#     half extent towards its own side of the centre (clear of the left hand), comes down with
#     its thumb until it touches the top (guard), straddles it and closes: fingers on the
#     robot-side cover, thumb on the far one. The left tip lets go and parks; the right lifts 6 cm and
#     holds (logged).
# Reward: tasks.vocabulary.held_reward on the logged lift+hold (wrist |F| = the book's weight).
# Known failures (benchmarks/grasp.py --task handover_grasp; README): in states top and bottom
# one tip squeezes the rounded spine; a point pressing a convex cylinder is laterally unstable
# beyond the friction angle (a few mm of sideways shift for a 1-2 cm spine radius), so a bump
# on landing or standing up turns the book about the other tip (top 36 %, bottom 71 %). In
# state binding the book stands on its spine and tips over during the hand-off (64 %). Idea
# not tried: squeeze the flat short edges (head and tail) in every state, i.e. along the
# object frame's x when the camera's outline says the long edges are +-y (a second program).
name: handover_grasp
kind: complex
description: squeeze near the far edge, lift so the book hangs, set it down on its near edge, right hand pinches the top, left lets go
requires_grasp: false
produces_grasp: true
phases:
# ---- 1. squeeze near the far edge and lift: the book hangs from the tips ------------------------
- name: approach
  duration: 1.2
  arms:
    left: {xyz: [-0.015, 0.203, 0.06], anchor: [1, 0, 0], rpy: [0, 180, 0], stiffness: [60, 60, 60, 1500, 1500, 1500], hand_deg: [0, -85, -30, -85, -30, 0, 0]}
    right: {xyz: [-0.015, -0.203, 0.06], anchor: [1, 0, 0], rpy: [0, 180, 0], stiffness: [60, 60, 60, 1500, 1500, 1500], hand_deg: [0, 0, 0, -85, -30, -85, -30]}
- name: lower
  duration: 0.6
  arms:
    left: {xyz: [-0.015, 0.203, 0.014], anchor: [1, 0, 0], rpy: [0, 180, 0]}
    right: {xyz: [-0.015, -0.203, 0.014], anchor: [1, 0, 0], rpy: [0, 180, 0]}
- name: squeeze
  duration: 1.0
  arms:
    left: {xyz: [-0.015, 0.083, 0.014], anchor: [1, 0, 0], rpy: [0, 180, 0], stiffness: [60, 60, 60, 1500, 0, 1500], wrench: [0, 0, 0, 0, -14, 0]}
    right: {xyz: [-0.015, -0.083, 0.014], anchor: [1, 0, 0], rpy: [0, 180, 0], stiffness: [60, 60, 60, 1500, 0, 1500], wrench: [0, 0, 0, 0, 14, 0]}
- name: lift
  duration: 3.0
  arms:
    left: {frame: start, xyz: [0, 0, 0.27], stiffness: [60, 60, 60, 1500, 0, 1500], wrench: [0, 0, 0, 0, -14, 0]}
    right: {frame: start, xyz: [0, 0, 0.27], stiffness: [60, 60, 60, 1500, 0, 1500], wrench: [0, 0, 0, 0, 14, 0]}
- name: hang
  duration: 1.0
  arms:
    left: {hold: true}
    right: {hold: true}
# ---- 2. set it down on its robot-facing edge, stand it up (camera tilt guard) -------------------
- name: set_down
  duration: 3.0
  arms:
    left: {frame: start, xyz: [0, 0, -0.27], stiffness: [60, 60, 60, 1500, 0, 1500], wrench: [0, 0, 0, 0, -14, 0]}
    right: {frame: start, xyz: [0, 0, -0.27], stiffness: [60, 60, 60, 1500, 0, 1500], wrench: [0, 0, 0, 0, 14, 0]}
  guard: {arm: left, axis: 2, above: -0.4}
- name: settle
  duration: 0.5
  arms:
    left: {hold: true}
    right: {hold: true}
- name: stand_up
  duration: 2.5
  arms:
    left: {frame: start_object, xyz: [-0.10, 0, -0.01], stiffness: [60, 60, 60, 600, 0, 1500], wrench: [0, 0, 0, 0, -14, 0]}
    right: {frame: start_object, xyz: [-0.10, 0, -0.01], stiffness: [60, 60, 60, 600, 0, 1500], wrench: [0, 0, 0, 0, 14, 0]}
  guard: {signal: tilt, above: 89.0}
- name: settle_2
  duration: 0.5
  arms:
    left: {hold: true}
    right: {hold: true}
# ---- 3. hand-off: the right tip lets go, the left tip holds the standing book -------------------
- name: resync_r
  duration: 0.1
  arms:
    left: {hold: true}
    right: {hold: true}
  guard: {arm: right, axis: 2, above: -1000}
- name: springs
  duration: 0.5
  arms:
    left: {frame: start_object, xyz: [0, 0, 0], stiffness: [60, 60, 60, 1500, 0, 1500], wrench: [0, 0, 0, 0, -1.0, 0]}
    right: {frame: start_object, xyz: [0, 0.002, 0], stiffness: [60, 60, 60, 1500, 1500, 1500]}
- name: right_release
  duration: 1.5
  arms:
    left: {hold: true}
    right: {frame: start_object, xyz: [0, -0.02, 0]}
- name: resync_l
  duration: 0.1
  arms:
    left: {hold: true}
    right: {hold: true}
  guard: {arm: left, axis: 2, above: -1000}
- name: left_spring
  duration: 0.3
  arms:
    left: {frame: start_object, xyz: [0, -0.001, 0], stiffness: [60, 60, 60, 1500, 1500, 1500]}
    right: {hold: true}
# ---- 4. the right hand pinches the top edge from above; the left lets go ---------------------------
- name: right_out
  duration: 0.5
  arms:
    right: {frame: start_object, xyz: [0, -0.03, 0.0]}
- name: right_up
  duration: 0.8
  arms:
    right: {frame: start, xyz: [0, 0, 0.2], hand: open}
- name: over_top
  duration: 1.0
  arms:
    right: {frame: start_object, xyz: [-0.045, 0.089, 0], anchor: [0, 0.6, 0]}
- name: touch_top
  duration: 2.0
  arms:
    right: {frame: start_object, xyz: [0, 0, -0.2], stiffness: [60, 60, 60, 1500, 1500, 400]}
  guard: {arm: right, axis: 2, above: 0.7}
- name: clear_top
  duration: 0.4
  arms:
    right: {frame: start_object, xyz: [0, 0, 0.01], stiffness: [60, 60, 60, 1500, 1500, 1500]}
- name: straddle
  duration: 0.6
  arms:
    right: {frame: start_object, xyz: [0.0435, 0, 0]}
- name: descend
  duration: 0.8
  arms:
    right: {frame: start_object, xyz: [0, 0, -0.05]}
- name: close
  duration: 1.0
  arms:
    right: {frame: start_object, xyz: [0, 0, 0], hand_deg: [0, 30, 30, 30, 30, 30, 30]}
- name: left_out
  duration: 0.5
  arms:
    left: {frame: start_object, xyz: [0, 0.04, 0.0]}
- name: left_park
  duration: 0.8
  arms:
    left: {xyz: [0.08, 0.28, 0.30], hand: open}
- name: lift_book
  duration: 1.5
  log: true
  arms:
    right: {frame: start_object, xyz: [0, 0, 0.06]}
- name: hold
  duration: 1.5
  log: true
  arms:
    right: {hold: true}
