# The paper's second problem (Hangl et al. 2016, §V-C): a small food box with a removable
# lid; the task is to put an object into it. The same sensing and preparatory skills as the
# book: poke should tell open from closed, and flip should take the lid off.
name: box_place
description: >-
  Put a small bar into a randomised food box: carry it above the box's visible centre, lower
  it, let go, retreat. Taught for the open box; with the lid on the bar ends on the lid.
world:
  object: box
  # models.box.BoxRanges fields: (lo, hi), uniform
  ranges:
    length: [0.16, 0.20]
    width: [0.11, 0.14]
    height: [0.040, 0.050]
    mass: [0.12, 0.30]
    lid_mass: [0.03, 0.08]
    mu: [0.35, 0.6]
    mu_lid: [0.35, 0.6]
  placement: {x: 0.58, y: 0.0, position_noise_m: 0.01, yaw_noise_deg: 5.0}
  # the supervisor puts the bar down at the robot's right, a removed lid far left
  item: [0.60, -0.33]
  aside: [0.95, 0.45]
# The supervisor prepares both (the robot cannot put a lid on).
states:
  - {name: open, yaw_deg: 0, lid: "off", description: the lid is away}
  - {name: closed, yaw_deg: 0, lid: "on", description: the lid is on}
sensing: [slide, poke, press]
preparatory: [rotate_90, rotate_180, rotate_270, flip, nothing]
complex_skill: place_in_box
requires_grasp: false
produces_grasp: false
reward:
  measure: placed_in_box
  held: {arm: right, min_force_N: 0.3, max_force_N: 25.0, min_lift_m: 0.03,
         hold_seconds: 0.5, min_fraction: 0.9}
  placed: {arm: right, max_force_N: 0.3, hold_seconds: 0.5, inset_m: 0.005, below_rim_m: 0.005}
learning: {alpha: 15.0, cv_folds: 5, h_init: 200.0, gamma: 0.0, reward_success: 1000.0,
           reward_failure: -30.0, threshold: 0.9, window: 20}
# The physics-free stand-in (--robot fake): flip takes the lid off a closed box and turns
# an open one over (placing then fails); rotations keep the lid where it is; poke tells open
# from closed, slide and press do not.
fake:
  transitions:
    flip: {closed: open, open: upside_down}
  sensing: {slide: [0, 0], poke: [0, 1], press: [0, 0]}
  success_states: [open]
  failure: 0.02
