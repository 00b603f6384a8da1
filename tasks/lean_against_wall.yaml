# Lean against a wall (paper Fig. 6): a placement that needs the book held by its binding
# (the tabletop grasp's grip), so that the taught motion stands it on its fore-edge; held
# another way (the handover grasp) it lands on the wrong edge and falls
# (skills/library/lean_against_wall.yaml; the wall is in the scene
# models/scenes/bimanual_table_placements.dmd.yaml). Either learned grasp may prepare it;
# a grasp joins as a preparatory clip only once its own task is learned.
name: lean_against_wall
description: >-
  Carry the held book to the wall board, stand it on its fore-edge against the wall, let go.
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
complex_skill: lean_against_wall
reward:
  measure: stands_at_wall
  held: {arm: right, min_force_N: 1.5, max_force_N: 25.0, min_lift_m: 0.03,
         hold_seconds: 1.0, min_fraction: 0.9}
  placed: {arm: right, max_force_N: 0.5, hold_seconds: 0.5}
  # the wall's robot-facing face at x, centred at y, [0, width, height] (m), world frame
  furniture: {x: 0.86, y: -0.42, z: 0.75, size: [0.0, 0.40, 0.25]}
  stand: {max_tilt_deg: 35.0, max_gap_m: 0.03}
learning: {alpha: 15.0, cv_folds: 5, h_init: 200.0, gamma: 0.0, reward_success: 1000.0,
           reward_failure: -30.0, threshold: 0.9, window: 20}
# The physics-free stand-in: only the tabletop grasp's grip (by the spine) stands.
fake:
  sensing: {slide: [0, 1, 2, 3], poke: [0, 1, 0, 1], press: [0, 0, 0, 0]}
  success_grips: [spine]
  failure: 0.02
