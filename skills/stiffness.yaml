# Named Cartesian stiffness profiles for the skill YAMLs (`stiffness: stiff` in a phase's arm
# target stands for the vector here): [rot x, y, z (N·m/rad), trans x, y, z (N/m)], world
# axes, as the LWR's Cartesian impedance mode takes them. A vector may still be written out.
stiff: [60, 60, 60, 1500, 1500, 1500]      # position control: every axis stiff
free_x: [60, 60, 60, 0, 1500, 1500]        # compliant along world x (e.g. a push along x)
free_y: [60, 60, 60, 1500, 0, 1500]        # compliant along world y (slide, squeeze across)
free_z: [60, 60, 60, 1500, 1500, 0]        # compliant along world z (press down by a wrench)
soft_xy: [60, 60, 60, 400, 400, 1500]      # soft springs in the table plane (a twirl's squeeze)
