# Simulator, visibility library, household generator, renderer (issue: simulator).
