# Rotate the book by +180 deg about the world z axis (counter-clockwise seen from above):
# rotate_90's fingertip twirl (see its header for the mechanism), its phases 2 times over
# (`repeat`; each 90 deg unit re-reads the camera's object frame first).
extends: rotate_90
name: rotate_180
description: turn the book by +180 deg about z (fingertip twirl, 2 x 90)
repeat: 2
