# Flip: turn the book over (a physical attempt; benchmarks/rotations.py measures how often).
#
# 1. Pinch and tilt up. One straight fingertip per hand (left finger 3, right finger 1, the
#    others bent back) squeezes the book at its left and right edges (object frame +-y) with
#    14 N of force control (zero y stiffness, feed-forward), 0.05 m from the centre towards
#    the far side. Lifting the tips (0.22 m) makes the book hang from them: its centre of mass
#    is on the robot side of the line through the tips, so it tilts up on its near edge, which
#    stays on the table until it is steep; the friction of the fingertip contacts then holds
#    it at that tilt (40-70 deg, depending on the book) as it leaves the table.
# 2. Tip over. The tips come down until the near edge lands (guard: the left wrist no longer
#    carries the book's weight), then move 0.15 m towards the robot and 0.03 m down: the
#    book turns about that edge past vertical; the tips open and it falls towards the robot
#    onto its former top cover.
# 3. Nudge. The tips sweep towards the robot 0.10 m above the table, 0.06 m either side of the
#    centre line: a book left standing on an edge is pushed over; a lying book passes under them.
# 4. Put back. The camera is read again (`reobserve`), the tips touch down on the table beside
#    the book (guards), squeeze it with soft springs and drag it back to the work place
#    (world x = 0.58, y = 0; table top at z = 0.75), let go and park.
#
# Only the camera (object frame) and measured forces are used. When the book tilts too little
# in 1. (light, thick books hold a shallow tilt), the tip-over drags its edge instead of turning
# it and it falls back unflipped, but flat.
name: flip
kind: preparatory
description: turn the book over (pinch, tilt up, tip over, put back)
phases:
- name: approach
  duration: 1.2
  arms:
    left: {xyz: [0.069, 0.203, 0.06], rpy: [0, 180, 0], stiffness: stiff, hand_deg: [0, -85, -30, -85, -30, 0, 0]}
    right: {xyz: [0.069, -0.203, 0.06], rpy: [0, 180, 0], stiffness: stiff, hand_deg: [0, 0, 0, -85, -30, -85, -30]}
- name: lower
  duration: 0.6
  arms:
    left: {xyz: [0.069, 0.203, 0.014], rpy: [0, 180, 0]}
    right: {xyz: [0.069, -0.203, 0.014], rpy: [0, 180, 0]}
- name: squeeze
  duration: 1.0
  arms:
    left: {xyz: [0.069, 0.083, 0.014], rpy: [0, 180, 0], stiffness: free_y, wrench: [0, 0, 0, 0, -14, 0]}
    right: {xyz: [0.069, -0.083, 0.014], rpy: [0, 180, 0], stiffness: free_y, wrench: [0, 0, 0, 0, 14, 0]}
- name: lift
  duration: 3.0
  arms:
    left: {xyz: [0.069, 0.083, 0.22], rpy: [0, 180, 0], stiffness: free_y, wrench: [0, 0, 0, 0, -14, 0]}
    right: {xyz: [0.069, -0.083, 0.22], rpy: [0, 180, 0], stiffness: free_y, wrench: [0, 0, 0, 0, 14, 0]}
- name: hold_up
  duration: 0.3
  arms:
    left: {hold: true}
    right: {hold: true}
- name: set_down
  duration: 3.0
  arms:
    left: {xyz: [0.069, 0.083, 0.0], rpy: [0, 180, 0], stiffness: free_y, wrench: [0, 0, 0, 0, -14, 0]}
    right: {xyz: [0.069, -0.083, 0.0], rpy: [0, 180, 0], stiffness: free_y, wrench: [0, 0, 0, 0, 14, 0]}
  guard: {arm: left, axis: 2, above: -0.4}
- name: tip_over
  duration: 1.5
  arms:
    left: {frame: start, xyz: [-0.15, 0, -0.03], stiffness: free_y, wrench: [0, 0, 0, 0, -14, 0]}
    right: {frame: start, xyz: [-0.15, 0, -0.03], stiffness: free_y, wrench: [0, 0, 0, 0, 14, 0]}
- name: release
  duration: 0.5
  arms:
    left: {frame: start, xyz: [0, 0.1, 0], stiffness: stiff}
    right: {frame: start, xyz: [0, -0.1, 0], stiffness: stiff}
- name: settle
  duration: 0.6
  arms:
    left: {frame: start, xyz: [0, 0, 0.12]}
    right: {frame: start, xyz: [0, 0, 0.12]}
- name: around
  duration: 0.8
  arms:
    left: {xyz: [0.119, 0.203, 0.2], rpy: [0, 180, 0]}
    right: {xyz: [0.119, -0.203, 0.2], rpy: [0, 180, 0]}
- name: in
  duration: 0.8
  arms:
    left: {xyz: [0.119, 0.093, 0.1], rpy: [0, 180, 0]}
    right: {xyz: [0.119, -0.093, 0.1], rpy: [0, 180, 0]}
- name: nudge
  duration: 1.0
  arms:
    left: {xyz: [-0.201, 0.093, 0.1], rpy: [0, 180, 0]}
    right: {xyz: [-0.201, -0.093, 0.1], rpy: [0, 180, 0]}
- name: clear
  # up and apart before the arms cross the work space again (the wrists would touch)
  duration: 0.6
  arms:
    left: {frame: start, xyz: [0.08, 0.1, 0.1]}
    right: {frame: start, xyz: [0.08, -0.1, 0.1]}
- name: regrip
  duration: 1.0
  reobserve: true
  arms:
    left: {xyz: [0.019, 0.203, 0.08], rpy: [0, 180, 0], stiffness: stiff}
    right: {xyz: [0.019, -0.203, 0.08], rpy: [0, 180, 0], stiffness: stiff}
- name: touch_l
  duration: 1.5
  arms:
    left: {frame: start, xyz: [0, 0, -0.1], stiffness: [60, 60, 60, 1500, 1500, 300]}
    right: {hold: true}
  guard: {arm: left, axis: 2, above: 1.0}
- name: touch_r
  duration: 1.5
  arms:
    left: {hold: true}
    right: {frame: start, xyz: [0, 0, -0.1], stiffness: [60, 60, 60, 1500, 1500, 300]}
  guard: {arm: right, axis: 2, above: 1.0}
- name: up2
  duration: 0.3
  arms:
    left: {frame: start, xyz: [0, 0, 0.003], stiffness: stiff}
    right: {frame: start, xyz: [0, 0, 0.003], stiffness: stiff}
- name: squeeze2
  duration: 1.0
  arms:
    left: {frame: start, xyz: [0, -0.115, 0], stiffness: [60, 60, 60, 1500, 400, 1500]}
    right: {frame: start, xyz: [0, 0.115, 0], stiffness: [60, 60, 60, 1500, 400, 1500]}
- name: drag
  duration: 1.8
  arms:
    left: {frame: world, xyz: [0.599, 0.088, 0.764], rpy: [0, 180, 0], stiffness: soft_xy}
    right: {frame: world, xyz: [0.599, -0.088, 0.764], rpy: [0, 180, 0], stiffness: soft_xy}
- name: release2
  duration: 0.6
  arms:
    left: {frame: world, xyz: [0.599, 0.203, 0.764], rpy: [0, 180, 0]}
    right: {frame: world, xyz: [0.599, -0.203, 0.764], rpy: [0, 180, 0]}
- name: lift2
  duration: 0.4
  arms:
    left: {frame: world, xyz: [0.599, 0.203, 0.81], rpy: [0, 180, 0], stiffness: stiff}
    right: {frame: world, xyz: [0.599, -0.203, 0.81], rpy: [0, 180, 0], stiffness: stiff}
- name: park
  duration: 1.0
  arms:
    left: {xyz: [0.05, 0.25, 0.16], hand: open}
    right: {xyz: [0.05, -0.25, 0.16], hand: open}
