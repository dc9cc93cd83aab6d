// The `conisim` Python module's native part, `conisim._conisim` (pybind11): scenarios, one trial
// stepped or run from Python over the same C++ loop as `conisim run` (sim::TrialRun), and
// campaigns. The Python package (python/conisim) adds read_campaign, the environment and the
// planner bridge's Python side. docs/python.md.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <sstream>

#include "conisim/campaign/campaign.hpp"
#include "conisim/config/loader.hpp"
#include "conisim/io/h5.hpp"
#include "conisim/io/output_file.hpp"
#include "conisim/mpc/ipopt_process.hpp"
#include "conisim/pybridge/observation_dict.hpp"
#include "conisim/pybridge/python_planner.hpp"
#include "conisim/sim/run.hpp"

namespace py = pybind11;

namespace conisim {
namespace {

struct PyScenario {
  LoadedScenario loaded;
  std::string source;
};

std::string yaml_value(const py::handle& v) {
  // Python values as YAML scalars or flow lists: bools lower-case, lists and tuples as [a, b].
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    std::string s = "[";
    bool first = true;
    for (const py::handle& x : v) s += (first ? "" : ", ") + yaml_value(x), first = false;
    return s + "]";
  }
  if (py::isinstance<py::float_>(v)) return py::str(py::repr(v)).cast<std::string>();
  if (py::isinstance<py::str>(v)) {  // double-quoted, so '' and 'null' stay strings
    std::string q = "\"";
    for (const char c : v.cast<std::string>()) q += c == '"' || c == '\\' ? std::string("\\") + c : std::string(1, c);
    return q + "\"";
  }
  return py::str(v).cast<std::string>();
}

PyScenario load(const std::string& path, const py::dict& overrides) {
  LoadOptions o;
  for (const auto& [k, v] : overrides) o.overrides.push_back(py::str(k).cast<std::string>() + "=" + yaml_value(v));
  PyScenario s;
  s.source = path.empty() ? "(embedded scenarios/default.yaml)" : path;
  if (path.empty()) {
    s.loaded = load_default_scenario(o);
  } else if (std::filesystem::path(path).extension() == ".h5") {
    // A run file: its stored configuration, as `conisim run RUN.h5` re-runs it.
    std::unique_ptr<io::H5Reader> h5;
    try {
      h5 = std::make_unique<io::H5Reader>(path);
    } catch (const std::exception& e) {
      throw InputError(e.what());
    }
    if (!h5->exists("/config/resolved_yaml")) throw InputError(path + ": no /config/resolved_yaml (not a run file)");
    s.loaded = load_scenario_text(h5->text("/config/resolved_yaml"), path, o);
  } else {
    s.loaded = load_scenario(path, o);
  }
  return s;
}

py::array_t<double> quat(const Eigen::Quaterniond& q) {  // w, x, y, z (as the HDF5 files)
  py::array_t<double> a(4);
  a.mutable_at(0) = q.w(), a.mutable_at(1) = q.x(), a.mutable_at(2) = q.y(), a.mutable_at(3) = q.z();
  return a;
}

py::dict metrics_dict(const TrialMetrics& m) {
  py::dict d;
  for (const auto& [name, value] : metric_values(m)) d[py::str(name)] = value;
  return d;
}

class PySimulation {
 public:
  explicit PySimulation(const PyScenario& s) : run_(s.loaded.scenario, s.loaded.resolved_yaml) {}
  bool step(std::int64_t ticks) {
    if (ticks < 0) throw py::value_error("step: ticks must be >= 0");
    bool running = !run_.ended();
    py::gil_scoped_release release;  // other threads' trials run meanwhile; a Python planner takes it back
    for (std::int64_t k = 0; k < ticks && running; ++k) running = run_.step();
    return running;
  }
  void run() {
    py::gil_scoped_release release;  // a Python planner takes the GIL back for its calls
    run_.run();
  }
  /// The UAV stack's view. `points_N` is a read-only view of the stack's buffer (no copy): valid
  /// until the next step; copy it (np.array(p)) to keep it.
  py::dict observation(py::object self) const { return observation_dict(run_.sim().stack().observation(), self); }
  /// World-frame truth: what the stack never sees (kept apart from observation()).
  py::dict truth() const {
    const Plant& p = run_.sim().plant();
    const RelativeState rel = p.true_relative();
    py::dict d;
    d["t_s"] = run_.sim().time();
    d["p_WB_W"] = numpy_vector(p.uav().p_WB_W);
    d["v_WB_W"] = numpy_vector(p.uav().v_WB_W);
    d["q_WB"] = quat(p.uav().q_WB);
    d["omega_B"] = numpy_vector(p.uav().omega_B);
    const UgvState& g = p.ugv();
    d["ugv_xy_yaw"] = numpy_vector(Eigen::Vector3d(g.x_m, g.y_m, g.yaw_rad));
    d["ugv_v_omega"] = numpy_vector(Eigen::Vector2d(g.v_mps, g.omega_radps));
    d["p_NB_N"] = numpy_vector(rel.p_NB_N);
    d["v_NB_N"] = numpy_vector(rel.v_NB_N);
    d["q_NB"] = quat(rel.q_NB);
    d["clearance_m"] = p.clearance().distance_m;
    return d;
  }
  /// The latest planner tick's status and message (PlanStatus labels).
  py::tuple planner_status() const {
    const PlanSummary& p = run_.sim().stack().plan_summary();
    return py::make_tuple(std::string(to_string(p.status)), p.message);
  }
  /// The reference the controller received at the latest tick: p (H, 3) in N.
  py::array_t<double> reference_p_N() const {
    const ReferenceTrajectory& r = run_.sim().stack().reference();
    py::array_t<double> a({static_cast<py::ssize_t>(r.points.size()), py::ssize_t{3}});
    for (std::size_t i = 0; i < r.points.size(); ++i)
      for (int k = 0; k < 3; ++k) a.mutable_at(static_cast<py::ssize_t>(i), k) = r.points[i].p_NB_N[k];
    return a;
  }
  std::string outcome() const { return to_string(run_.sim().outcome()); }
  std::string outcome_message() const { return run_.sim().outcome_message(); }
  bool ended() const { return run_.ended(); }
  double time() const { return run_.sim().time(); }
  std::int64_t tick() const { return run_.sim().tick(); }
  std::int64_t ticks_per_control() const { return run_.sim().plan().control; }
  double physics_dt_s() const { return run_.sim().plan().h; }
  py::dict metrics() const { return metrics_dict(run_.sim().metrics()); }
  py::dict summary() const {
    const RunSummary s = run_.summary();
    py::dict d;
    d["outcome"] = std::string(to_string(s.outcome));
    d["message"] = s.message;
    d["outcome_time_s"] = s.outcome_time_s;
    d["sim_time_s"] = s.sim_time_s;
    d["wall_time_s"] = s.wall_time_s;
    d["real_time_factor"] = s.real_time_factor;
    d["min_clearance_m"] = s.min_clearance_m;
    d["lidar_frames"] = s.lidar_frames;
    d["samples"] = s.samples;
    d["seed"] = s.seed;
    return d;
  }
  void write(const std::string& path) const {
    io::check_output_file(path, {});
    run_.write(path);
  }

 private:
  TrialRun run_;
};

}  // namespace
}  // namespace conisim

PYBIND11_MODULE(_conisim, m) {
  using namespace conisim;
  install_python_planner(false);  // planner.type python calls into this interpreter
  m.doc() = "conisim's native module: scenarios, trials and campaigns over the C++ loop (docs/python.md)";
  // Located configuration errors carry the CLI's message (file:line:column: key: what).
  static py::exception<ConfigError> config_error(m, "ConfigError", PyExc_ValueError);
  static py::exception<InputError> input_error(m, "InputError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ConfigError& e) {
      config_error(e.what());
    } catch (const InputError& e) {
      input_error(e.what());
    }
  });

  py::class_<PyScenario>(m, "Scenario", "A loaded scenario: its resolved YAML and the files it came from")
      .def_property_readonly("name", [](const PyScenario& s) { return s.loaded.scenario.name; })
      .def_property_readonly("resolved_yaml", [](const PyScenario& s) { return s.loaded.resolved_yaml; })
      .def_property_readonly("sources", [](const PyScenario& s) { return s.loaded.sources; })
      .def_property_readonly("seed", [](const PyScenario& s) { return s.loaded.scenario.sim.seed; })
      .def("__repr__", [](const PyScenario& s) {
        return "<conisim.Scenario '" + s.loaded.scenario.name + "' from " + s.source + ">";
      });
  // The outcome classes, from their one declaration (sim/trial_metrics.hpp): env.py reads them.
  py::dict classes;
  for (const auto& item : kTrialOutcomeLabels) classes[item.label] = to_string(outcome_class(item.value));
  m.attr("OUTCOME_CLASSES") = classes;
  m.def("load_scenario", &load, py::arg("path") = std::string(), py::arg("overrides") = py::dict(),
        "Load a scenario YAML (or a run's .h5, or '' for the embedded default) with overrides {'key.path': value}");

  py::class_<PySimulation>(m, "Simulation", "One trial over the C++ loop of `conisim run`")
      .def(py::init<const PyScenario&>(), py::arg("scenario"))
      .def("step", &PySimulation::step, py::arg("ticks") = 1,
           "Advance `ticks` physics ticks (events, recording, physics); False once the trial has ended")
      .def("run", &PySimulation::run, "Run to the end (the GIL is released)")
      .def(
          "observation", [](py::object self) { return self.cast<const PySimulation&>().observation(self); },
          "What the UAV stack sees: points_N (n, 3) float32 view valid until the next step, the estimate, N")
      .def("truth", &PySimulation::truth, "World-frame truth, which the stack never sees")
      .def("write", &PySimulation::write, py::arg("path"), "Write the run's HDF5 file (docs/output.md) once ended")
      .def_property_readonly("planner_status", &PySimulation::planner_status,
                             "(status, message) of the latest planner tick")
      .def_property_readonly("reference_p_N", &PySimulation::reference_p_N,
                             "positions (H, 3) of the reference the controller received at the latest tick (N)")
      .def_property_readonly("outcome", &PySimulation::outcome)
      .def_property_readonly("outcome_message", &PySimulation::outcome_message)
      .def_property_readonly("ended", &PySimulation::ended)
      .def_property_readonly("time", &PySimulation::time)
      .def_property_readonly("tick", &PySimulation::tick)
      .def_property_readonly("ticks_per_control", &PySimulation::ticks_per_control,
                             "physics ticks per control tick (the NMPC and planner run at control ticks)")
      .def_property_readonly("physics_dt_s", &PySimulation::physics_dt_s)
      .def_property_readonly("metrics", &PySimulation::metrics)
      .def_property_readonly("summary", &PySimulation::summary);

  m.def("fast_clock_calls", &ipopt_process::fast_clock_calls,
        "Calls of Ipopt's timer answered by conisim's fast clock so far (docs/mpc.md, fast_ipopt_clock)");
  m.def(
      "run_campaign",
      [](const std::string& path, const std::string& out, int jobs, const std::string& shard) {
        const CampaignSpec spec = load_campaign(path);
        CampaignRunOptions o;
        o.out_dir = out;
        o.jobs = jobs;
        if (!shard.empty()) {
          const auto slash = shard.find('/');
          if (slash == std::string::npos) throw InputError("shard: give K/N");
          o.shard = std::stoi(shard.substr(0, slash)), o.shards = std::stoi(shard.substr(slash + 1));
        }
        std::ostringstream log;
        CampaignRunSummary s;
        {
          py::gil_scoped_release release;
          s = run_campaign(spec, o, log);
        }
        py::dict d;
        d["selected"] = s.selected, d["finished"] = s.finished, d["wall_time_s"] = s.wall_time_s;
        d["h5"] = s.h5.string(), d["pool"] = std::string(to_string(s.pool)), d["log"] = log.str();
        return d;
      },
      py::arg("path"), py::arg("out"), py::arg("jobs") = 2, py::arg("shard") = std::string(),
      "Run (or resume) a campaign file into `out` with `jobs` worker processes; returns its summary");
}
