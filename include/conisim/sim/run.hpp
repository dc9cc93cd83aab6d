#pragma once
// `conisim run`: simulate one scenario for its duration and write the HDF5 time series.
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "conisim/config/scenario.hpp"
#include "conisim/sim/simulation.hpp"

namespace conisim {

struct RunSummary {
  TrialOutcome outcome = TrialOutcome::completed;
  std::string message;
  double outcome_time_s = 0.0;    // when the run ended (s, simulated)
  double sim_time_s = 0.0;        // simulated time covered (s)
  double wall_time_s = 0.0;       // (s)
  double real_time_factor = 0.0;  // sim_time / wall_time
  std::int64_t physics_ticks = 0;
  std::int64_t samples = 0;  // recorded rows
  std::int64_t controller_failures = 0;
  std::uint64_t seed = 0;
  double min_clearance_m = 0.0;       // minimum signed clearance of the UAV sphere over the run (m)
  double min_clearance_time_s = 0.0;  // when it occurred (s)
  std::int64_t lidar_frames = 0;
  std::int64_t obstacles = 0;
  std::string output;  // file written ("" when none)
  TrialMetrics metrics;
};

/// Time series sampled at sim.record_rate_hz: one row per sample, row-major, fixed width.
struct RecordedChannel {
  std::string path;  // HDF5 dataset path
  int width;
  std::string units, frame, description, columns;
  std::vector<double> data;
};

class RunRecorder {
 public:
  /// Reserves room for `samples` rows so recording never reallocates inside the loop.
  /// `horizon`: points of the reference trajectory recorded per row.
  RunRecorder(std::int64_t samples, int horizon);
  void sample(const Simulation& sim);
  /// Stores the frame the stack received if it is new and its index is a multiple of `every`.
  void sample_frame(const Simulation& sim, int every);
  const std::vector<RecordedChannel>& channels() const { return channels_; }
  std::int64_t rows() const { return rows_; }
  // Stored LiDAR frames, ragged: frame k's points are rows [frame_offsets[k], frame_offsets[k+1]).
  std::vector<double> frame_points;  // (total, 3) row-major, m, in N
  std::vector<double> frame_offsets{0.0};
  std::vector<double> frame_times;   // frame end (s)
  std::vector<double> frame_p_NB_N;  // (frames, 3): the estimate the points were placed with, m

 private:
  std::vector<RecordedChannel> channels_;
  std::int64_t rows_ = 0;
  std::int64_t last_frame_ = 0;
};

/// One run of a scenario as `conisim run` does it, a physics tick at a time: the trial's events,
/// the recording at sim.record_rate_hz and of the LiDAR frames, then the physics step. Stepping
/// it to the end is run_scenario, so a run driven from elsewhere (the Python module) records and
/// writes the same file bit for bit.
class TrialRun {
 public:
  TrialRun(const Scenario& scenario, std::string resolved_yaml);
  /// One physics tick (no-op once ended); false when the run has ended.
  bool step();
  /// Steps to the end.
  void run();
  bool ended() const { return sim_.ended(); }
  const Simulation& sim() const { return sim_; }
  const RunRecorder& recorder() const { return recorder_; }
  /// The summary so far (the final one once ended); wall time counts only the time spent stepping.
  RunSummary summary() const;
  /// Writes the HDF5 file of the run (docs/output.md); InputError before the end.
  void write(const std::filesystem::path& out_h5) const;

 private:
  void advance();
  std::chrono::steady_clock::time_point construct_start_;
  Scenario scenario_;
  std::string resolved_yaml_, start_utc_;
  Simulation sim_;
  RunRecorder recorder_;
  double wall_s_ = 0.0;
};

/// Runs the scenario to its end. With a non-empty `out_h5` writes the time series, the resolved
/// configuration and the run metadata there (atomically: temporary name, then rename), unless
/// `write_if` is given and returns false for the finished run (campaigns keep only failures).
RunSummary run_scenario(const Scenario& scenario, const std::string& resolved_yaml, const std::filesystem::path& out_h5,
                        const std::function<bool(const RunSummary&)>& write_if = nullptr);

/// Writes a finished run's HDF5 file (layout in docs/output.md).
void write_run_file(const std::filesystem::path& out_h5, const Scenario& scenario, const std::string& resolved_yaml,
                    const RunRecorder& recorder, const RunSummary& summary, const std::string& start_time_utc,
                    const World& world);

}  // namespace conisim
