# Rotate the book by +90 deg about the world z axis (counter-clockwise seen from above).
#
# Mechanism: a two-finger twirl. Each hand keeps one straight fingertip down (the inner finger:
# left finger 3, right finger 1; the knuckle at 90 deg turns its flexion plane radial, so the
# finger is stiff along the arc and springy across it; the other fingers are bent back). The
# two tips come down outside the book on the object frame's +y and -y axes (the centres of the
# two edges that face left and right, whichever edges they are), then their targets move
# radially inwards to 0.055 m from the centre: the book is squeezed between the tips by soft
# Cartesian springs (400 N/m), which absorb its unknown size (the edges may be 0.075 to 0.13 m
# from the centre). Both targets then travel on arcs about the book centre, +96.5 deg
# (the extra 6.5 deg make up the lag that the table friction leaves in the springs), the
# hand yaws turning with them. The tips stick where they touch the edges, so the book turns
# about its centre with them; the squeeze is symmetric, so its centre stays put (mm). Then the
# tips back off radially, lift and the arms park.
# Height: the tip centres go 4 mm + half the camera's thickness above the table (14 mm
# for a 2 cm book, 29 mm for 5 cm; the spheres rest on the table below 1.6 cm). At a fixed
# 14 mm a thin book's top corner met the 12 mm sphere near its equator, the squeeze
# lifted the edge and the tips rode onto the cover: 7 of 12 rotations of 1.3-1.8 cm books
# turned 90 deg, 10 of 12 now; books around 1.3 cm still may not turn.
#
# Only the camera is used: the object frame (centre, yaw mod 90); `reobserve` on the first
# phase re-reads it, so that repeating the phases (rotate_180/270: `repeat`) starts each 90 deg
# unit from where the book is then. Targets: inner tip at radius R on the polar angle phi
# (left) / phi + 180 (right) of the object frame, hand yaw phi - 90; TCP = tip - R(yaw) (-0.019,
# -+0.033) (the inner finger's offset from the TCP, hand pointing down).
name: rotate_90
kind: preparatory
description: turn the book by +90 deg about z (fingertip twirl)
repeat: 1
phases:
- name: approach
  # above the +y / -y axis of the object frame, outside any book
  duration: 1.0
  reobserve: true
  arms:
    left: {xyz: [0.019, 0.203, 0.06], rpy: [0, 180, 0], stiffness: stiff, hand_deg: [90, -85, -30, -85, -30, 0, 0]}
    right: {xyz: [0.019, -0.203, 0.06], rpy: [0, 180, 0], stiffness: stiff, hand_deg: [90, 0, 0, -85, -30, -85, -30]}
- name: lower
  # tip centres 4 mm + half the thickness above the table (the 12 mm spheres rest on the table
  # for books under 1.6 cm), 14 mm for a 2 cm book
  duration: 0.4
  arms:
    left: {xyz: [0.019, 0.203, 0.004], per_thickness: [0, 0, 0.5], rpy: [0, 180, 0]}
    right: {xyz: [0.019, -0.203, 0.004], per_thickness: [0, 0, 0.5], rpy: [0, 180, 0]}
- name: squeeze
  # soft springs pull the tips onto the two edges
  duration: 1.0
  arms:
    left: {xyz: [0.019, 0.088, 0.004], per_thickness: [0, 0, 0.5], rpy: [0, 180, 0], stiffness: soft_xy}
    right: {xyz: [0.019, -0.088, 0.004], per_thickness: [0, 0, 0.5], rpy: [0, 180, 0], stiffness: soft_xy}
- name: twirl
  # arcs of +96.5 deg about the book centre
  duration: 3.0
  arms:
    left: {xyz: [-0.0896, 0.0089, 0.004], per_thickness: [0, 0, 0.5], rpy: [0, 180, 96.5]}
    right: {xyz: [0.0853, 0.0288, 0.004], per_thickness: [0, 0, 0.5], rpy: [0, 180, 96.5]}
- name: settle
  # let the book catch up with the springs
  duration: 0.6
  arms:
    left: {hold: true}
    right: {hold: true}
- name: release
  duration: 0.6
  arms:
    left: {xyz: [-0.2038, -0.0041, 0.004], per_thickness: [0, 0, 0.5], rpy: [0, 180, 96.5]}
    right: {xyz: [0.1995, 0.0419, 0.004], per_thickness: [0, 0, 0.5], rpy: [0, 180, 96.5]}
- name: lift
  duration: 0.4
  arms:
    left: {xyz: [-0.2038, -0.0041, 0.06], rpy: [0, 180, 96.5], stiffness: stiff}
    right: {xyz: [0.1995, 0.0419, 0.06], rpy: [0, 180, 96.5], stiffness: stiff}
- name: park
  duration: 0.6
  arms:
    left: {xyz: [0.05, 0.25, 0.16], hand: open}
    right: {xyz: [0.05, -0.25, 0.16], hand: open}
