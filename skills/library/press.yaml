# Press: squeeze the object between the two thumbs from the left and right (world ±y) and let
# go. Each thumb first finds the object's side by touch (coming in 2 cm above the table), then
# its top edge: up, 8 mm in over the side, down until it touches. The squeeze then meets the
# object at its top edges (the thumb-tip sphere's centre 4 mm above the top; on a book only
# the cover boards reach out that far on every side: the spine's curve and the recessed pages
# stay behind them). So where the thumbs stop tells the extent across, a long edge (binding or
# fore-edge towards the robot) from a short one (head or tail), but not which of the two.
# The top is felt at the outline (an earlier version felt it 5 cm from the centre, which on
# an open box is its floor: the thumbs went into the box and the press became a poke). The
# thumb tip is 0.0381 m from the TCP along the object's +x (hand down), its sphere 12 mm.
name: press
kind: sensing
description: squeeze the object's top edges between both thumbs; contact distance
phases:
- name: approach
  duration: 1.2
  arms:
    left: {xyz: [-0.0381, 0.17, 0.08], hand: point, stiffness: stiff}
    right: {xyz: [-0.0381, -0.17, 0.08], hand: point,
            stiffness: stiff}
- name: lower
  duration: 0.4
  arms:
    left: {xyz: [-0.0381, 0.17, 0.02]}
    right: {xyz: [-0.0381, -0.17, 0.02]}
- name: left_side
  duration: 2.0
  arms:
    left: {frame: start, xyz: [0, -0.15, 0], stiffness: [60, 60, 60, 1500, 300, 1500]}
  guard: {arm: left, axis: 1, above: 0.7}
- name: right_side
  duration: 2.0
  arms:
    right: {frame: start, xyz: [0, 0.15, 0], stiffness: [60, 60, 60, 1500, 300, 1500]}
  guard: {arm: right, axis: 1, below: -0.7}
- name: up  # the tip centre 7 cm higher: above any top (the guard left it 2 cm up)
  duration: 0.4
  arms:
    left: {frame: start, xyz: [0, 0.002, 0.07], stiffness: stiff}
    right: {frame: start, xyz: [0, -0.002, 0.07], stiffness: stiff}
- name: over  # tip centre 8 mm inside the side it touched (12 mm radius + 8 mm)
  duration: 0.3
  arms:
    left: {frame: start, xyz: [0, -0.022, 0]}
    right: {frame: start, xyz: [0, 0.022, 0]}
- name: left_find_top
  duration: 1.5
  arms:
    left: {frame: start, xyz: [0, 0, -0.09], stiffness: [60, 60, 60, 1500, 1500, 300]}
  guard: {arm: left, axis: 2, above: 0.7}
- name: right_find_top
  duration: 1.5
  arms:
    right: {frame: start, xyz: [0, 0, -0.09], stiffness: [60, 60, 60, 1500, 1500, 300]}
  guard: {arm: right, axis: 2, above: 0.7}
- name: lift
  duration: 0.3
  arms:
    left: {frame: start, xyz: [0, 0, 0.02], stiffness: stiff}
    right: {frame: start, xyz: [0, 0, 0.02], stiffness: stiff}
- name: out
  duration: 0.4
  arms:
    left: {frame: start, xyz: [0, 0.04, 0]}
    right: {frame: start, xyz: [0, -0.04, 0]}
- name: down  # tip centre 4 mm above the top: 12 mm (tip radius) - 4 mm below find_top
  duration: 0.4
  arms:
    left: {frame: start, xyz: [0, 0, -0.028]}
    right: {frame: start, xyz: [0, 0, -0.028]}
- name: left_in
  duration: 2.0
  arms:
    left: {frame: start, xyz: [0, -0.08, 0], stiffness: [60, 60, 60, 1500, 300, 1500]}
  guard: {arm: left, axis: 1, above: 0.7}
- name: right_in
  duration: 2.0
  arms:
    right: {frame: start, xyz: [0, 0.08, 0], stiffness: [60, 60, 60, 1500, 300, 1500]}
  guard: {arm: right, axis: 1, below: -0.7}
- name: squeeze
  duration: 1.2
  log: true
  arms:
    left: {frame: start, xyz: [0, 0, 0], stiffness: free_y,
           wrench: [0, 0, 0, 0, -3.0, 0]}
    right: {frame: start, xyz: [0, 0, 0], stiffness: free_y,
            wrench: [0, 0, 0, 0, 3.0, 0]}
- name: release
  duration: 0.6
  arms:
    left: {frame: start, xyz: [0, 0.05, 0.06], stiffness: stiff}
    right: {frame: start, xyz: [0, -0.05, 0.06], stiffness: stiff}
