# handover_grasp on the books it was first tuned and measured on (thickness 2-4 cm, width
# 15-19 cm, length 21-26 cm, mass 0.35-0.8 kg; tasks/handover_grasp.yaml before its ranges
# were widened to 1.2-5 cm, 12-22 x 18-30 cm, 0.15-1.2 kg); the same skills, states and
# learning. The handover's results measured before the widening used these ranges
# (benchmarks/grasp.py --task handover_grasp_nominal compares with them).
# The handover grasp (paper Fig. 6): a second grasp-producing skill that works whatever edge
# faces the robot (skills/library/handover_grasp.yaml). It stands the book on the edge that
# faces the robot (after turning it by 90 deg if its long side points away from the robot)
# and the right hand takes it by the opposite one, so how the book is held depends on the
# state: by the spine in states open and top, by the fore-edge in binding and bottom.
name: handover_grasp_nominal
description: >-
  Grasp a randomised book by whichever edge faces the robot and pass it to the right hand.
world:
  object: book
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
# Which edge faces the robot. The order is the one rotate_90 (+90 deg of yaw) walks.
states:
  - {name: binding, yaw_deg: 0, description: the spine faces the robot}
  - {name: top, yaw_deg: 90, description: the head faces the robot}
  - {name: open, yaw_deg: 180, description: the fore-edge faces the robot}
  - {name: bottom, yaw_deg: 270, description: the tail faces the robot}
robot_preparation: rotate_90
sensing: [slide, poke, press]
preparatory: [rotate_90, rotate_180, rotate_270, flip, nothing]
complex_skill: handover_grasp
requires_grasp: false
produces_grasp: true
reward:
  measure: held_weight
  held: {arm: right, min_force_N: 1.5, max_force_N: 25.0, min_lift_m: 0.03,
         hold_seconds: 1.0, min_fraction: 0.9}
# On the robot (paper §V-A): alpha 15; lambda +1000 / -30, gamma 0 as in the simulations.
learning: {alpha: 15.0, cv_folds: 5, h_init: 200.0, gamma: 0.0, reward_success: 1000.0,
           reward_failure: -30.0, threshold: 0.9, window: 20}
# The physics-free stand-in (--robot fake): the grasp works from every state and holds the
# book by the edge that faced away from the robot once a book lying with its long side away
# from the robot (top, bottom) has been turned by +90 deg first, as the skill does.
fake:
  transitions:
    rotate_90: {binding: top, top: open, open: bottom, bottom: binding}
    rotate_180: {binding: open, top: bottom, open: binding, bottom: top}
    rotate_270: {binding: bottom, top: binding, open: top, bottom: open}
    flip: {binding: upside_down, top: upside_down, open: upside_down, bottom: upside_down}
  sensing: {slide: [0, 1, 2, 3], poke: [0, 1, 0, 1], press: [0, 0, 0, 0]}
  success_states: [binding, top, open, bottom]
  failure: 0.05
  # Its pinch from above holds the book off-centre (its fingertips 6 cm below the top, near
  # one end): a grip of its own, by whichever edge it pinches, that no placement's taught
  # stand-up accepts (on the simulated robot the lean fell 11 of 11 times with it).
  grips: {binding: fore_edge_off_centre, top: spine_off_centre, open: spine_off_centre,
          bottom: fore_edge_off_centre}
