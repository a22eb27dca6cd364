# Labelled household classes for measuring the co-location toggler (Appendix B): is the class
# typically spread through a house (so seeing one says little about where another is)?
# Labels are ours (common sense, written for this test), balanced 25 / 25.
spread: [light_switch, doorknob, door_handle, power_outlet, smoke_detector, light_bulb, lamp,
  trash_can, wastebasket, tissue_box, clock, picture_frame, cushion, candle, houseplant, rug,
  curtain, towel, battery, remote_control, phone_charger, book, mug, mirror, coat_hanger]
not_spread: [toaster, refrigerator, microwave, dishwasher, bathtub, toilet, shower_gel,
  toothbrush, toothpaste, frying_pan, cutting_board, kettle, blender, washing_machine, dryer,
  lawn_mower, car_tire, screwdriver_set, treadmill, piano, bed, pillow, crib, stove, spatula]
