# handover_grasp: a second grasp that works whatever edge faces the robot (paper Fig. 6). The
# book is squeezed between one fingertip of each hand, lifted so that it hangs, stood up on the
# edge that faced the robot, gripped at one corner by the left hand while the right hand lets
# go, and taken from above by a right-hand pinch of its top edge (the edge that faced away).
# Which edge the right hand ends up holding therefore depends on the state (with the turn of
# step 0): the spine in states open and top, the fore-edge in binding and bottom (tabletop
# grasp: always the spine). Only the camera (object frame, outline, the face's tilt) and
# measured forces are used; never which edge is which.
#
#  0. feel the edges (the spine is round): the straight fingertips touch the middles of the
#     book's left and right edges (5 N towards each other, near the table), back off 3 mm, rise
#     and land 6 mm further in (force guard, one hand after the other). On the flat edge of a
#     board (head, tail, fore-edge) a tip lands on the cover's top; on the round spine, which
#     sticks out beyond the boards at every height, it lands on the spine's shoulder, lower:
#     measured 2-16 mm lower (2 mm on a 1.3 cm book), against at most 0.4 mm between two flat
#     edges (benchmarks/grasp.py --seed 0 and 1 books, states binding/open against top/bottom).
#     Heights that differ by more than 1 mm ("when: uneven:0.001") mean the spine faces left
#     or right: the book is turned by +90 deg first (rotate_90's phases), so that the squeeze
#     below lands on the head and the tail, never on the round spine (a fingertip on the spine
#     slides along it as the book swings up to hang: 0 of 20 held in top and bottom without
#     the turn). The camera's outline cannot tell: turning when the book lies long side away
#     misjudged every book wider than long (its spine is the short side) and guessed on
#     nearly square ones; it failed 11 of 12 trials on the three such books of the wider
#     ranges' seed-0 sample. The approach below re-reads the camera.
#  0b. after a turn, square the book: the twirl stops up to 16 deg short on thin books (their
#     tips slip), and a book squeezed that far off the axes hung twisted and dropped out while
#     the left hand gripped. rotate_90's tips take the book's edges again and travel to where
#     they would be on a book lying square (targets in the frame object_axes: the camera's
#     centre, the robot's axes). Measured: 8.3 and 13.5 deg off turn into 0.7 and 5.9 deg; a
#     few degrees off stay (the springs' lag). A turn that stopped more than 45 deg short
#     would be squared to the wrong axis (traced on a 2.4 cm, 22 cm wide book: its right tip
#     rode up the spine onto the cover during the twirl; on a 22 cm square 1 kg book the
#     twirl turned 38 deg, on a 21 x 18.5 cm one 30 deg), so the camera's yaw after the turn
#     is compared with its yaw before ("when: short_turn:12": the book ended 12-45 deg
#     counter-clockwise of where it started, modulo 90 deg) and such a book is turned once
#     more (rotate_90's phases again) before the squaring.
#  1. squeeze + hang: the left hand's outer finger (1) and the right hand's finger 1 straight,
#     the others bent back; the tips squeeze the book's left and right edges (object frame
#     +-y, 14 N of force control, zero y stiffness, loaded across the finger so that its joints
#     carry nothing) 3.4 cm from the far edge. The TCP goes to -6 mm + 0.4 thickness; the
#     fingertip sphere's centre is at the TCP (measured within 0.5 mm, finger straight, hand
#     pointing down), so it rests on the table (its 12 mm radius) under books up to 4.5 cm,
#     and the finger's capsule above it meets the top board's edge. (At 4 mm + 0.2
#     thickness the spheres met the top board's edge, a few mm below the top face of a thin
#     book, and slid off it towards the robot while the book was stood up.) The left palm is
#     over the book, so its thumb and finger 3 are free for step 3. Lifting 0.27 m makes the
#     book hang from the line through the tips, its robot-facing edge down.
#     The squeeze follows the book's weight: after 3 cm of lift the hands feel the load
#     ("weigh", a measure phase; measured 60 % of the weight on 21 cm wide books whose near
#     edge is still on the table, 80-99 % on 12.7 cm wide ones) and squeeze with 5 N + 1.4 N
#     per newton of it for the rest of the lift (the heaviest books about 14 N as before, a
#     0.32 kg one 9 N), and with 5 N + 0.9 N per newton of the hanging weight (the load
#     "hang" measures) during the tip-up. At a constant 14 N, the two contacts of each tip
#     (the sphere below, the capsule at the top board) held a 1.7 cm, 0.32 kg, 12.7 cm wide
#     book by friction as flat as 15 deg, and the left hand lost it in every state.
#  1b. tip up: both hands pitch by up to 25 deg about the fingertip line until the camera sees
#     the face 78 deg steep (tilt guard); the book, held by sticking friction, turns with the
#     tips. Friction at the tips holds a light, narrow book where it stops swinging (54-59 deg
#     for 0.4 kg, 15 cm wide books); it then landed flatter still, and the stand-up push slid
#     it along the table instead of turning it up.
#  1c. books under 2.5 cm (outline thickness; phases "when: thinner:0.025"): the left hand grips
#     the head-top corner while the book still hangs, then both set it down on its edge and go
#     on at step 4 (steps 2 and 3 are for the thicker books, "when: thicker:0.025"). The
#     tip spheres rest on the table under a thin book, so they squeeze the end faces near one
#     cover, and a thin book stood on its edge is stable only while the tips hold it: once the
#     right tip let go (or slipped off its end face's edge during the hand-off), it fell over
#     about its end or twisted about the left hand's grip (traced: 1.3-1.7 cm books). A hanging
#     book hangs below the tips instead. The hands feel its weight while it hangs ("measure"
#     on phase hang) and squeeze from now on with 12 N + 1 N per newton of it (14 N before:
#     books of 0.8-1.1 kg slid out of the tips while the left hand gripped; 2 x 14 N x the
#     covers' friction 0.35-0.6 is 10-17 N against their 8-11 N of weight; "wrench_per_load").
#     The left hand turns 50 deg about its fingertip, still squeezing, swings its thumb and
#     finger 3 down and closes them in 2 s (in 1 s the closing fingers swung the hanging book
#     past vertical and out of the grip) with the knuckle at 15 deg, which puts finger 3
#     opposite the thumb: at 0 deg they press 1.6 cm apart along the book, and that couple
#     twisted the standing book about the vertical once the right tip had gone. In the air
#     the fingers close only to 10 deg: closed to 25 deg, the grip turned 0.9-1 kg books in
#     their own plane and their end faces slid off the tips (traced on a 1.6 cm, 0.87 kg,
#     18.5 cm wide book, lost in three states; two 12.5 cm wide ones in three trials). They
#     close to 25 deg once the book stands on the table ("air_tighten"), for the hand-off.
#  2. set down + stand up (books from 2.5 cm; a thin book, already gripped, is lowered at 9
#     cm/s until the right wrist no longer carries it: the softly gripping left hand carries
#     too little for that guard; then the left arm's target is re-synced, or its tracking lag
#     pressed the book into the table, 22 N, and a light one sagged to 63 deg). Lower quickly to about 3 cm
#     above where the edge of a vertically hanging book would touch (0.28 m less the outline's
#     depth: per_depth), then at 2 cm/s until the left wrist no longer carries it (guard). A
#     narrow thick book hangs from the tips like a pendulum, the tips near its bottom cover and
#     its centre of mass only 3 cm towards the robot: traced, a 4.7 cm, 0.22 kg one swung
#     between 35 and 68 deg for seconds; lowered at 9 cm/s, it touched at the flat end of a
#     swing and lay flat. Lowered slowly, it touches near its lowest, steepest point.
#     If the camera sees the face less than 72 deg steep ("raise"), both hands carry 40 % of
#     the weight they felt at the hang (force control up, no z stiffness: wrench_per_load)
#     while they move 5 cm towards the robot: the tips hold the book W - 3.4 cm from the edge
#     it stands on and its centre of mass is W/2 from it, so 80 % of its weight lifted there
#     outweighs gravity's turn about that edge, and the book turns up instead of sliding. (Narrow
#     books of 0.7-0.86 kg landed at 50-63 deg, sagged to 40-46 and the stiff stand-up pushed
#     them along the table: 0 of 3.) The targets then re-sync to where the hands are. Then both
#     tips move towards the robot, still squeezing, until the camera sees the face slightly
#     past vertical (tilt guard, 92 deg): the book turns about its bottom edge and stands on it.
#  3. hand-off: the squeeze softens to 5 N and the right tip becomes a stiff wall (2 mm
#     preload), the left hand turns 35 deg about its fingertip (vertical axis), which brings its
#     thumb behind the far cover and its finger 3 in front of the near one; both swing down
#     opened 20 deg and close: the left hand grips the book's head-top corner (finger 1 on the
#     end face, thumb and finger 3 across the covers). A book standing on its round spine
#     cannot stand alone (its centre of mass is far above the spine's radius), a fingertip on
#     its end cannot hold it, and a support behind one end lets it tip over about the diagonal:
#     a grip can. The left hand stiffens (no more push: with a push it slid the book 8 cm
#     along the table when the right tip lost the tail during the next move), both hands move
#     the book back upright (the softened squeeze let it lean towards the robot; tilt guard
#     below 91 deg), and the right backs off.
#  4. pinch from above: the right hand opens wide (fingers -30 deg), goes up and over the
#     standing book where the camera sees it now (re-read: its heading too, for a thin book
#     can turn by up to 30 deg about the vertical while the left hand grips), over its
#     mid-plane and 3.5 cm in from its end, so that finger 3 is on the book (placed from its
#     own squeezing fingertip, the hand had finger 3 past the end and pinched with finger 1
#     against the thumb, which do not oppose each other; 5 cm in, its palm met the left arm's
#     wrist over a 19 cm long book, whose other corner the left hand grips, and the descent's
#     force guard fired above the book), comes straight down 22.6 cm (force guard) and
#     closes, stiff again: fingers on one cover, thumb on the other. The left hand opens and
#     leaves; the right lifts 6 cm and holds (logged).
# Reward: tasks.vocabulary.held_reward on the logged lift+hold (wrist |F| = the book's weight).
# Measured by benchmarks/grasp.py --task handover_grasp --n 20 on seeds 0, 1 and 2
# (docs/results.md, "Handover grasp"; the history of this skill is in CHANGELOG.md). Known
# failures: three 21.6-21.7 cm wide books jam
# the hands at top (the right palm meets the left arm's wrist while the left hand grips);
# thin wide books (a 1.8 cm, 1.02 kg book at cover friction 0.35 slides out of the tips as
# it swings up; three 18.5-21.7 cm wide ones at bottom); the 1.3 cm book at top and bottom;
# 4.9 cm heavy wide books that the left grip tilts past the restand at bottom; a 22 cm square
# 1 kg book that the twirl turns only 38 deg at bottom.
name: handover_grasp
kind: complex
description: (feel the edges; turn a book whose spine faces sideways first) squeeze near the far edge, lift so it hangs, roll it up between the tips, stand it on its near edge, the left hand grips a corner, the right pinches the top
requires_grasp: false
produces_grasp: true
phases:
# ---- 0. feel which edges face left and right: the round spine lands a fingertip lower ---------
- name: probe_approach
  duration: 1.2
  reobserve: true
  arms:
    left: {xyz: [0.019, 0.007, 0.06], anchor: [0, 1, 0], rpy: [0, 180, 0], stiffness: stiff, hand_deg: [0, 0, 0, -85, -30, -85, -30]}
    right: {xyz: [0.019, -0.073, 0.06], anchor: [0, -1, 0], rpy: [0, 180, 0], stiffness: stiff, hand_deg: [0, 0, 0, -85, -30, -85, -30]}
- name: probe_lower
  duration: 0.6
  arms:
    left: {xyz: [0.019, 0.007, 0.0125], anchor: [0, 1, 0], rpy: [0, 180, 0]}
    right: {xyz: [0.019, -0.073, 0.0125], anchor: [0, -1, 0], rpy: [0, 180, 0]}
- name: probe_touch
  duration: 1.0
  arms:
    left: {xyz: [0.019, 0.017, 0.0125], rpy: [0, 180, 0], stiffness: free_y, wrench: [0, 0, 0, 0, -5, 0]}
    right: {xyz: [0.019, -0.083, 0.0125], rpy: [0, 180, 0], stiffness: free_y, wrench: [0, 0, 0, 0, 5, 0]}
- name: probe_sync_left
  duration: 0.1
  arms:
    left: {frame: start, xyz: [0, 0, 0]}
    right: {frame: start, xyz: [0, 0, 0]}
  guard: {arm: left, axis: 2, above: -1000}
- name: probe_sync_right
  duration: 0.1
  arms:
    left: {hold: true}
    right: {frame: start, xyz: [0, 0, 0]}
  guard: {arm: right, axis: 2, above: -1000}
- name: probe_off
  duration: 0.3
  arms:
    left: {frame: start_object, xyz: [0, 0.003, 0], stiffness: stiff}
    right: {frame: start_object, xyz: [0, -0.003, 0], stiffness: stiff}
- name: probe_up
  duration: 0.6
  arms:
    left: {frame: start_object, xyz: [0, 0, 0.03], per_thickness: [0, 0, 0.6]}
    right: {frame: start_object, xyz: [0, 0, 0.03], per_thickness: [0, 0, 0.6]}
- name: probe_in
  duration: 0.5
  arms:
    left: {frame: start_object, xyz: [0, -0.009, 0]}
    right: {frame: start_object, xyz: [0, 0.009, 0]}
- name: probe_land_left
  duration: 1.5
  arms:
    left: {frame: start_object, xyz: [0, 0, -0.045], per_thickness: [0, 0, -0.6]}
    right: {hold: true}
  guard: {arm: left, axis: 2, above: 1.5}
- name: probe_land_right
  duration: 1.5
  arms:
    left: {hold: true}
    right: {frame: start_object, xyz: [0, 0, -0.045], per_thickness: [0, 0, -0.6]}
  guard: {arm: right, axis: 2, above: 1.5}
- name: probe_rest
  duration: 0.4
  measure: true
  arms:
    left: {hold: true}
    right: {hold: true}
- name: probe_lift
  duration: 0.5
  arms:
    left: {frame: start, xyz: [0, 0, 0.08], stiffness: stiff}
    right: {frame: start, xyz: [0, 0, 0.08], stiffness: stiff}
- {name: turn, include: rotate_90, when: 'uneven:0.001'}
- {name: turn_again, include: rotate_90, when: 'short_turn:12'}
# ---- 0b. after a turn: square the book to the robot's axes (the twirl may stop short) ----------
- name: square_approach
  duration: 1.0
  reobserve: true
  when: 'uneven:0.001'
  arms:
    left: {xyz: [0.019, 0.203, 0.06], rpy: [0, 180, 0], stiffness: stiff, hand_deg: [90, -85, -30, -85, -30, 0, 0]}
    right: {xyz: [0.019, -0.203, 0.06], rpy: [0, 180, 0], stiffness: stiff, hand_deg: [90, 0, 0, -85, -30, -85, -30]}
- name: square_lower
  duration: 0.4
  when: 'uneven:0.001'
  arms:
    left: {xyz: [0.019, 0.203, 0.004], per_thickness: [0, 0, 0.5], rpy: [0, 180, 0]}
    right: {xyz: [0.019, -0.203, 0.004], per_thickness: [0, 0, 0.5], rpy: [0, 180, 0]}
- name: square_squeeze
  duration: 1.0
  when: 'uneven:0.001'
  arms:
    left: {xyz: [0.019, 0.088, 0.004], per_thickness: [0, 0, 0.5], rpy: [0, 180, 0], stiffness: soft_xy}
    right: {xyz: [0.019, -0.088, 0.004], per_thickness: [0, 0, 0.5], rpy: [0, 180, 0], stiffness: soft_xy}
- name: square_twirl
  duration: 1.5
  when: 'uneven:0.001'
  arms:
    left: {frame: object_axes, xyz: [0.019, 0.088, 0.004], per_thickness: [0, 0, 0.5], rpy: [0, 180, 0]}
    right: {frame: object_axes, xyz: [0.019, -0.088, 0.004], per_thickness: [0, 0, 0.5], rpy: [0, 180, 0]}
- name: square_settle
  duration: 0.4
  when: 'uneven:0.001'
  arms:
    left: {hold: true}
    right: {hold: true}
- name: square_release
  duration: 0.5
  when: 'uneven:0.001'
  arms:
    left: {frame: object_axes, xyz: [0.019, 0.203, 0.004], per_thickness: [0, 0, 0.5], rpy: [0, 180, 0]}
    right: {frame: object_axes, xyz: [0.019, -0.203, 0.004], per_thickness: [0, 0, 0.5], rpy: [0, 180, 0]}
- name: square_lift
  duration: 0.4
  when: 'uneven:0.001'
  arms:
    left: {frame: object_axes, xyz: [0.019, 0.203, 0.06], rpy: [0, 180, 0], stiffness: stiff}
    right: {frame: object_axes, xyz: [0.019, -0.203, 0.06], rpy: [0, 180, 0], stiffness: stiff}
# ---- 1. squeeze near the far edge and lift: the book hangs from the tips ------------------------
- name: approach
  duration: 1.2
  reobserve: true
  arms:
    left: {xyz: [-0.015, 0.137, 0.06], anchor: [1, 0, 0], rpy: [0, 180, 0], stiffness: stiff, hand_deg: [0, 0, 0, -85, -30, -85, -30]}
    right: {xyz: [-0.015, -0.203, 0.06], anchor: [1, 0, 0], rpy: [0, 180, 0], stiffness: stiff, hand_deg: [0, 0, 0, -85, -30, -85, -30]}
- name: lower
  duration: 0.6
  arms:
    left: {xyz: [-0.015, 0.137, -0.006], per_thickness: [0, 0, 0.4], anchor: [1, 0, 0], rpy: [0, 180, 0]}
    right: {xyz: [-0.015, -0.203, -0.006], per_thickness: [0, 0, 0.4], anchor: [1, 0, 0], rpy: [0, 180, 0]}
- name: squeeze
  duration: 1.0
  arms:
    left: {xyz: [-0.015, 0.017, -0.006], per_thickness: [0, 0, 0.4], anchor: [1, 0, 0], rpy: [0, 180, 0], stiffness: free_y, wrench: [0, 0, 0, 0, -14, 0]}
    right: {xyz: [-0.015, -0.083, -0.006], per_thickness: [0, 0, 0.4], anchor: [1, 0, 0], rpy: [0, 180, 0], stiffness: free_y, wrench: [0, 0, 0, 0, 14, 0]}
- name: lift_weigh
  duration: 0.6
  arms:
    left: {frame: start, xyz: [0, 0, 0.03], stiffness: free_y, wrench: [0, 0, 0, 0, -14, 0]}
    right: {frame: start, xyz: [0, 0, 0.03], stiffness: free_y, wrench: [0, 0, 0, 0, 14, 0]}
- name: weigh
  duration: 0.4
  measure: true
  arms:
    left: {hold: true}
    right: {hold: true}
- name: lift
  duration: 2.6
  arms:
    left: {frame: start, xyz: [0, 0, 0.24], stiffness: free_y, wrench: [0, 0, 0, 0, -5, 0], wrench_per_load: [0, 0, 0, 0, -1.4, 0]}
    right: {frame: start, xyz: [0, 0, 0.24], stiffness: free_y, wrench: [0, 0, 0, 0, 5, 0], wrench_per_load: [0, 0, 0, 0, 1.4, 0]}
- name: hang
  duration: 1.0
  measure: true
  arms:
    left: {hold: true}
    right: {hold: true}
- name: tip_up
  duration: 1.5
  arms:
    left: {frame: start, xyz: [0, 0, 0], rpy: [0, -25, 0], stiffness: free_y, wrench: [0, 0, 0, 0, -5, 0], wrench_per_load: [0, 0, 0, 0, -0.9, 0]}
    right: {frame: start, xyz: [0, 0, 0], rpy: [0, -25, 0], stiffness: free_y, wrench: [0, 0, 0, 0, 5, 0], wrench_per_load: [0, 0, 0, 0, 0.9, 0]}
  guard: {signal: tilt, above: 78.0}
# ---- 1c. books under 2.5 cm: the left hand grips the head-top corner while the book hangs --------
- name: air_yaw
  duration: 1.0
  when: thinner:0.025
  arms:
    left: {frame: start_object, xyz: [-0.0303, -0.0109, 0], rpy: [0, 0, 50], stiffness: free_y, wrench: [0, 0, 0, 0, -12, 0], wrench_per_load: [0, 0, 0, 0, -1, 0]}
    right: {frame: start, xyz: [0, 0, 0], stiffness: free_y, wrench: [0, 0, 0, 0, 12, 0], wrench_per_load: [0, 0, 0, 0, 1, 0]}
- name: air_fingers_down
  duration: 0.8
  when: thinner:0.025
  arms:
    left: {frame: start_object, xyz: [0, 0, 0], stiffness: free_y, wrench: [0, 0, 0, 0, -12, 0], wrench_per_load: [0, 0, 0, 0, -1, 0], hand_deg: [15, 0, 0, -20, 0, -20, 0]}
    right: {hold: true}
- name: air_grip
  duration: 2.0
  when: thinner:0.025
  arms:
    left: {frame: start_object, xyz: [0, 0, 0], stiffness: free_y, wrench: [0, 0, 0, 0, -12, 0], wrench_per_load: [0, 0, 0, 0, -1, 0], hand_deg: [15, 0, 0, 10, 10, 10, 10]}
    right: {hold: true}
- name: air_resync
  duration: 0.1
  when: thinner:0.025
  arms:
    left: {hold: true}
    right: {hold: true}
  guard: {arm: left, axis: 2, above: -1000}
# ---- 2. set it down on its robot-facing edge, stand it up (camera tilt guard) -------------------
- name: set_down_thin
  duration: 3.0
  when: thinner:0.025
  arms:
    left: {frame: start, xyz: [0, 0, -0.27], stiffness: free_y, wrench: [0, 0, 0, 0, -14, 0]}
    right: {frame: start, xyz: [0, 0, -0.27], stiffness: free_y, wrench: [0, 0, 0, 0, 14, 0]}
  guard: {arm: right, axis: 2, above: -0.4}
- name: set_down_resync_l
  duration: 0.1
  when: thinner:0.025
  arms:
    left: {hold: true}
    right: {hold: true}
  guard: {arm: left, axis: 2, above: -1000}
- name: air_tighten
  # standing on the table: the left hand's fingers close to 25 deg for the hand-off
  duration: 1.0
  when: thinner:0.025
  arms:
    left: {frame: start_object, xyz: [0, 0, 0], stiffness: free_y, wrench: [0, 0, 0, 0, -14, 0], hand_deg: [15, 0, 0, 25, 10, 25, 10]}
    right: {hold: true}
- name: set_down_near
  duration: 2.0
  when: thicker:0.025
  arms:
    left: {frame: start_object, xyz: [0, 0, -0.28], per_depth: [0, 0, 1.0], stiffness: free_y, wrench: [0, 0, 0, 0, -14, 0]}
    right: {frame: start_object, xyz: [0, 0, -0.28], per_depth: [0, 0, 1.0], stiffness: free_y, wrench: [0, 0, 0, 0, 14, 0]}
  guard: {arm: left, axis: 2, above: -0.4}
- name: set_down
  duration: 4.0
  when: thicker:0.025
  arms:
    left: {frame: start, xyz: [0, 0, -0.08], stiffness: free_y, wrench: [0, 0, 0, 0, -14, 0]}
    right: {frame: start, xyz: [0, 0, -0.08], stiffness: free_y, wrench: [0, 0, 0, 0, 14, 0]}
  guard: {arm: left, axis: 2, above: -0.4}
- name: settle
  duration: 0.5
  arms:
    left: {hold: true}
    right: {hold: true}
- name: raise
  duration: 2.0
  when: thicker:0.025
  arms:
    left: {frame: start_object, xyz: [-0.05, 0, 0], stiffness: [60, 60, 60, 600, 0, 0], wrench: [0, 0, 0, 0, -14, 0], wrench_per_load: [0, 0, 0, 0, 0, 0.4]}
    right: {frame: start_object, xyz: [-0.05, 0, 0], stiffness: [60, 60, 60, 600, 0, 0], wrench: [0, 0, 0, 0, 14, 0], wrench_per_load: [0, 0, 0, 0, 0, 0.4]}
  guard: {signal: tilt, above: 72}
- name: raise_resync_l
  duration: 0.1
  when: thicker:0.025
  arms:
    left: {hold: true}
    right: {hold: true}
  guard: {arm: left, axis: 2, above: -1000}
- name: raise_resync_r
  duration: 0.1
  when: thicker:0.025
  arms:
    left: {hold: true}
    right: {hold: true}
  guard: {arm: right, axis: 2, above: -1000}
- name: stand_up
  duration: 2.5
  when: thicker:0.025
  arms:
    left: {frame: start_object, xyz: [-0.10, 0, -0.01], stiffness: [60, 60, 60, 600, 0, 1500], wrench: [0, 0, 0, 0, -14, 0]}
    right: {frame: start_object, xyz: [-0.10, 0, -0.01], stiffness: [60, 60, 60, 600, 0, 1500], wrench: [0, 0, 0, 0, 14, 0]}
  guard: {signal: tilt, above: 92.0}
- name: settle_2
  duration: 0.5
  when: thicker:0.025
  arms:
    left: {hold: true}
    right: {hold: true}
# ---- 3. hand-off: the left hand turns about its squeezing fingertip and grips the head-top corner --
- name: soften
  duration: 0.5
  when: thicker:0.025
  arms:
    left: {frame: start_object, xyz: [0, 0, 0], stiffness: free_y, wrench: [0, 0, 0, 0, -5, 0]}
    right: {frame: start_object, xyz: [0, 0, 0], stiffness: free_y, wrench: [0, 0, 0, 0, 5, 0]}
- name: resync_r0
  duration: 0.1
  when: thicker:0.025
  arms:
    left: {hold: true}
    right: {hold: true}
  guard: {arm: right, axis: 2, above: -1000}
- name: right_wall
  duration: 0.3
  when: thicker:0.025
  arms:
    right: {frame: start_object, xyz: [0, 0.002, 0], stiffness: stiff}
- name: left_yaw
  duration: 1.0
  when: thicker:0.025
  arms:
    left: {frame: start_object, xyz: [-0.0224, -0.0049, 0], rpy: [0, 0, 35], stiffness: free_y, wrench: [0, 0, 0, 0, -5, 0]}
    right: {hold: true}
- name: fingers_down
  duration: 0.8
  when: thicker:0.025
  arms:
    left: {frame: start_object, xyz: [0, 0, 0], stiffness: free_y, wrench: [0, 0, 0, 0, -5, 0], hand_deg: [0, 0, 0, -20, 0, -20, 0]}
    right: {hold: true}
- name: left_grip
  duration: 1.0
  when: thicker:0.025
  arms:
    left: {frame: start_object, xyz: [0, 0, 0], stiffness: free_y, wrench: [0, 0, 0, 0, -5, 0], hand_deg: [0, 0, 0, 25, 10, 25, 10]}
    right: {hold: true}
- name: resync_lg
  duration: 0.1
  when: thicker:0.025
  arms:
    left: {hold: true}
    right: {hold: true}
  guard: {arm: left, axis: 2, above: -1000}
- name: restand
  duration: 1.5
  when: thicker:0.025
  arms:
    left: {frame: start_object, xyz: [0.06, 0, 0], stiffness: [60, 60, 60, 600, 1500, 1500]}
    right: {frame: start_object, xyz: [0.06, 0, 0], stiffness: [60, 60, 60, 600, 1500, 1500]}
  guard: {signal: tilt, below: 91.0}
- name: resync_l
  duration: 0.1
  arms:
    left: {hold: true}
    right: {hold: true}
  guard: {arm: left, axis: 2, above: -1000}
- name: resync_r
  duration: 0.1
  arms:
    left: {hold: true}
    right: {hold: true}
  guard: {arm: right, axis: 2, above: -1000}
- name: springs
  duration: 0.3
  arms:
    left: {frame: start_object, xyz: [0, 0, 0], stiffness: stiff}
    right: {frame: start_object, xyz: [0, 0.001, 0], stiffness: stiff}
- name: right_out
  duration: 0.8
  arms:
    left: {hold: true}
    right: {frame: start_object, xyz: [0, -0.05, 0.0]}
- name: right_up
  duration: 0.8
  arms:
    right: {frame: start, xyz: [0, 0, 0.2], hand_deg: [0, -30, 30, -30, 30, -30, 30]}
- name: over_top
  duration: 1.0
  arms:
    right: {frame: object, xyz: [-0.056, 0.035, 0.115], anchor: [0, -1, 0], per_thickness: [0.5, 0, 0], per_depth: [0, 0, 0.5]}
  reobserve: true
- name: pre_down
  duration: 0.3
  arms:
    right: {hold: true}
- name: down
  duration: 1.5
  arms:
    right: {frame: start_object, xyz: [0, 0, -0.226], stiffness: [60, 60, 60, 1500, 1500, 400]}
  guard: {arm: right, axis: 2, above: 3.0}
- name: close
  duration: 1.0
  arms:
    right: {frame: start_object, xyz: [0, 0, 0], stiffness: stiff, hand_deg: [0, 30, 30, 30, 30, 30, 30]}
- name: left_release
  duration: 0.6
  arms:
    left: {frame: start_object, xyz: [0, 0, 0], hand_deg: [0, 0, 0, -85, -30, -85, -30]}
- name: left_out
  duration: 0.5
  arms:
    left: {frame: start_object, xyz: [0, 0.04, 0.05]}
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
