name: handover_grasp
kind: complex
description: squeeze near the far edge, lift so the book hangs, set it down on its near edge, right hand pinches the top, left lets go
requires_grasp: false
produces_grasp: true
phases:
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
