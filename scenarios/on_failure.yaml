# What planner.on_failure does with a method that fails (docs/extending.md, "A method that fails"):
# a Python planner that returns an array of the wrong shape on every tick (wrong_shape) or on every
# tenth (flaky), under each policy, beside `none` (the task's own reference, what task_reference
# flies) and coni_oa, on one sparse slow cell of each task, paired. Run from the repository's root
# (the Python planners are tests/python/planners_for_tests.py):
#   build/conisim campaign scenarios/on_failure.yaml --out results/on_failure -j 2
campaign:
  name: on_failure
  base: leader_following_sparse.yaml
  seed: 2025
  trials: 10
  set: [planner.python.module=planners_for_tests, planner.python.path=tests/python]
  matrix:
    - axis: planner
      paired: true
      levels:
        coni_oa: [planner.type=coni_oa]
        none: [planner.type=none]
        wrong_shape_end_trial: [planner.type=python, planner.python.callable=wrong_shape, planner.on_failure=end_trial]
        wrong_shape_task_reference: [planner.type=python, planner.python.callable=wrong_shape,
                                     planner.on_failure=task_reference]
        flaky_end_trial: [planner.type=python, planner.python.callable=flaky, planner.on_failure=end_trial]
        flaky_task_reference: [planner.type=python, planner.python.callable=flaky, planner.on_failure=task_reference]
        flaky_last_plan: [planner.type=python, planner.python.callable=flaky, planner.on_failure=last_plan]
    - axis: task
      levels:
        leader_following: [task.type=leader_following]
        orbit: [task.type=orbit]
    - axis: obstacles
      key: world.random_forest.pillars
      values: [100]
    - axis: speed
      levels:
        slow: [ugv.v_max_mps=0.5, ugv.omega_max_radps=0.5]
