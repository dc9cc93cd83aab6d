#include "conisim/dynamics/noninertial_model.hpp"

#include <gtest/gtest.h>

#include <unsupported/Eigen/AutoDiff>

#include "conisim/dynamics/quadrotor.hpp"
#include "conisim/math/rng.hpp"

namespace conisim {
namespace {

struct Sample {
  StateVec<double> x;
  InputVec<double> u;
  NonInertialVec<double> n;
};

// Random states, inputs and non-inertial quantities covering aggressive flight; fixed seed.
std::vector<Sample> samples(int count) {
  Rng rng(2024, "noninertial_model_test");
  std::vector<Sample> out;
  for (int i = 0; i < count; ++i) {
    Sample s;
    s.x.segment<3>(0) = rng.normal3(2.0);
    s.x.segment<3>(3) = rng.normal3(3.0);
    Eigen::Vector4d q(rng.normal(), rng.normal(), rng.normal(), rng.normal());
    s.x.segment<4>(6) = q.normalized();
    s.u << rng.uniform(2.0, 20.0), rng.normal3(2.0);
    s.n << rng.normal3(1.0) + Eigen::Vector3d(0, 0, 9.81), rng.normal3(1.0), rng.normal3(1.0);
    out.push_back(s);
  }
  return out;
}

TEST(NonInertialModel, DegeneratesToWorldFrameQuadrotor) {
  // With N = [(0,0,g); 0; 0], f_N equals the world-frame rigid-body model's (p, v, q) derivative.
  QuadrotorParams params;
  params.rotor_drag_per_mass.setZero();  // Eq. (1) has no drag term
  const QuadrotorModel model(params, 9.81);
  for (const Sample& s : samples(50)) {
    QuadrotorState w;
    w.p_WB_W = s.x.segment<3>(0);
    w.v_WB_W = s.x.segment<3>(3);
    w.q_WB = from_wxyz(s.x.segment<4>(6));
    w.omega_B = s.u.tail<3>();
    // Equal rotor speeds give the collective thrust with zero torque.
    w.rotor_speed.setConstant(std::sqrt(s.u[0] * params.mass_kg / 4.0 / params.rotor_thrust_coeff));
    const auto world = model.derivative(w.pack(), w.rotor_speed);
    const StateVec<double> fn = f_noninertial<double>(s.x, s.u, inertial_noninertial(9.81));
    EXPECT_LT((fn.segment<3>(0) - world.segment<3>(0)).norm(), 1e-12);
    EXPECT_LT((fn.segment<3>(3) - world.segment<3>(3)).norm(), 1e-12);
    EXPECT_LT((fn.segment<4>(6) - world.segment<4>(6)).norm(), 1e-12);
  }
}

TEST(NonInertialModel, AnalyticJacobiansMatchFiniteDifferences) {
  // Central differences with h = 1e-6: truncation ~h^2 |f'''| and rounding ~1e-16/h; tolerance 1e-6 relative.
  const double h = 1e-6;
  for (const Sample& s : samples(100)) {
    Eigen::Matrix<double, kStateDim, kStateDim> dx;
    Eigen::Matrix<double, kStateDim, kInputDim> du;
    Eigen::Matrix<double, kStateDim, kNonInertialDim> dn;
    f_noninertial_jacobians<double>(s.x, s.u, s.n, &dx, &du, &dn);
    const double scale = 1.0 + f_noninertial<double>(s.x, s.u, s.n).norm();
    for (int j = 0; j < kStateDim; ++j) {
      StateVec<double> xp = s.x, xm = s.x;
      xp[j] += h;
      xm[j] -= h;
      const StateVec<double> fd = (f_noninertial<double>(xp, s.u, s.n) - f_noninertial<double>(xm, s.u, s.n)) / (2 * h);
      EXPECT_LT((fd - dx.col(j)).norm(), 1e-6 * scale) << "d/dx column " << j;
    }
    for (int j = 0; j < kInputDim; ++j) {
      InputVec<double> up = s.u, um = s.u;
      up[j] += h;
      um[j] -= h;
      const StateVec<double> fd = (f_noninertial<double>(s.x, up, s.n) - f_noninertial<double>(s.x, um, s.n)) / (2 * h);
      EXPECT_LT((fd - du.col(j)).norm(), 1e-6 * scale) << "d/du column " << j;
    }
    for (int j = 0; j < kNonInertialDim; ++j) {
      NonInertialVec<double> np = s.n, nm = s.n;
      np[j] += h;
      nm[j] -= h;
      const StateVec<double> fd = (f_noninertial<double>(s.x, s.u, np) - f_noninertial<double>(s.x, s.u, nm)) / (2 * h);
      EXPECT_LT((fd - dn.col(j)).norm(), 1e-6 * scale) << "d/dN column " << j;
    }
  }
}

TEST(NonInertialModel, AnalyticJacobiansMatchAutomaticDifferentiation) {
  // The templated model evaluated on forward-mode dual numbers gives exact derivatives.
  using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, kStateDim + kInputDim, 1>>;
  for (const Sample& s : samples(30)) {
    StateVec<AD> x;
    InputVec<AD> u;
    for (int i = 0; i < kStateDim; ++i) x[i] = AD(s.x[i], kStateDim + kInputDim, i);
    for (int i = 0; i < kInputDim; ++i) u[i] = AD(s.u[i], kStateDim + kInputDim, kStateDim + i);
    const NonInertialVec<AD> n = s.n.cast<AD>();
    const StateVec<AD> f = f_noninertial<AD>(x, u, n);
    Eigen::Matrix<double, kStateDim, kStateDim> dx;
    Eigen::Matrix<double, kStateDim, kInputDim> du;
    f_noninertial_jacobians<double>(s.x, s.u, s.n, &dx, &du, nullptr);
    for (int r = 0; r < kStateDim; ++r) {
      EXPECT_LT((f[r].derivatives().head<kStateDim>().transpose() - dx.row(r)).norm(), 1e-12) << "row " << r;
      EXPECT_LT((f[r].derivatives().tail<kInputDim>().transpose() - du.row(r)).norm(), 1e-12) << "row " << r;
    }
  }
}

TEST(NonInertialModel, HoverInRestingFrameIsEquilibrium) {
  StateVec<double> x = StateVec<double>::Zero();
  x[StateIdx::q] = 1.0;
  x.segment<3>(0) = Eigen::Vector3d(1.0, 0.0, 0.5);
  const InputVec<double> u(9.81, 0.0, 0.0, 0.0);
  EXPECT_LT(f_noninertial<double>(x, u, inertial_noninertial(9.81)).norm(), 1e-15);
}

TEST(NonInertialModel, RotatingFrameGivesCentrifugalAndCoriolisTerms) {
  // Hovering thrust with the frame spinning at w about z: a body at rest in W appears, in N, to
  // move on a circle; at p = (r, 0, 0) with v = (0, -w r, 0) (rest in W) the net v' is -w^2 r x_hat.
  const double w = 0.5, r = 2.0;
  StateVec<double> x = StateVec<double>::Zero();
  x.segment<3>(0) = Eigen::Vector3d(r, 0.0, 0.0);
  x.segment<3>(3) = Eigen::Vector3d(0.0, -w * r, 0.0);
  x[StateIdx::q] = 1.0;
  NonInertialVec<double> n = inertial_noninertial(9.81);
  n[NonInertialIdx::omega + 2] = w;
  const StateVec<double> f = f_noninertial<double>(x, InputVec<double>(9.81, 0, 0, 0), n);
  // -2 w x v = -2 w z x (0,-wr,0) = -2 w^2 r x_hat ; -w x (w x p) = +w^2 r x_hat  => -w^2 r x_hat
  EXPECT_NEAR(f[3], -w * w * r, 1e-12);
  EXPECT_NEAR(f[4], 0.0, 1e-12);
  EXPECT_NEAR(f[5], 0.0, 1e-12);
}

}  // namespace
}  // namespace conisim
