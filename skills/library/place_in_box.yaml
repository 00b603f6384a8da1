# place_in_box: the box task's complex skill, taught for the open box. The right hand takes
# the bar from where the supervisor put it (the camera's item frame), carries it above the
# box's visible centre (object frame), lowers it until 1 cm above the box floor or until it
# meets something (guard), opens the hand, retreats and holds still (logged).
#
# The bar is taken in the SDH's parallel grasp: thumb (finger 2) on its far face, fingers 1
# and 3 (0.066 m apart) on its near face; the TCP (the straight fingertips' centre) sits
# 9.5 mm nearer the robot than the bar's centre, midway between thumb and fingers.
# Reward (tasks.vocabulary.placed_reward): the wrist no longer carries the bar and the
# cameras see it inside the box's footprint below its rim. With the lid on, lowering stops
# on the lid (guard) and the bar is let go there: above the rim, a failure. Only the cameras
# (object and item frames) and measured forces are used; nothing reads whether the lid is on.
name: place_in_box
kind: complex
description: carry the bar above the box's visible centre, lower it, let go, retreat
requires_grasp: false
produces_grasp: false
phases:
- name: approach
  duration: 1.5
  arms:
    left: {xyz: [0.05, 0.25, 0.16], stiffness: stiff}
    right: {frame: item, xyz: [-0.0045, 0, 0.12], hand: open,
            stiffness: stiff}
- name: descend
  duration: 1.2
  arms:
    right: {frame: item, xyz: [-0.0045, 0, 0.0]}
  guard: {arm: right, axis: 2, above: 2.0}
- name: close
  duration: 1.0
  arms:
    right: {frame: start, xyz: [0, 0, 0], hand_deg: [0, 2, 2, 30, 30, 2, 2]}
- name: lift
  duration: 1.2
  arms:
    right: {frame: start, xyz: [0, 0, 0.15]}
- name: carry
  duration: 1.5
  arms:
    right: {xyz: [-0.0045, 0, 0.13]}
- name: lower
  duration: 1.5
  arms:
    right: {xyz: [-0.0045, 0, 0.035], stiffness: [60, 60, 60, 1500, 1500, 600]}
  guard: {arm: right, axis: 2, above: 1.5}
- name: release
  duration: 0.6
  arms:
    right: {frame: start, xyz: [0, 0, 0], hand_deg: [0, -4, 4, 0, 0, -4, 4]}
- name: retreat
  duration: 1.0
  arms:
    right: {frame: start, xyz: [0, 0, 0.12], stiffness: stiff}
- name: hold
  duration: 0.8
  log: true
  arms:
    right: {hold: true}
