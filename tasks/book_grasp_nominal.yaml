# book_grasp on the books it was first tuned and measured on (thickness 2-4 cm, width
# 15-19 cm, length 21-26 cm, mass 0.35-0.8 kg; tasks/book_grasp.yaml before its ranges
# were widened to 1.2-5 cm, 12-22 x 18-30 cm, 0.15-1.2 kg); the same skills, states and
# learning (`extends`: every key not given here is book_grasp's). On these books the
# width/length cue of the slide is unambiguous, so the demo (robotplay demo) plays this
# variant; results measured before the widening used these ranges.
extends: book_grasp
name: book_grasp_nominal
world:
  ranges:
    width: [0.15, 0.19]
    length: [0.21, 0.26]
    thickness: [0.02, 0.04]
    mass: [0.35, 0.8]
