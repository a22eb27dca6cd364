# config/paper_literal.yaml: the paper's formulas as they read, where the defaults read them
# more exactly (docs/estimator.md "Visibility, eq. 3"; docs/planner.md "A look costs what its
# view can see"). Stack it after config/coco.yaml: coco_bench --config config/coco.yaml
# --config config/paper_literal.yaml (bench/sweep/rerun.sh, step main_paper_literal).
estimator:
  room_visibility: mean         # v_r = mean of v_s over the room's surfaces (n_{s,0} = N)
detect_cost:
  view_share: false             # DetectCost = c_a / bel(x_r, x_s), whatever the view sees
