// Micro-benchmarks of the dynamics kernels (Google Benchmark). User-facing figures come from
// `conisim bench ... --json`; these are for developers comparing kernel changes.
#include <benchmark/benchmark.h>

#include "conisim/dynamics/noninertial_model.hpp"
#include "conisim/dynamics/quadrotor.hpp"

namespace conisim {

static void BM_NonInertialModel(benchmark::State& state) {
  StateVec<double> x;
  x << 1.0, 0.2, 0.5, 0.1, -0.2, 0.3, 0.99, 0.05, 0.1, -0.05;
  x.segment<4>(6).normalize();
  const InputVec<double> u(10.0, 0.2, -0.1, 0.3);
  NonInertialVec<double> n;
  n << 0.3, 0.1, 9.81, 0.0, 0.0, 0.5, 0.0, 0.0, 0.1;
  for (auto _ : state) {
    benchmark::DoNotOptimize(x);
    benchmark::DoNotOptimize(f_noninertial<double>(x, u, n));
  }
}
BENCHMARK(BM_NonInertialModel);

static void BM_NonInertialJacobians(benchmark::State& state) {
  StateVec<double> x;
  x << 1.0, 0.2, 0.5, 0.1, -0.2, 0.3, 0.99, 0.05, 0.1, -0.05;
  const InputVec<double> u(10.0, 0.2, -0.1, 0.3);
  NonInertialVec<double> n;
  n << 0.3, 0.1, 9.81, 0.0, 0.0, 0.5, 0.0, 0.0, 0.1;
  Eigen::Matrix<double, kStateDim, kStateDim> dx;
  Eigen::Matrix<double, kStateDim, kInputDim> du;
  for (auto _ : state) {
    benchmark::DoNotOptimize(x);
    f_noninertial_jacobians<double>(x, u, n, &dx, &du, nullptr);
    benchmark::DoNotOptimize(dx);
    benchmark::DoNotOptimize(du);
  }
}
BENCHMARK(BM_NonInertialJacobians);

static void BM_QuadrotorRk4Step(benchmark::State& state) {
  QuadrotorModel model(QuadrotorParams{}, 9.81);
  QuadrotorState s = model.hover_state(Eigen::Vector3d(0, 0, 1), Eigen::Quaterniond::Identity());
  const Eigen::Vector4d w_cmd = Eigen::Vector4d::Constant(model.hover_rotor_speed());
  for (auto _ : state) {
    model.step(s, w_cmd, 1e-3);
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_QuadrotorRk4Step);

}  // namespace conisim
