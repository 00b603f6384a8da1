# Slide a fingertip along the book edge that faces the robot.
# The right thumb (straight; fingers 1 and 3 bent back) finds the edge and the height of the
# top cover by touch, then presses the edge horizontally just below the top cover (6 mm below
# the top) and slides outwards along it past the right corner, while the left fist pins the
# book. There the two edges differ: the binding's rounded spine bulges beyond the covers and
# its curve pushes the finger up; at the fore-edge, head and tail the fingertip rests against
# the top cover's overhanging board edge, whose corner pushes it down. At the head or tail
# the spine's flat end face appears at the right corner (head towards the robot) or not
# (tail). The thumb tip is 0.0381 m from the TCP along the object's +x (hand pointing down).
name: slide
kind: sensing
probe_arms: [right]
description: fingertip slides along the robot-facing edge; spine vs overhanging covers
phases:
- name: approach
  duration: 1.2
  arms:
    left: {xyz: [0.05, 0.06, 0.16], hand: closed, stiffness: stiff}
    right: {xyz: [-0.21, -0.045, 0.06], hand: point, stiffness: stiff}
- name: pin
  duration: 0.8
  arms:
    left: {xyz: [0.05, 0.06, 0.02], stiffness: free_z,
           wrench: [0, 0, 0, 0, 0, -15]}
    right: {xyz: [-0.21, -0.045, 0.016]}
- name: find_edge
  duration: 3.0
  arms:
    right: {xyz: [-0.06, -0.045, 0.016], stiffness: [60, 60, 60, 300, 1500, 1500]}
  guard: {arm: right, axis: 0, below: -0.7}
- name: back_up
  duration: 0.5
  arms:
    right: {frame: start, xyz: [-0.015, 0.0, 0.045], stiffness: stiff}
- name: over_edge
  duration: 0.4
  arms:
    right: {frame: start, xyz: [0.027, 0.0, 0.0]}
- name: find_top
  duration: 2.0
  arms:
    right: {frame: start, xyz: [0.0, 0.0, -0.07], stiffness: [60, 60, 60, 1500, 1500, 300]}
  guard: {arm: right, axis: 2, above: 0.7}
- name: lift
  duration: 0.3
  arms:
    right: {frame: start, xyz: [0.0, 0.0, 0.012], stiffness: stiff}
- name: out
  duration: 0.4
  arms:
    right: {frame: start, xyz: [-0.03, 0.0, 0.0]}
- name: down  # tip centre 6 mm below the top: 12 mm (tip radius) + 6 mm below find_top + lift
  duration: 0.4
  arms:
    right: {frame: start, xyz: [0.0, 0.0, -0.030]}
- name: touch
  duration: 2.5
  arms:
    right: {frame: start, xyz: [0.06, 0.0, 0.0], stiffness: [60, 60, 60, 250, 1500, 1500]}
  guard: {arm: right, axis: 0, below: -0.7}
- name: preload
  duration: 0.4
  arms:
    right: {frame: start, xyz: [0.006, 0.0, 0.0], stiffness: [60, 60, 60, 250, 1500, 1500]}
- name: slide
  duration: 2.5
  log: true
  arms:
    right: {frame: start, xyz: [0.0, -0.07, 0.0], stiffness: [60, 60, 60, 250, 1500, 1500]}
- name: retreat
  duration: 0.5
  arms:
    right: {frame: start, xyz: [-0.05, 0.0, 0.05], stiffness: stiff}
- name: release
  duration: 0.6
  arms:
    left: {xyz: [0.05, 0.06, 0.16], stiffness: stiff}
    right: {xyz: [-0.21, -0.045, 0.12]}
