#pragma once
// planner.type python: a LocalPlanner that calls a Python function (docs/python.md).
//
// The call: `callable(obs) -> ref`, once per planner tick. `obs` is a dict of numpy arrays, all
// in N: points_N (n, 3) float32 (a read-only view, valid during the call), p_NB_N, v_NB_N (3,),
// q_NB (4,) w-x-y-z, n_hat (9,) = [a_IMU_N; Omega_N; beta_N], odometry_valid, goal_N, goal_v_N (3,), task_p_N
// (H, 3) and task_v_N (H, 3) (the task's trajectory at the plan's times), and the scalars t_s,
// points_time_s, frame_seq, dt_s, horizon, gravity_mps2, budget_s, and params (a dict of
// planner.python.params: int, float, bool or str values, a fresh copy each call). `ref` is a dict (or an object
// with these attributes) with p (H, 3) and v (H, 3), and optionally q (H, 4) w-x-y-z and u (H, 4)
// = [T (m/s^2), Omega_B (rad/s)]; without q and u they follow from p, v and the finite-difference
// acceleration by the baselines' flatness step (flat_reference_point). H and dt are
// planner.reference's. An exception, a missing key, a wrong shape or a non-finite value makes the
// tick's status `failed` with the reason, and the reference the task's own: never a crash.
//
// The interpreter: inside the conisim Python module, the running one; inside the conisim
// executable, one embedded per process, started by the first Python planner (a campaign's
// worker starts its own after the fork).
#include <memory>

#include "conisim/planning/factory.hpp"

namespace conisim {

/// Installs the Python planner's factory (set_python_planner_factory). `embedded`: start an
/// interpreter when none runs (the executable); false: require a running one (the module).
void install_python_planner(bool embedded);

}  // namespace conisim
