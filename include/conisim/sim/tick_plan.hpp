#pragma once
// The scheduler's integer-tick plan: physics ticks per event of each rate.
#include <cstdint>

#include "conisim/config/scenario.hpp"

namespace conisim {

/// Tick divisors of the scheduler (physics ticks per event).
struct TickPlan {
  std::int64_t control = 1, ugv_control = 1, rate_loop = 1, imu = 1, odometry = 1, record = 1;
  std::int64_t latency = 0;  // physics ticks between a control tick and its command's use
  std::int64_t total = 0;    // physics ticks in the run
  double h = 1e-3;           // physics step (s)
  static TickPlan from(const SimOptions& sim, const QuadrotorParams& uav, const UgvParams& ugv);
};

}  // namespace conisim
