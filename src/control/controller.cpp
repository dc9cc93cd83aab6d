#include "conisim/control/controller.hpp"

namespace conisim {

ControlStatus OpenLoopController::compute(const Observation& obs, const ReferenceTrajectory&, double, ControlInput* u) {
  double row[4];
  schedule_.eval(obs.t_s, row, 4);
  u->thrust_mps2 = row[0];
  u->omega_B = Eigen::Vector3d(row[1], row[2], row[3]);
  return ControlStatus::ok;
}

}  // namespace conisim
