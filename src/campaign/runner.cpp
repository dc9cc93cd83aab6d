#include "conisim/campaign/runner.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <set>

#include "conisim/campaign/campaign_file.hpp"
#include "conisim/campaign/worker_pool.hpp"
#include "conisim/mpc/mpc_controller.hpp"
#include "conisim/planning/plugin_api.hpp"
#include "conisim/planning/python_params.hpp"
#include "conisim/core/fields.hpp"
#include "conisim/core/input_file.hpp"
#include "conisim/config/loader.hpp"
#include "conisim/io/build_info.hpp"
#include "conisim/io/output_file.hpp"
#include "conisim/math/rng.hpp"
#include "conisim/sim/run.hpp"
#include "conisim/sim/simulation.hpp"

namespace conisim {

void parse_shard(const std::string& text, CampaignRunOptions& options) {
  // from_chars: digits only, and a number past int's range is an error, not a wrap-around.
  int k = 0, n = 0;
  const char* p = text.data();
  const char* end = p + text.size();
  const auto rk = std::from_chars(p, end, k);
  bool ok = rk.ec == std::errc() && rk.ptr != p && rk.ptr < end && *rk.ptr == '/';
  if (ok) {
    const auto rn = std::from_chars(rk.ptr + 1, end, n);
    ok = rn.ec == std::errc() && rn.ptr == end && rn.ptr != rk.ptr + 1;
  }
  if (!ok || n < 1 || k < 1 || k > n)
    throw InputError("--shard: expected K/N with 1 <= K <= N (integers), got '" + printable(text) + "'");
  options.shard = k, options.shards = n;
}

TrialRecord run_campaign_trial(const CampaignSpec& spec, const CampaignTrial& trial,
                               const std::filesystem::path& series_h5, TimeSeriesMode mode,
                               const std::string* base_yaml) {
  TrialRecord r;
  r.index = trial.index;
  r.key = trial.key;
  r.seed = trial.seed;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    LoadOptions o;
    o.overrides = trial_overrides(spec, trial);
    const LoadedScenario loaded =
        base_yaml ? load_scenario_text(*base_yaml, spec.base.string(), o) : load_scenario(spec.base, o);
    TrialMetrics m;
    if (mode == TimeSeriesMode::none || series_h5.empty()) {
      Simulation sim(loaded.scenario);
      while (sim.advance()) {
      }
      m = sim.metrics();
      r.outcome = sim.outcome();
      r.message = sim.outcome_message();
      r.outcome_time_s = sim.outcome_time();
    } else {
      // The recorded run (conisim run's loop) gives the same trajectory as the bare loop above
      // (CampaignRun.AReplayedTrialReproducesItsCampaignRecord).
      const RunSummary s = run_scenario(loaded.scenario, loaded.resolved_yaml, series_h5, [&](const RunSummary& done) {
        return mode == TimeSeriesMode::all || done.outcome != TrialOutcome::success;
      });
      m = s.metrics;
      r.outcome = s.outcome;
      r.message = s.message;
      r.outcome_time_s = s.outcome_time_s;
    }
    r.metrics = record_metric_values(m);
  } catch (const io::WriteError&) {
    throw;  // the disk, not the trial: no record (the trial runs again on resume)
  } catch (const std::exception& e) {
    // Trouble inside one trial is that trial's record, never the campaign's end.
    r.ran = false;
    r.message = e.what();
  }
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

namespace {
std::string clock_text(double seconds) {
  const auto t = static_cast<long long>(seconds + 0.5);
  char buf[32];
  if (t >= 3600)
    std::snprintf(buf, sizeof buf, "%lldh%02lldm", t / 3600, (t / 60) % 60);
  else
    std::snprintf(buf, sizeof buf, "%lldm%02llds", t / 60, t % 60);
  return buf;
}

/// A bar redrawn in place on a terminal; a plain line otherwise (logs, CI).
void report_progress(std::ostream& log, bool bar, std::int64_t done, std::int64_t total, std::int64_t new_done,
                     double elapsed_s, std::int64_t to_run) {
  const double rate = static_cast<double>(new_done) / std::max(elapsed_s, 1e-9);
  const double eta = rate > 0.0 ? static_cast<double>(to_run - new_done) / rate : 0.0;
  char buf[160];
  if (bar) {
    constexpr int kWidth = 30;
    const double f = total > 0 ? static_cast<double>(done) / static_cast<double>(total) : 1.0;
    std::string b(kWidth, ' ');
    for (int i = 0; i < static_cast<int>(f * kWidth); ++i) b[static_cast<std::size_t>(i)] = '#';
    std::snprintf(buf, sizeof buf, "\r[%s] %lld/%lld %5.1f%%  %.2f trials/s  ETA %s   ", b.c_str(),
                  static_cast<long long>(done), static_cast<long long>(total), 100.0 * f, rate,
                  rate > 0.0 ? clock_text(eta).c_str() : "-");
    log << buf;
  } else {
    std::snprintf(buf, sizeof buf, "campaign: %lld of %lld trials done, %.3f trials/s, ETA %s\n",
                  static_cast<long long>(done), static_cast<long long>(total), rate,
                  rate > 0.0 ? clock_text(eta).c_str() : "-");
    log << buf;
  }
  log.flush();
}

}  // namespace

namespace {

/// An exclusive lock on a campaign's output directory for the life of the run (flock on
/// campaign.lock, which holds the PID): a second `conisim campaign` on the same directory is
/// refused instead of running every trial again beside the first. The kernel drops the lock when
/// the holder dies, however it dies; the file stays (removing it would race a waiting process).
class OutputDirectoryLock {
 public:
  explicit OutputDirectoryLock(const std::filesystem::path& dir) {
    const std::filesystem::path file = dir / "campaign.lock";
    fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
    if (fd_ < 0) throw InputError("cannot lock " + dir.string() + ": " + file.string() + ": " + std::strerror(errno));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      const int e = errno;
      char buf[32] = {};
      const ssize_t n = ::pread(fd_, buf, sizeof buf - 1, 0);
      ::close(fd_);
      std::string pid = n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : "";
      pid.erase(std::remove_if(pid.begin(), pid.end(), [](char c) { return c < '0' || c > '9'; }), pid.end());
      if (e == EWOULDBLOCK)
        throw InputError("output directory " + dir.string() + " is in use by another conisim campaign (PID " +
                         (pid.empty() ? "unknown" : pid) + "); wait for it to end or choose another --out");
      throw InputError("cannot lock " + dir.string() + ": " + std::strerror(e));
    }
    const std::string me = std::to_string(::getpid()) + "\n";
    if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, me.data(), me.size(), 0) != static_cast<ssize_t>(me.size())) {
      // The lock holds without the PID; only the message of a refused second process is poorer.
    }
  }
  ~OutputDirectoryLock() { ::close(fd_); }
  /// In a worker: its copy of the descriptor closed, so the lock is the parent's alone and goes
  /// the moment the parent dies (the workers follow it, PR_SET_PDEATHSIG), not when the last
  /// dying worker is reaped: a resume right after a kill is not refused.
  void drop_in_worker() const { ::close(fd_); }
  OutputDirectoryLock(const OutputDirectoryLock&) = delete;
  OutputDirectoryLock& operator=(const OutputDirectoryLock&) = delete;

 private:
  int fd_ = -1;
};

/// The resolved base scenario every trial of the campaign loads: taken when the campaign starts and
/// kept in DIR/base_resolved.yaml, so that editing a configuration file while the campaign runs,
/// or before it is resumed, never changes a trial. A resume whose files now resolve otherwise is
/// told so, and keeps the snapshot.
std::string base_snapshot(const CampaignSpec& spec, const std::filesystem::path& file, bool resuming,
                          std::ostream& log) {
  std::string now, why_not;
  try {
    now = load_scenario(spec.base).resolved_yaml;
  } catch (const std::exception& e) {
    why_not = e.what();
  }
  if (resuming && std::filesystem::exists(file)) {
    std::ifstream in(file, std::ios::binary);
    const std::string kept((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (!in.good() && !in.eof()) throw InputError(file.string() + ": unreadable");
    if (!why_not.empty())
      log << "campaign " << spec.name << ": the base scenario no longer loads (" << why_not
          << "); the trials load the configuration the campaign started with (" << file.filename().string() << ")\n";
    else if (kept != now)
      log << "campaign " << spec.name << ": the base scenario's configuration changed since the campaign started; "
          << "the trials load the one it started with (" << file.filename().string()
          << "); start a new --out for the new one\n";
    return kept;
  }
  if (!why_not.empty()) throw InputError(why_not);
  if (resuming)
    log << "campaign " << spec.name << ": no configuration snapshot from the campaign's start (an older conisim); "
        << "the trials load the configuration as it is now\n";
  io::write_file_atomically(file, now);
  return now;
}

}  // namespace

int check_campaign_methods(const CampaignSpec& spec) {
  const auto trials = expand_campaign(spec);
  std::set<std::string> seen;
  std::int64_t last_cell = -1;
  for (const CampaignTrial& t : trials) {
    if (t.cell == last_cell) continue;
    last_cell = t.cell;
    LoadOptions o;
    o.overrides = trial_overrides(spec, t);
    const Scenario s = load_scenario(spec.base, o).scenario;
    // Only the methods whose construction runs foreign code (an import, a plugin's constructor);
    // the built-ins are checked by the loader already.
    const bool foreign =
        s.planner.type == "python" || s.planner.type == "plugin" || s.uav_controller.type == ControllerType::plugin;
    if (!foreign) continue;
    const auto& py = s.planner.params<PythonPlannerParams>("python");
    const auto& pp = s.planner.params<PlannerPluginParams>("plugin");
    const auto& cp = s.uav_controller.plugin;
    const std::string key = s.planner.type + "\n" + py.module + "\n" + py.callable + "\n" + py.path + "\n" +
                            pp.library + "\n" + pp.name + "\n" + to_string(s.uav_controller.type) + "\n" + cp.library +
                            "\n" + cp.name;
    if (!seen.insert(key).second) continue;
    int fds[2];
    if (::pipe(fds) != 0) throw InputError(std::string("pipe: ") + std::strerror(errno));
    const pid_t pid = ::fork();
    if (pid < 0) throw InputError(std::string("fork: ") + std::strerror(errno));
    if (pid == 0) {
      ::close(fds[0]);
      std::string why;
      try {
        if (s.planner.type == "python" || s.planner.type == "plugin") (void)make_planner(s.planner);
        if (s.uav_controller.type == ControllerType::plugin)
          (void)make_controller(s.uav_controller, s.sim.gravity_mps2);
      } catch (const std::exception& e) {
        why = e.what();
      }
      if (!why.empty()) (void)!::write(fds[1], why.data(), why.size());
      ::close(fds[1]);
      _exit(why.empty() ? 0 : 2);
    }
    ::close(fds[1]);
    std::string why;
    char buf[4096];
    for (ssize_t n; (n = ::read(fds[0], buf, sizeof buf)) > 0;) why.append(buf, static_cast<std::size_t>(n));
    ::close(fds[0]);
    int status = 0;
    ::waitpid(pid, &status, 0);
    if (WIFSIGNALED(status))
      throw InputError("campaign " + spec.name + ", cell " + t.key.substr(0, t.key.rfind("trial=")) +
                       ": building its planner and controller died of signal " + std::to_string(WTERMSIG(status)));
    if (!(WIFEXITED(status) && WEXITSTATUS(status) == 0))
      throw InputError("campaign " + spec.name + ", cell " + t.key.substr(0, t.key.rfind("trial=")) + ": " +
                       (why.empty() ? "building its planner and controller failed" : why));
  }
  return static_cast<int>(seen.size());
}

CampaignRunSummary run_campaign(const CampaignSpec& spec, const CampaignRunOptions& opt, std::ostream& log) {
  if (opt.jobs < 1) throw InputError("-j must be at least 1");
  if (opt.shards < 1 || opt.shard < 1 || opt.shard > opt.shards) throw InputError("--shard K/N needs 1 <= K <= N");
  check_campaign_methods(spec);
  CampaignRunFacts facts;
  facts.start_utc = utc_now_iso8601();
  facts.jobs = opt.jobs;
  facts.time_series =
      opt.time_series_override >= 0 ? static_cast<TimeSeriesMode>(opt.time_series_override) : spec.time_series;
  const auto wall0 = std::chrono::steady_clock::now();
  // Everything this run will write is checked before a trial runs (exit 2), then locked.
  io::check_output_directory(opt.out_dir);
  const std::vector<std::filesystem::path> inputs = {spec.file, spec.base};
  const std::filesystem::path journal = opt.out_dir / "journal.tsv";
  if (std::filesystem::exists(opt.out_dir))
    for (const char* name : {"journal.tsv", "campaign.h5", "campaign.lock", "base_resolved.yaml"})
      io::check_output_file(opt.out_dir / name, inputs, "--out " + opt.out_dir.string() + ":");
  std::filesystem::create_directories(opt.out_dir);
  const OutputDirectoryLock lock(opt.out_dir);
  if (facts.time_series != TimeSeriesMode::none) {
    facts.series_dir = opt.out_dir / "series";
    if (std::filesystem::is_symlink(facts.series_dir) ||
        (std::filesystem::exists(facts.series_dir) && !std::filesystem::is_directory(facts.series_dir)))
      throw InputError("--out " + opt.out_dir.string() + ": series exists and is not a directory");
    std::filesystem::create_directories(facts.series_dir);
  }
  const std::string fp = campaign_fingerprint(spec, opt);
  const auto trials = expand_campaign(spec);
  const JournalRead found = read_journal(journal, fp, trials, opt.shard, opt.shards);  // throws for another campaign's
  std::vector<bool> have(trials.size(), false);
  for (const auto& r : found.records) have[static_cast<std::size_t>(r.index)] = true;
  std::vector<std::int64_t> pending;
  CampaignRunSummary s;
  s.journal_discarded = found.total_discarded();
  s.journal_legacy = found.legacy;
  for (const auto& t : trials) {
    if (t.index % opt.shards != opt.shard - 1) continue;
    ++s.selected;
    if (have[static_cast<std::size_t>(t.index)])
      ++s.already_done;
    else
      pending.push_back(t.index);
  }
  // The order the workers take trials in: a permutation fixed by the campaign seed and the shard.
  // Trials of one cell cost alike and sit together in index order (Table I's VO and AVO cells come
  // last), so in that order the run ends with the costliest ones while the other workers idle.
  // Shuffled, the expected last trial is an average one: on Table I's 48-trial benchmark slice,
  // simulated with its measured trial times, the -j 2 makespan is 1.96x the -j 1 time on average
  // against 1.86x in index order. Records and the file are in index order whatever the order.
  {
    Rng rng(spec.seed, "handout/" + std::to_string(opt.shard) + "/" + std::to_string(opt.shards));
    for (std::size_t i = pending.size(); i > 1; --i)
      std::swap(pending[i - 1], pending[static_cast<std::size_t>(rng.next_u64() % i)]);
  }
  facts.base_resolved_yaml = base_snapshot(spec, opt.out_dir / "base_resolved.yaml", !found.records.empty(), log);
  open_journal(journal, fp);
  if (!found.summary().empty()) log << "campaign " << spec.name << ": " << found.summary() << "\n";
  if (found.legacy > 0)
    log << "campaign " << spec.name << ": " << found.legacy
        << " records from a format-1 journal (no line checksums) taken after checking their trial, key and seed\n";
  log << "campaign " << spec.name << ": " << s.selected << " trials in this shard, " << s.already_done
      << " already done, " << pending.size() << " to run with " << opt.jobs << " worker process(es)\n";
  log.flush();
  const auto to_run = static_cast<std::int64_t>(pending.size());
  WorkerPoolOptions pool;
  pool.jobs = opt.jobs;
  pool.fork_process = opt.fork_process;
  pool.in_worker = [&lock] { lock.drop_in_worker(); };
  pool.stop_requested = [&] {
    // The pool polls until the first true: this logs once.
    const bool stop = opt.stop_requested && opt.stop_requested();
    if (stop) log << "campaign: stopping; the trials finished so far are kept\n";
    return stop;
  };
  // A trial whose worker dies of a signal (a plugin's segfault, an abort) is recorded as crashed,
  // by the parent, and a new worker carries on: the campaign never ends for one trial's crash,
  // and a resume keeps the record like any other (it does not retry the trial).
  pool.on_crash = [&](std::int64_t i, int signal) {
    const CampaignTrial& t = trials[static_cast<std::size_t>(pending[static_cast<std::size_t>(i)])];
    TrialRecord r;
    r.index = t.index, r.key = t.key, r.seed = t.seed;
    r.outcome = TrialOutcome::crashed;
    const char* name = ::sigabbrev_np(signal);
    r.message = "the trial's worker process died of signal " + std::to_string(signal) +
                (name ? std::string(" (SIG") + name + ")" : std::string()) +
                "; its stderr names the code that was running (replay it with conisim run --replay)";
    log << "campaign " << spec.name << ": trial " << t.index << " (" << t.key << ") crashed: " << r.message << "\n";
    return append_journal_line(journal, journal_line(r));
  };
  pool.progress_period_s = opt.progress_bar ? 0.5 : opt.progress_period_s;
  pool.progress = [&](std::int64_t finished, double elapsed_s) {
    report_progress(log, opt.progress_bar, s.already_done + finished, s.selected, finished, elapsed_s, to_run);
  };
  const auto t0 = std::chrono::steady_clock::now();
  const WorkerPoolSummary ran = run_worker_pool(
      to_run,
      [&](std::int64_t i) {
        const auto index = pending[static_cast<std::size_t>(i)];
        // A series file is complete before its journal line: a resumed trial is never without it.
        const auto series =
            facts.series_dir.empty() ? std::filesystem::path{} : facts.series_dir / (std::to_string(index) + ".h5");
        try {
          const TrialRecord r = run_campaign_trial(spec, trials[static_cast<std::size_t>(index)], series,
                                                   facts.time_series, &facts.base_resolved_yaml);
          return append_journal_line(journal, journal_line(r));  // one write + fsync per finished trial
        } catch (const io::WriteError&) {
          return false;  // its series file could not be written: this worker stops (worker_failed)
        }
      },
      pool);
  if (opt.progress_bar) {
    report_progress(log, true, s.already_done + ran.finished, s.selected, ran.finished,
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), to_run);
    log << "\n";
  }
  // The records as the journal now proves them: one per trial of this shard, in index order.
  std::vector<TrialRecord> records = read_journal(journal, fp, trials, opt.shard, opt.shards).records;
  s.finished = static_cast<std::int64_t>(records.size());
  s.pool = ran.status;
  s.pool_message = ran.message;
  s.interrupted = ran.status == PoolStatus::stopped;
  s.h5 = opt.out_dir / "campaign.h5";
  facts.end_utc = utc_now_iso8601();
  facts.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  s.wall_time_s = facts.wall_time_s;
  s.series = write_campaign_file(s.h5, spec, trials, records, fp, s.finished == s.selected, facts);
  log << "campaign " << spec.name << ": " << s.finished << " of " << s.selected << " trials recorded in "
      << s.h5.string() << "\n";
  if (ran.status == PoolStatus::fork_failed || ran.status == PoolStatus::worker_failed)
    log << "campaign " << spec.name << ": " << ran.message << "; the journal keeps every finished trial: run the "
        << "same command again to resume\n";
  return s;
}

}  // namespace conisim
