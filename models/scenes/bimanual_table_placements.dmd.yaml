# Bimanual station for the placement skills (robotplay): the shipped bimanual_table scene
# (table, two KUKA LWR 4+ arms with Schunk SDH-2 hands, pedestals) plus two pieces of fixed
# furniture on the table, welded: a wall board (objects/wall.sdf) at the far right and an open
# bin (objects/bin.sdf) at the near right, both on the right arm's side and clear of the book
# area (0.58, 0). See models/scenes/README.md. No book here: the station adds it.
directives:
- add_model:
    name: table
    file: package://robotplay_models/objects/table.sdf
- add_weld:
    parent: world
    child: table::table_top
    X_PC:
      translation: [0.65, 0.0, 0.75]

- add_model:
    name: left_pedestal
    file: package://robotplay_models/objects/pedestal.sdf
- add_weld:
    parent: world
    child: left_pedestal::pedestal
    X_PC:
      translation: [0.10, 0.36, 0.75]
- add_model:
    name: left_arm
    file: package://robotplay_models/lwr4plus/lwr4plus.sdf
- add_weld:
    parent: world
    child: left_arm::lwr_link_0
    X_PC:
      translation: [0.10, 0.36, 0.75]
- add_model:
    name: left_hand
    file: package://robotplay_models/sdh2/sdh2.sdf
- add_weld:
    parent: left_arm::lwr_flange
    child: left_hand::sdh_mount

- add_model:
    name: right_pedestal
    file: package://robotplay_models/objects/pedestal.sdf
- add_weld:
    parent: world
    child: right_pedestal::pedestal
    X_PC:
      translation: [0.10, -0.36, 0.75]
- add_model:
    name: right_arm
    file: package://robotplay_models/lwr4plus/lwr4plus.sdf
- add_weld:
    parent: world
    child: right_arm::lwr_link_0
    X_PC:
      translation: [0.10, -0.36, 0.75]
- add_model:
    name: right_hand
    file: package://robotplay_models/sdh2/sdh2.sdf
- add_weld:
    parent: right_arm::lwr_flange
    child: right_hand::sdh_mount

# ---- placement furniture (right arm's side) ----------------------------------------------------
# Wall: front face at world x = 0.86 facing the robot (-x; the wall frame's +x turned by yaw
# 180 deg), spanning y -0.62..-0.22 (a 6 cm slot at y -0.45..-0.39), 0.25 m high, on the table top.
- add_model:
    name: wall
    file: package://robotplay_models/objects/wall.sdf
- add_weld:
    parent: world
    child: wall::wall_board
    X_PC:
      translation: [0.86, -0.42, 0.75]
      rotation: !Rpy { deg: [0.0, 0.0, 180.0] }
# Bin: centre of its floor's underside at (0.50, -0.47) on the table top; spans x 0.35..0.65,
# y -0.66..-0.28, rim at z = 0.89.
- add_model:
    name: bin
    file: package://robotplay_models/objects/bin.sdf
- add_weld:
    parent: world
    child: bin::bin
    X_PC:
      translation: [0.50, -0.47, 0.75]
