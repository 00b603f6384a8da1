# Drop into a bin (paper Fig. 6): a placement that needs the book held; orientation does
# not matter, so either learned grasp serves (skills/library/drop_into_box.yaml; the bin is
# in the scene models/scenes/bimanual_table_placements.dmd.yaml). A grasp joins as a
# preparatory clip only once its own task is learned.
name: drop_into_box
description: >-
  Carry the held book over the bin beside the table and let it fall in.
world:
  object: book
  scene: bimanual_table_placements  # the wall and the bin
  # models.book.BookRanges fields: (lo, hi), uniform; small paperbacks to hardcovers
  ranges:
    width: [0.15, 0.19]
    length: [0.21, 0.26]
    thickness: [0.02, 0.04]
    cover_thickness: [0.0015, 0.003]
    overhang: [0.003, 0.005]
    spine_radius_fraction: [0.7, 1.0]
    mass: [0.35, 0.8]
    mu_cover: [0.35, 0.6]
    mu_pages: [0.25, 0.4]
    mu_spine: [0.35, 0.6]
  placement: {x: 0.58, y: 0.0, position_noise_m: 0.01, yaw_noise_deg: 5.0}
states:
  - {name: binding, yaw_deg: 0, description: the spine faces the robot}
  - {name: top, yaw_deg: 90, description: the head faces the robot}
  - {name: open, yaw_deg: 180, description: the fore-edge faces the robot}
  - {name: bottom, yaw_deg: 270, description: the tail faces the robot}
robot_preparation: rotate_90
sensing: [slide, poke, press]
preparatory: []  # only the learned grasps (the weigh gate), see grasps
requires_grasp: true
produces_grasp: false
grasps: [book_grasp_nominal, handover_grasp_nominal]
complex_skill: drop_into_box
reward:
  measure: in_bin
  held: {arm: right, min_force_N: 1.5, max_force_N: 25.0, min_lift_m: 0.03,
         hold_seconds: 1.0, min_fraction: 0.9}
  placed: {arm: right, max_force_N: 0.5, hold_seconds: 0.5, inset_m: 0.0, below_rim_m: 0.0}
  # the bin's floor (top of its bottom board) centre, yaw and inner size (m), world frame
  furniture: {x: 0.50, y: -0.47, z: 0.76, yaw_deg: 0.0, size: [0.28, 0.36, 0.13]}
learning: {alpha: 15.0, cv_folds: 5, h_init: 200.0, gamma: 0.0, reward_success: 1000.0,
           reward_failure: -30.0, threshold: 0.9, window: 20}
# The physics-free stand-in: any grip drops into the bin.
fake:
  sensing: {slide: [0, 1, 2, 3], poke: [0, 1, 0, 1], press: [0, 0, 0, 0]}
  failure: 0.02
