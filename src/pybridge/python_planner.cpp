#include "conisim/pybridge/python_planner.hpp"

#include <pybind11/embed.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cmath>
#include <sstream>

#include "conisim/core/foreign_code.hpp"
#include "conisim/planning/python_params.hpp"
#include "conisim/planning/reference.hpp"
#include "conisim/pybridge/observation_dict.hpp"

namespace py = pybind11;

namespace conisim {
namespace {

bool g_embedded = false;

void ensure_interpreter() {
  if (Py_IsInitialized()) return;
  if (!g_embedded) throw InputError("planner.type python: no Python interpreter is running");
  // The executable's own interpreter, for the rest of the process (never finalised: numpy and
  // friends do not survive re-initialisation). The main thread keeps the GIL.
  py::initialize_interpreter();
}

// A (rows, cols) float64 C-contiguous copy of `x`, or an error naming what is wrong.
bool as_matrix(const py::handle& x, py::ssize_t rows, py::ssize_t cols, const char* name,
               py::array_t<double, py::array::c_style | py::array::forcecast>* out, std::string* why) {
  if (x.is_none()) {
    *why = std::string(name) + ": missing (return a dict, or an object, with p and v)";
    return false;
  }
  try {
    *out = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(x);
  } catch (const py::error_already_set& e) {
    *why = std::string(name) + ": not an array of numbers";
    return false;
  }
  if (!*out) {
    *why = std::string(name) + ": not an array of numbers";
    return false;
  }
  if (out->ndim() != 2 || out->shape(0) != rows || out->shape(1) != cols) {
    std::ostringstream s;
    s << name << ": shape (";
    for (py::ssize_t i = 0; i < out->ndim(); ++i) s << (i ? ", " : "") << out->shape(i);
    s << (out->ndim() == 1 ? "," : "") << "), expected (" << rows << ", " << cols << ")";
    *why = s.str();
    return false;
  }
  const double* d = out->data();
  for (py::ssize_t i = 0; i < rows * cols; ++i)
    if (!std::isfinite(d[i])) {
      *why = std::string(name) + ": a non-finite value at row " + std::to_string(i / cols);
      return false;
    }
  return true;
}

py::object field(const py::handle& ref, const char* name) {
  if (py::isinstance<py::dict>(ref)) {
    const py::dict d = py::reinterpret_borrow<py::dict>(ref);
    return d.contains(name) ? py::object(d[name]) : py::none();
  }
  return py::hasattr(ref, name) ? py::object(ref.attr(name)) : py::none();
}

class PythonPlanner final : public LocalPlanner {
 public:
  explicit PythonPlanner(const PlannerConfig& c)
      : params_(c.params<PythonPlannerParams>("python")), grid_(c.params<ReferenceParams>("reference")) {
    ensure_interpreter();
    py::gil_scoped_acquire gil;
    try {
      py::module_ sys = py::module_::import("sys");
      py::list path = sys.attr("path");
      std::vector<std::string> dirs;
      std::string rest = params_.path;
      for (std::size_t at; !rest.empty();) {
        at = rest.find(':');
        dirs.push_back(rest.substr(0, at));
        rest = at == std::string::npos ? "" : rest.substr(at + 1);
      }
      for (auto d = dirs.rbegin(); d != dirs.rend(); ++d)
        if (!d->empty()) path.insert(0, py::str(*d));
      if (!path.contains(py::str(""))) path.append(py::str(""));  // the working directory, as `python -c`
      module_ = py::module_::import(params_.module.c_str());
      // planner.python.params as Python values: an integer, a float, a bool or the string as written.
      py::dict d;
      for (const auto& [k, text] : params_.params.entries) {
        py::object v = py::str(text);
        if (text == "true" || text == "True")
          v = py::bool_(true);
        else if (text == "false" || text == "False")
          v = py::bool_(false);
        else
          try {
            v = py::module_::import("builtins").attr("int")(text);
          } catch (const py::error_already_set&) {
            try {
              v = py::module_::import("builtins").attr("float")(text);
            } catch (const py::error_already_set&) {
            }
          }
        d[py::str(k)] = v;
      }
      params_dict_ = d;
      callable_ = module_.attr(params_.callable.c_str());
      if (!PyCallable_Check(callable_.ptr()))
        throw InputError("planner.python.callable: " + params_.module + "." + params_.callable + " is not callable");
    } catch (const py::error_already_set& e) {
      throw InputError("planner.python: cannot load " + params_.module + "." + params_.callable + ": " + e.what());
    }
  }
  ~PythonPlanner() override {
    py::gil_scoped_acquire gil;
    callable_ = py::object();
    module_ = py::object();
    params_dict_ = py::object();
  }
  const char* name() const override { return "python"; }

  PlanSummary plan(const PlannerInput& in, ReferenceTrajectory* out) override {
    const Observation& o = *in.observation;
    const auto H = static_cast<py::ssize_t>(grid_.horizon);
    py::gil_scoped_acquire gil;
    const ForeignCodeScope running(what_.c_str());
    try {
      py::dict obs = observation_dict(o, py::none());  // the points: the stack's buffer, for the call's duration
      obs["goal_N"] = numpy_vector(in.goal_N);
      obs["goal_v_N"] = numpy_vector(in.goal_v_N);
      py::array_t<double> task_p({H, py::ssize_t{3}}), task_v({H, py::ssize_t{3}});
      for (py::ssize_t i = 0; i < H; ++i) {
        const bool on = static_cast<std::size_t>(i) < in.task_N.size();
        const Eigen::Vector3d p = on ? in.task_N[static_cast<std::size_t>(i)].p_NB_N : in.goal_N;
        const Eigen::Vector3d v = on ? in.task_N[static_cast<std::size_t>(i)].v_NB_N : in.goal_v_N;
        for (int k = 0; k < 3; ++k) task_p.mutable_at(i, k) = p[k], task_v.mutable_at(i, k) = v[k];
      }
      obs["task_p_N"] = task_p;
      obs["task_v_N"] = task_v;
      obs["dt_s"] = grid_.dt_s;
      obs["horizon"] = grid_.horizon;
      obs["gravity_mps2"] = in.gravity_mps2;
      obs["budget_s"] = in.budget_s;
      obs["params"] = params_dict_.attr("copy")();  // the planner may change its copy
      const py::object ref = callable_(obs);
      std::string why;
      py::array_t<double, py::array::c_style | py::array::forcecast> p, v, q, u;
      const py::object pq = field(ref, "q"), pu = field(ref, "u");
      bool good = as_matrix(field(ref, "p"), H, 3, "p", &p, &why) && as_matrix(field(ref, "v"), H, 3, "v", &v, &why);
      const bool full = good && !pq.is_none() && !pu.is_none();
      if (good && (!pq.is_none() || !pu.is_none()))
        good = !full ? (why = "give both q and u, or neither", false)
                     : as_matrix(pq, H, 4, "q", &q, &why) && as_matrix(pu, H, 4, "u", &u, &why);
      if (!good) return fail(in, out, "the reference: " + why);
      out->dt_s = grid_.dt_s;
      out->points.resize(static_cast<std::size_t>(H));
      Eigen::Vector3d v_prev = o.x_hat.v_NB_N;
      Eigen::Quaterniond q_prev = o.x_hat.q_NB;
      for (py::ssize_t i = 0; i < H; ++i) {
        const Eigen::Vector3d pi(p.at(i, 0), p.at(i, 1), p.at(i, 2)), vi(v.at(i, 0), v.at(i, 1), v.at(i, 2));
        ReferencePoint& rp = out->points[static_cast<std::size_t>(i)];
        if (full) {
          rp.t_s = static_cast<double>(i + 1) * grid_.dt_s;
          rp.p_NB_N = pi, rp.v_NB_N = vi;
          rp.q_NB = Eigen::Quaterniond(q.at(i, 0), q.at(i, 1), q.at(i, 2), q.at(i, 3));
          if (std::abs(rp.q_NB.norm() - 1.0) > 1e-3)
            return fail(in, out, "the reference: q row " + std::to_string(i) + " is not a unit quaternion");
          rp.q_NB.normalize();
          rp.u = Eigen::Vector4d(u.at(i, 0), u.at(i, 1), u.at(i, 2), u.at(i, 3));
        } else {
          rp = flat_reference_point(grid_.theta_low_deg, static_cast<double>(i + 1) * grid_.dt_s, pi, vi,
                                    (vi - v_prev) / grid_.dt_s, o.n_hat, q_prev);
        }
        v_prev = vi, q_prev = rp.q_NB;
      }
      return {PlanStatus::ok, ""};
    } catch (const py::error_already_set& e) {
      return fail(in, out, std::string(params_.module + "." + params_.callable + " raised: ") + e.what());
    }
  }

 private:
  // The task's own reference: what the UAV follows while the planner fails.
  PlanSummary fail(const PlannerInput& in, ReferenceTrajectory* out, std::string why) {
    out->dt_s = in.task_dt_s;
    out->points.assign(in.task_N.begin(), in.task_N.end());
    return {PlanStatus::failed, std::move(why)};
  }
  PythonPlannerParams params_;
  ReferenceParams grid_;
  std::string what_ = "python planner " + params_.module + "." + params_.callable;  // for the fatal-signal report
  py::object module_, callable_;
  py::object params_dict_;  // planner.python.params as a dict, converted once
};

std::unique_ptr<LocalPlanner> make_python_planner(const PlannerConfig& c) { return std::make_unique<PythonPlanner>(c); }

}  // namespace

void install_python_planner(bool embedded) {
  g_embedded = embedded;
  set_python_planner_factory(&make_python_planner);
}

}  // namespace conisim
