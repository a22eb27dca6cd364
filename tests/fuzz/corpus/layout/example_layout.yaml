
name: hsr_apartment            # required
seed: 0                        # generator seed (0 = hand-written)
robot_start: [1.0, 1.0, 0.0]   # x, y, yaw
object_classes: [apple, banana, screwdriver, cracker_box, cereal_box]
task: {target: apple, goal_surface: coffee_table}
rooms:                         # axis-aligned footprints
  - {name: living_room, type: living_room, min: [0, 0], max: [5, 4]}
surfaces:                      # boxes standing on the floor; objects rest on the top face
  - {name: coffee_table, type: coffee_table, room: living_room,
     center: [2.0, 2.0], yaw: 0.0, size: [1.0, 0.6, 0.45]}   # size: x, y, height of top
walls:                         # segments; thickness and height default to 0.1 and 2.0
  - {name: w0, from: [5, 0], to: [5, 1.5], thickness: 0.1, height: 2.0}
obstacles:                     # known static occluders (e.g. on surfaces)
  - {name: plant, center: [2.3, 2.1, 0.6], size: [0.1, 0.3, 0.3], yaw: 0.0}
objects:                       # GROUND TRUTH: read only by the simulator
  - {name: apple, class: apple, surface: table, position: [6.2, 2.1, 0.79], size: [0.08, 0.08, 0.08]}
