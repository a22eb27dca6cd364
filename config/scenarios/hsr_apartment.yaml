# The real-world scene of the paper's Sec. IV-B as a simulated scenario: a mock apartment
# with a living room (coffee table, bench) and a kitchen (table), a 1 m doorway between them.
# The apple on the kitchen table is hidden behind a cracker box and a cereal box when seen
# from the doorway side (the robot's first natural view, e.g. base (6.0, 2.0, 0) facing the
# table); a banana beside the boxes is visible from there; from the far side of the table
# (e.g. base (8.4, 2.0, pi)) the apple is visible. Sizes: YCB cracker box 0.06 x 0.16 x 0.21 m,
# cereal box 0.07 x 0.19 x 0.30 m. Frame: map, metres; z of an object is its centre.
name: hsr_apartment
seed: 0
robot_start: [1.0, 1.0, 0.0]
object_classes: [apple, banana, screwdriver, cracker_box, cereal_box]
task: {target: apple, goal_surface: coffee_table}
rooms:
  - {name: living_room, type: living_room, min: [0, 0], max: [5, 4]}
  - {name: kitchen, type: kitchen, min: [5, 0], max: [9, 4]}
surfaces:
  - {name: coffee_table, type: coffee_table, room: living_room, center: [2.5, 2.0], size: [1.0, 0.6, 0.45]}
  - {name: bench, type: bench, room: living_room, center: [1.5, 3.7], size: [1.2, 0.4, 0.45]}
  - {name: table, type: table, room: kitchen, center: [7.2, 2.0], size: [1.2, 0.8, 0.75]}
walls:
  - {name: south, from: [0, 0], to: [9, 0]}
  - {name: north, from: [0, 4], to: [9, 4]}
  - {name: west, from: [0, 0], to: [0, 4]}
  - {name: east, from: [9, 0], to: [9, 4]}
  - {name: divider_south, from: [5, 0], to: [5, 1.5]}
  - {name: divider_north, from: [5, 2.5], to: [5, 4]}
objects:
  - {name: apple, class: apple, surface: table, position: [7.45, 2.0, 0.79], size: [0.08, 0.08, 0.08]}
  - {name: cracker_box, class: cracker_box, surface: table, position: [7.15, 1.925, 0.855], size: [0.06, 0.16, 0.21]}
  - {name: cereal_box, class: cereal_box, surface: table, position: [7.15, 2.1, 0.9], size: [0.07, 0.19, 0.30]}
  - {name: banana, class: banana, surface: table, position: [7.3, 2.45, 0.77], size: [0.18, 0.06, 0.04]}
  - {name: screwdriver, class: screwdriver, surface: bench, position: [1.6, 3.7, 0.465], size: [0.2, 0.04, 0.03]}
