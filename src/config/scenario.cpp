#include "conisim/config/scenario.hpp"

#include <cmath>
#include <string>

namespace conisim {
namespace {

/// Runs f; a ValidationError from it gets `prefix.` in front of its key.
template <class F> void within(const std::string& prefix, F&& f) {
  try {
    f();
  } catch (const ValidationError& e) {
    throw ValidationError(prefix + "." + e.key, e.what());
  }
}

void check_divides(double physics_hz, double rate_hz, const std::string& key) {
  const double ratio = physics_hz / rate_hz;
  if (rate_hz > physics_hz || std::abs(ratio - std::round(ratio)) > 1e-9 * ratio)
    throw ValidationError(key, "rate " + format_number(rate_hz) + " Hz must divide sim.physics_rate_hz (" +
                                   format_number(physics_hz) + " Hz) into a whole number of ticks");
}

}  // namespace

void Scenario::validate() const {
  const double hz = sim.physics_rate_hz;
  // What a trial holds in memory grows with these products (docs/robustness.md, "Inputs are bounded").
  if (sim.duration_s * sim.record_rate_hz > kMaxRecordSamples)
    throw ValidationError("sim.record_rate_hz",
                          "duration_s x record_rate_hz = " + format_number(sim.duration_s * sim.record_rate_hz) +
                              " samples, more than the " + format_number(kMaxRecordSamples) + " a run records");
  if (sim.duration_s * sim.control_rate_hz > kMaxControlTicks)
    throw ValidationError("sim.control_rate_hz",
                          "duration_s x control_rate_hz = " + format_number(sim.duration_s * sim.control_rate_hz) +
                              " control ticks, more than " + format_number(kMaxControlTicks));
  check_divides(hz, sim.control_rate_hz, "sim.control_rate_hz");
  check_divides(hz, sim.ugv_control_rate_hz, "sim.ugv_control_rate_hz");
  check_divides(hz, sim.record_rate_hz, "sim.record_rate_hz");
  check_divides(hz, uav.rate_loop.rate_hz, "uav.rate_loop.rate_hz");
  check_divides(hz, ugv.imu.rate_hz, "ugv.imu.rate_hz");
  check_divides(hz, ugv.odometry.rate_hz, "ugv.odometry.rate_hz");
  within("uav", [&] { uav.validate(sim.gravity_mps2); });
  within("world", [&] { world.validate(); });
  within("lidar", [&] { lidar.validate(); });
  within("planner", [&] { planner.validate(); });
  within("faults", [&] { faults.validate(); });
  if (lidar.enabled) check_divides(hz, lidar.frame_rate_hz, "lidar.frame_rate_hz");
  if (uav_controller.type == ControllerType::open_loop)
    within("uav_controller.open_loop", [&] { uav_controller.open_loop.validate(4); });
  if (uav_controller.type == ControllerType::plugin)
    within("uav_controller.plugin", [&] { uav_controller.plugin.require_set(); });
  within("uav_controller.plugin", [&] { uav_controller.plugin.validate(); });
  if (uav_controller.type == ControllerType::mpc) {
    within("uav_controller.mpc", [&] { uav_controller.mpc.validate(); });
    // The planner's trajectory is the NMPC's reference, point for point.
    if (!planner.entry().traits.task_passthrough && std::abs(planner.output().dt_s - uav_controller.mpc.dt_s) > 1e-12)
      throw ValidationError(planner.output_dt_key(), "must equal uav_controller.mpc.dt_s (" +
                                                         format_number(uav_controller.mpc.dt_s) +
                                                         " s): the planner's points are the NMPC's reference");
  }
  if (ugv_driver.type == UgvDriverType::open_loop)
    within("ugv_driver.open_loop", [&] { ugv_driver.open_loop.validate(2); });
}

}  // namespace conisim
