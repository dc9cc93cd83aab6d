#pragma once
// The UAV stack's Observation as Python sees it, for both the module's Simulation.observation()
// and the Python planner's argument (docs/python.md): numpy arrays in N, the LiDAR points as a
// read-only view of the stack's buffer (no copy), kept alive by `base` and valid until the buffer
// next changes.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <algorithm>

#include "conisim/msgs/observation.hpp"

namespace conisim {

inline pybind11::array_t<double> numpy_vector(const Eigen::Ref<const Eigen::VectorXd>& v) {
  pybind11::array_t<double> a(v.size());
  std::copy(v.data(), v.data() + v.size(), a.mutable_data());
  return a;
}

/// t_s, points_N (n, 3) float32 read-only view, points_time_s, frame_seq, p_NB_N, v_NB_N, q_NB
/// (w, x, y, z), n_hat (= [a_IMU_N; Omega_N; beta_N]), odometry_valid.
inline pybind11::dict observation_dict(const Observation& o, pybind11::handle base) {
  namespace py = pybind11;
  py::dict d;
  d["t_s"] = o.t_s;
  py::array_t<float> pts({static_cast<py::ssize_t>(o.points_N.size()), py::ssize_t{3}},
                         {static_cast<py::ssize_t>(sizeof(Eigen::Vector3f)), py::ssize_t{sizeof(float)}},
                         o.points_N.empty() ? nullptr : o.points_N.front().data(), base);
  py::detail::array_proxy(pts.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  d["points_N"] = pts;
  d["points_time_s"] = o.points_time_s;
  d["frame_seq"] = o.frame_seq;
  d["p_NB_N"] = numpy_vector(o.x_hat.p_NB_N);
  d["v_NB_N"] = numpy_vector(o.x_hat.v_NB_N);
  d["q_NB"] = numpy_vector(Eigen::Vector4d(o.x_hat.q_NB.w(), o.x_hat.q_NB.x(), o.x_hat.q_NB.y(), o.x_hat.q_NB.z()));
  d["n_hat"] = numpy_vector(o.n_hat);
  d["odometry_valid"] = o.odom.valid;
  return d;
}

}  // namespace conisim
