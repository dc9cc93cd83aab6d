#pragma once
// The UGV's own autonomy, truth side: a uniformly drawn free and reachable goal, an A* path on
// the occupancy grid inflated by the UGV's radius, and pure-pursuit tracking within its speed and
// turn limits (the drive model adds the acceleration limits and lags). The UAV stack never sees
// any of this: only the UGV's motion, through its IMU and the relative-state estimate.
#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "conisim/core/fields.hpp"
#include "conisim/control/command_schedule.hpp"
#include "conisim/dynamics/ugv.hpp"
#include "conisim/math/rng.hpp"
#include "conisim/world/world.hpp"

namespace conisim {

/// How the UGV's driver chooses its speed along the path. The paper: "the UGV moved unpredictably
/// with random goal assignments" (Sec. V-A); its real UGV runs Ego-Planner and an MPC (Sec. V-B),
/// which slow in curves. constant (the default): v_max, slowing only over the last metre and
/// where the turn-rate limit binds (pure pursuit's curvature at full speed); curvature: in
/// addition v <= sqrt(lateral_accel_max / kappa) for the path's curvature kappa, with braking at
/// a_max before each curve, as a speed-profiled trajectory tracker would.
enum class UgvSpeedProfile { constant, curvature };
inline constexpr EnumLabel<UgvSpeedProfile> kUgvSpeedProfileLabels[] = {{UgvSpeedProfile::constant, "constant"},
                                                                        {UgvSpeedProfile::curvature, "curvature"}};
inline std::span<const EnumLabel<UgvSpeedProfile>> enum_labels(UgvSpeedProfile) { return kUgvSpeedProfileLabels; }

struct RandomGoalParams {
  Eigen::Vector4d area_xy_m{-12.0, 12.0, -9.0, 9.0};  // goals drawn in [x_min, x_max] x [y_min, y_max] (m)
  double min_goal_distance_m = 8.0;                   // goal at least this far from the start (m)
  double grid_resolution_m = 0.1;                     // occupancy grid cell (m)
  double inflation_margin_m = 0.15;                   // added to the UGV's half diagonal when inflating (m)
  double grid_margin_m = 2.0;                         // the grid extends this far beyond area and start (m)
  double lookahead_m = 0.8;                           // pure-pursuit lookahead (m)
  double goal_tolerance_m = 0.3;                      // the goal is reached within this distance (m)
  double turn_in_place_deg = 60.0;                    // heading error above which the UGV turns on the spot (deg)
  int max_goal_draws = 1000;                          // draws before the map is declared to have no goal
  UgvSpeedProfile speed_profile = UgvSpeedProfile::constant;  // see UgvSpeedProfile
  double lateral_accel_max_mps2 = 1.0;  // curvature profile: lateral acceleration limit, = a_max by default (m/s^2)
  double curvature_window_m = 0.5;      // curvature profile: kappa from path points this far either side (m)

  template <class A> void visit(A& a) {
    a("area_xy_m", area_xy_m, "m", Check::any());
    a("min_goal_distance_m", min_goal_distance_m, "m", Check::non_negative());
    a("grid_resolution_m", grid_resolution_m, "m", Check{0.01, 1.0, false, false});
    a("inflation_margin_m", inflation_margin_m, "m", Check::non_negative());
    a("grid_margin_m", grid_margin_m, "m", Check::non_negative());
    a("lookahead_m", lookahead_m, "m", Check::positive());
    a("goal_tolerance_m", goal_tolerance_m, "m", Check::positive());
    a("turn_in_place_deg", turn_in_place_deg, "deg", Check{0.0, 180.0, true, false});
    a("max_goal_draws", max_goal_draws, "", Check::at_least(1));
    a("speed_profile", speed_profile, "", Check::any());
    a("lateral_accel_max_mps2", lateral_accel_max_mps2, "m/s^2", Check::positive());
    a("curvature_window_m", curvature_window_m, "m", Check::positive());
  }
};

/// Obstacles the UGV must avoid, rasterised at the UGV's height and inflated: an x-y grid.
class OccupancyGrid2D {
 public:
  /// Cells whose centre is within `inflation_m` of any primitive reaching below `height_m`.
  OccupancyGrid2D(const World& world, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, double resolution_m,
                  double height_m, double inflation_m);
  int nx() const { return nx_; }
  int ny() const { return ny_; }
  bool inside(int ix, int iy) const { return ix >= 0 && iy >= 0 && ix < nx_ && iy < ny_; }
  bool occupied(int ix, int iy) const { return !inside(ix, iy) || occ_[index(ix, iy)] != 0; }
  Eigen::Vector2i cell(const Eigen::Vector2d& p) const;
  Eigen::Vector2d centre(int ix, int iy) const;
  /// 8-connected A* (octile heuristic, no corner cutting) from cell to cell; empty when unreachable.
  std::vector<Eigen::Vector2d> astar(const Eigen::Vector2d& from, const Eigen::Vector2d& to) const;
  /// Whether every cell the straight segment a-b passes is free (sampled at half a cell).
  bool segment_free(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const;
  /// The grid path pulled taut (each point joined to the farthest later point in free line of
  /// sight), then resampled every `spacing_m`: no stair steps for the tracker to weave over.
  std::vector<Eigen::Vector2d> smooth(const std::vector<Eigen::Vector2d>& path, double spacing_m) const;

 private:
  std::size_t index(int ix, int iy) const { return static_cast<std::size_t>(iy) * nx_ + ix; }
  Eigen::Vector2d lo_;
  double res_;
  int nx_ = 0, ny_ = 0;
  std::vector<std::uint8_t> occ_;
};

enum class UgvDriverStatus { driving, reached, no_goal };

/// Draws a goal and plans once at construction; command() tracks the path every driver tick.
class RandomGoalDriver {
 public:
  RandomGoalDriver(const RandomGoalParams& params, const UgvParams& ugv, const World& world, const UgvState& start,
                   Rng rng);
  UgvCommand command(const UgvState& s);
  UgvDriverStatus status() const { return status_; }
  const std::string& message() const { return message_; }
  const Eigen::Vector2d& goal_W() const { return goal_; }
  const std::vector<Eigen::Vector2d>& path_W() const { return path_; }
  /// The speed limit at each path point (m/s): v_max everywhere with the constant profile.
  const std::vector<double>& speed_limit_mps() const { return speed_limit_; }
  double path_length_m() const;

 private:
  RandomGoalParams params_;
  UgvParams ugv_;
  Eigen::Vector2d goal_ = Eigen::Vector2d::Zero();
  std::vector<Eigen::Vector2d> path_;
  std::vector<double> speed_limit_;  // per path point (m/s)
  std::size_t progress_ = 0;         // index of the path point nearest the UGV so far
  UgvDriverStatus status_ = UgvDriverStatus::no_goal;
  std::string message_;
};

/// What drives the UGV: open_loop replays a command table; random_goal draws a free, reachable
/// goal, plans an A* path and tracks it (RandomGoalDriver above); the trial succeeds when it arrives.
enum class UgvDriverType { open_loop, random_goal };
inline constexpr EnumLabel<UgvDriverType> kUgvDriverTypeLabels[] = {{UgvDriverType::open_loop, "open_loop"},
                                                                    {UgvDriverType::random_goal, "random_goal"}};
inline std::span<const EnumLabel<UgvDriverType>> enum_labels(UgvDriverType) { return kUgvDriverTypeLabels; }

struct UgvDriverConfig {
  UgvDriverType type = UgvDriverType::open_loop;
  CommandSchedule open_loop{Interpolation::hold,
                            {{0.0, 0.0, 0.0}}};  // rows [t (s), v (m/s), omega (rad/s)]; default at rest
  RandomGoalParams random_goal;

  template <class A> void visit(A& a) {
    a("type", type, "", Check::any());
    a("open_loop", open_loop);
    a("random_goal", random_goal);
  }
};

}  // namespace conisim
