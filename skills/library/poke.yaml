# Poke: the right thumb presses down on the centre of the front cover (3 N) and lets go.
# The cover feels the same in every orientation of the book.
name: poke
kind: sensing
probe_arms: [right]
description: press the cover's centre with a fingertip
phases:
- name: approach
  duration: 1.2
  arms:
    left: {xyz: [0.05, 0.25, 0.16], hand: closed, stiffness: stiff}
    right: {xyz: [-0.0381, 0.0, 0.08], hand: point, stiffness: stiff}
- name: descend
  duration: 2.5
  arms:
    right: {xyz: [-0.0381, 0.0, -0.01], stiffness: [60, 60, 60, 1500, 1500, 400]}
  guard: {arm: right, axis: 2, above: 0.7}
- name: poke
  duration: 1.2
  log: true
  arms:
    right: {frame: start, xyz: [0.0, 0.0, 0.0], stiffness: free_z,
            wrench: [0, 0, 0, 0, 0, -3.0]}
- name: retreat
  duration: 0.6
  arms:
    right: {xyz: [-0.0381, 0.0, 0.08], stiffness: stiff}
