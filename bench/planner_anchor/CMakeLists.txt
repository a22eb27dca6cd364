# The planner against Fast Downward on the tasks it searched (docs/planner.md): coco_plan_task
# runs this planner's parser, grounder and search on exported PDDL tasks and checks plans on
# them; run.sh drives coco_bench --export-tasks, coco_plan_task, Fast Downward and the
# unified-planning validator (.venv, scripts/setup.sh).
coco_executable(NAME coco_plan_task SOURCES coco_plan_task.cpp
  DEPS coco_planner coco_core CLI11::CLI11)
