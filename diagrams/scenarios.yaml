# Named station scenarios. Load with diagrams.scenario.load_scenario(file, name).
default: {}

no_object:
  add_object: false

soft_wrists:
  arm_gains:
    stiffness: [30.0, 30.0, 30.0, 600.0, 600.0, 600.0]
