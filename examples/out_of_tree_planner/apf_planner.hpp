#pragma once
// An artificial-potential-field planner (Khatib, "Real-time obstacle avoidance for manipulators
// and mobile robots", IJRR 1986) on the LiDAR points in N, as a conisim planner plugin. It is not
// a copy of a built-in: CoNi-OA modulates a velocity field with a matrix (Eqs. 5-12); this adds a
// repulsive velocity to an attractive one, the textbook reactive method.
//
// Each tick: from the estimated position, integrate h steps of
//   v = v_task + k_att (p_task - p) + k_rep sum_o (1/d_o - 1/d0) / d_o^2 * (p - x_o) / d_o   (d_o < d0)
// with d_o = |p - x_o| - robot_radius (horizontally, as the Mid-360 sees pillars only below
// ~+7 deg), the speed clipped to max_speed, and hand the points to the NMPC with Eq. 15's
// attitude (conisim::flat_reference_point). The obstacles are held still over the horizon.
#include <conisim/planning/plugin_api.hpp>

#include <algorithm>
#include <cmath>

namespace apf {

struct ApfParams {
  double k_att = 1.5;            // attraction to the task's trajectory (1/s)
  double k_rep = 0.4;            // repulsion gain (m^3/s)
  double influence_m = 1.2;      // d0: points farther than this do not push (m)
  double robot_radius_m = 0.2;   // the UAV's collision sphere (m)
  double min_distance_m = 0.05;  // distances are floored here, so one point cannot push without bound (m)
  double max_speed_mps = 2.0;    // speed clip of the planned velocity (m/s)
  int max_points = 4000;         // the nearest this many points enter the sum (a frame has ~4,000)

  template <class A> void visit(A& a) {
    a("k_att", k_att, "1/s", conisim::Check::non_negative());
    a("k_rep", k_rep, "m^3/s", conisim::Check::non_negative());
    a("influence_m", influence_m, "m", conisim::Check::positive());
    a("robot_radius_m", robot_radius_m, "m", conisim::Check::non_negative());
    a("min_distance_m", min_distance_m, "m", conisim::Check::positive());
    a("max_speed_mps", max_speed_mps, "m/s", conisim::Check::positive());
    a("max_points", max_points, "", conisim::Check::at_least(1));
  }
  void validate() const {
    if (!(min_distance_m < influence_m)) throw conisim::ValidationError("min_distance_m", "must be below influence_m");
  }
};

class ApfPlanner final : public conisim::LocalPlanner {
 public:
  ApfPlanner(const ApfParams& p, const conisim::ReferenceParams& grid) : p_(p), grid_(grid) {}
  const char* name() const override { return "apf"; }

  conisim::PlanSummary plan(const conisim::PlannerInput& in, conisim::ReferenceTrajectory* out) override {
    const conisim::Observation& o = *in.observation;
    if (!o.x_hat.p_NB_N.allFinite() || !in.goal_N.allFinite())
      return {conisim::PlanStatus::invalid_input, "non-finite state or goal"};
    const int h = grid_.horizon;
    const double dt = grid_.dt_s;
    near_.clear();
    const double reach = p_.influence_m + p_.robot_radius_m + p_.max_speed_mps * h * dt;
    for (const Eigen::Vector3f& x : o.points_N) {
      const Eigen::Vector2d d(x.x() - o.x_hat.p_NB_N.x(), x.y() - o.x_hat.p_NB_N.y());
      if (d.squaredNorm() < reach * reach) near_.emplace_back(x.x(), x.y());
    }
    if (static_cast<int>(near_.size()) > p_.max_points) {
      const Eigen::Vector2d c = o.x_hat.p_NB_N.head<2>();
      std::nth_element(near_.begin(), near_.begin() + p_.max_points, near_.end(),
                       [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
                         return (a - c).squaredNorm() < (b - c).squaredNorm();
                       });
      near_.resize(static_cast<std::size_t>(p_.max_points));
    }
    out->dt_s = dt;
    out->points.resize(static_cast<std::size_t>(h));
    Eigen::Vector3d p = o.x_hat.p_NB_N, v_prev = o.x_hat.v_NB_N;
    Eigen::Quaterniond q_prev = o.x_hat.q_NB;
    bool pushed = false;
    for (int i = 0; i < h; ++i) {
      // The task's point at this step (an empty task trajectory: the goal holds still).
      const bool on = static_cast<std::size_t>(i) < in.task_N.size();
      const Eigen::Vector3d p_task = on ? in.task_N[static_cast<std::size_t>(i)].p_NB_N : in.goal_N;
      const Eigen::Vector3d v_task = on ? in.task_N[static_cast<std::size_t>(i)].v_NB_N : in.goal_v_N;
      Eigen::Vector3d v = v_task + p_.k_att * (p_task - p);
      for (const Eigen::Vector2d& x : near_) {
        const Eigen::Vector2d off = p.head<2>() - x;
        const double r = off.norm();
        const double d = std::max(r - p_.robot_radius_m, p_.min_distance_m);
        if (d >= p_.influence_m || r <= 0.0) continue;
        const double push = p_.k_rep * (1.0 / d - 1.0 / p_.influence_m) / (d * d);
        v.head<2>() += push * off / r;
        pushed = true;
      }
      if (v.norm() > p_.max_speed_mps) v *= p_.max_speed_mps / v.norm();
      p += v * dt;
      conisim::ReferencePoint& rp = out->points[static_cast<std::size_t>(i)];
      rp = conisim::flat_reference_point(grid_.theta_low_deg, (i + 1) * dt, p, v, (v - v_prev) / dt, o.n_hat, q_prev);
      v_prev = v, q_prev = rp.q_NB;
    }
    return {pushed ? conisim::PlanStatus::ok : conisim::PlanStatus::unmodulated, ""};
  }

 private:
  ApfParams p_;
  conisim::ReferenceParams grid_;
  std::vector<Eigen::Vector2d> near_;  // workspace: the points that may push this plan
};

}  // namespace apf
