// The hostile-input suite (docs/robustness.md, "The hostile-input suite"): each case runs the
// conisim binary in a scratch directory prepared to break one promise of the README and asserts
//  - the exit status (2: bad input, refused before any work; 1: the system refused an output),
//  - that stderr names the place (a substring: the file, option or key, and the reason),
//  - that no file in the scratch directory was created, removed or changed (unless the case says
//    which may be), and
//  - a time limit: a refusal is fast; nothing hangs or exhausts memory for a minute.
// Disk-full cases run on a small tmpfs when the suite runs as root and skip themselves (reported
// as skipped) otherwise. The cases are generated from tables below, one per command and target.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/mount.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <sys/sysmacros.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "../support/small_disk.hpp"

namespace conisim::hostile {
namespace {

namespace fs = std::filesystem;

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write_file(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

/// Everything under `dir` (not following links): path -> type, size and content for regular files.
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> s;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, fs::directory_options::skip_permission_denied, ec);
       it != fs::recursive_directory_iterator(); it.increment(ec)) {
    const fs::path p = it->path();
    struct stat st {};
    if (::lstat(p.c_str(), &st) != 0) continue;
    std::string what = std::to_string(st.st_mode & S_IFMT);
    if (S_ISREG(st.st_mode)) what += ":" + read_file(p);
    if (S_ISLNK(st.st_mode)) what += ":" + fs::read_symlink(p).string();
    if (S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode)) what += ":" + std::to_string(st.st_rdev);
    s[fs::relative(p, dir).string()] = what;
  }
  return s;
}

/// The scenario every case starts from: the default one, under its own name.
const char* kScenario =
    "name: hostile\n"
    "include: [sim, uav, estimate, lidar, perception, planners, task, mpc, ugv_driver, forest_medium, ugv_slow, "
    "trial]\n"
    "task:\n  type: leader_following\n";

/// A campaign of two 0.3 s trials on s.yaml.
const char* kCampaign =
    "campaign:\n  name: hostile\n  base: s.yaml\n  seed: 3\n  trials: 1\n  set: [sim.duration_s=0.3]\n  matrix:\n"
    "    - {axis: planner, key: planner.type, values: [none, vo]}\n";

/// A finished campaign.h5 (and its journal) made once per test process, for merge and regress.
const fs::path& campaign_fixture() {
  static const fs::path dir = [] {
    const fs::path d = fs::temp_directory_path() / ("conisim_hostile_fixture_" + std::to_string(::getpid()));
    fs::remove_all(d);
    write_file(d / "s.yaml", kScenario);
    write_file(d / "c.yaml", kCampaign);
    const std::string cmd = std::string(CONISIM_BINARY) + " campaign " + (d / "c.yaml").string() + " --out " +
                            (d / "out").string() + " >/dev/null 2>&1";
    if (std::system(cmd.c_str()) != 0) ADD_FAILURE() << "the campaign fixture failed: " << cmd;
    return d;
  }();
  return dir;
}

struct Case {
  std::string name;   // the test's name: <class>_<what>
  std::string klass;  // the class of docs/robustness.md's table
  std::function<void(const fs::path& dir)> setup;
  std::vector<std::string> args;  // "{d}" is the scratch directory
  int exit_status = 2;
  std::string message;  // stderr contains it
  double time_limit_s = 10.0;
  bool small_disk = false;              // {d}/disk is a 64 KiB tmpfs (root only), filled before the command
  bool root = false;                    // needs root (a device node, a read-only mount)
  std::vector<std::string> may_change;  // paths (relative to {d}) the command may create or change
  std::function<void(const fs::path& dir, const std::string& out, const std::string& err)> check;
};

std::ostream& operator<<(std::ostream& o, const Case& c) { return o << c.name; }

struct CliRun {
  int status = -1;  // exit status, or -1 when killed for the time limit
  double seconds = 0.0;
  std::string out, err;
};

CliRun run_cli(const fs::path& dir, const std::vector<std::string>& args, double limit_s) {
  const fs::path out_file = dir.string() + ".stdout", err_file = dir.string() + ".stderr";
  std::vector<std::string> argv_s = {CONISIM_BINARY};
  for (std::string a : args) {
    for (std::size_t at = a.find("{d}"); at != std::string::npos; at = a.find("{d}")) a.replace(at, 3, dir.string());
    argv_s.push_back(a);
  }
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::setpgid(0, 0);
    if (::chdir(dir.c_str()) != 0) _exit(126);
    const int o = ::open(out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = ::open(err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(o, 1), ::dup2(e, 2);
    std::vector<char*> argv;
    for (auto& a : argv_s) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    _exit(127);
  }
  CliRun r;
  int status = 0;
  for (;;) {
    if (::waitpid(pid, &status, WNOHANG) == pid) break;
    if (std::chrono::steady_clock::now() - t0 > std::chrono::duration<double>(limit_s)) {
      ::kill(-pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      status = -1;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.status = status == -1 ? -1 : (WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status));
  r.out = read_file(out_file), r.err = read_file(err_file);
  fs::remove(out_file), fs::remove(err_file);
  return r;
}

// ------------------------------------------------------------------------------------------
// The cases.

using Setup = std::function<void(const fs::path&)>;

/// The inputs every case may use. shard/campaign.h5 is a real campaign file only when the command
/// must get as far as reading it (`real_campaign`); a refusal comes before any input is read.
void base_files(const fs::path& d, bool real_campaign = false) {
  write_file(d / "s.yaml", kScenario);
  write_file(d / "pts.csv", "x,y,z\n2,0,1\n2,0.1,1\n2,-0.1,1\n");
  fs::create_directories(d / "sub");
  fs::create_directories(d / "shard");
  if (real_campaign)
    fs::copy_file(campaign_fixture() / "out" / "campaign.h5", d / "shard" / "campaign.h5");
  else
    write_file(d / "shard" / "campaign.h5", "not read before the output is checked");
}

/// A command with one output option; its inputs are made by base_files.
struct OutputCommand {
  std::string name;
  std::vector<std::string> before;  // the arguments before the output option
  std::string option;
  std::string extension;
  std::string input;  // one of its inputs (relative to {d}), for the "is the input" cases
};

const std::vector<OutputCommand>& output_commands() {
  static const std::vector<OutputCommand> c = {
      {"run", {"run", "{d}/s.yaml", "--set", "sim.duration_s=0.2"}, "--out", ".h5", "s.yaml"},
      {"world", {"world", "{d}/s.yaml"}, "--out", ".bt", "s.yaml"},
      {"world_dump", {"world", "{d}/s.yaml"}, "--dump", ".yaml", "s.yaml"},
      {"lidar", {"lidar", "{d}/s.yaml", "--time", "0.2"}, "--out", ".pcd", "s.yaml"},
      {"lidar_pattern", {"lidar", "{d}/s.yaml", "--pattern-seconds", "0.01"}, "--pattern-out", ".csv", "s.yaml"},
      {"calibrate", {"calibrate", "{d}/s.yaml"}, "--out", ".csv", "s.yaml"},
      {"plan",
       {"plan", "--scenario", "{d}/s.yaml", "--points", "{d}/pts.csv", "--position", "0,0,1", "--goal", "5,0,1"},
       "--out",
       ".csv",
       "pts.csv"},
      {"merge", {"merge", "{d}/shard/campaign.h5"}, "--out", ".h5", "shard/campaign.h5"},
      {"regress", {"regress", "{d}/shard/campaign.h5", "--write"}, "--floors", ".yaml", "shard/campaign.h5"},
  };
  return c;
}

/// A target that must be refused: how to make it, the path given, the reason stderr must name.
struct BadTarget {
  std::string name;
  Setup make;
  std::string path;  // relative to {d}; "@input" is the command's input
  std::string reason;
  bool root = false;
};

std::vector<BadTarget> bad_targets() {
  return {
      {"a_directory", [](const fs::path& d) { fs::create_directories(d / "target"); }, "target", "is a directory"},
      {"a_fifo", [](const fs::path& d) { ::mkfifo((d / "target").c_str(), 0644); }, "target", "is a FIFO"},
      {"a_socket",
       [](const fs::path& d) {
         const int s = ::socket(AF_UNIX, SOCK_STREAM, 0);
         sockaddr_un a{};
         a.sun_family = AF_UNIX;
         std::strncpy(a.sun_path, (d / "target").c_str(), sizeof a.sun_path - 1);
         ::bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a);
         ::close(s);
       },
       "target", "is a socket"},
      {"a_device_node", [](const fs::path& d) { ::mknod((d / "target").c_str(), S_IFCHR | 0666, makedev(1, 3)); },
       "target", "is a character device", true},
      {"a_symlink_to_a_file",
       [](const fs::path& d) {
         write_file(d / "real", "keep");
         fs::create_symlink(d / "real", d / "target");
       },
       "target", "is a symbolic link"},
      {"a_dangling_symlink", [](const fs::path& d) { fs::create_symlink(d / "nowhere", d / "target"); }, "target",
       "is a symbolic link"},
      {"in_a_missing_directory", [](const fs::path&) {}, "none/target", "does not exist"},
      {"through_a_file", [](const fs::path&) {}, "s.yaml/target", std::strerror(ENOTDIR)},
      {"the_input", [](const fs::path&) {}, "@input", "is the input"},
      {"the_input_spelled_otherwise", [](const fs::path&) {}, "sub/../@input", "is the input"},
      {"in_a_read_only_directory",
       [](const fs::path& d) {
         fs::create_directories(d / "ro");
         ::mount("tmpfs", (d / "ro").c_str(), "tmpfs", MS_RDONLY, "size=16k");
       },
       "ro/target", "not writable", true},
  };
}

std::vector<Case> output_cases() {
  std::vector<Case> cases;
  for (const auto& c : output_commands()) {
    for (const auto& t : bad_targets()) {
      Case k;
      k.klass = "output_target";
      k.name = "output_" + c.name + "_" + t.name;
      std::string path = t.path;
      if (const auto at = path.find("@input"); at != std::string::npos) path.replace(at, 6, c.input);
      if (path == "target" || path.find("/target") != std::string::npos) path += c.extension;
      const auto make = t.make;
      const std::string ext = c.extension;
      k.setup = [make, ext](const fs::path& d) {
        base_files(d);
        // The made target carries the command's extension (world needs .bt, run any name).
        make(d);
        for (const char* p : {"target", "ro/target"})
          if (fs::exists(fs::symlink_status(d / p))) fs::rename(d / p, d / (std::string(p) + ext));
      };
      k.args = c.before;
      k.args.push_back(c.option);
      k.args.push_back("{d}/" + path);
      k.message = t.reason;
      k.root = t.root;
      cases.push_back(std::move(k));
    }
    // A full disk: exit 1 with the system's reason; the earlier file stays, nothing else is left.
    Case full;
    full.klass = "disk_full";
    full.name = "disk_full_" + c.name;
    full.small_disk = true;
    full.setup = [ext = c.extension](const fs::path& d) {
      base_files(d, true);
      write_file(d / "disk" / ("out" + ext), "the earlier file");
    };
    full.args = c.before;
    full.args.push_back(c.option);
    full.args.push_back("{d}/disk/out" + c.extension);
    full.exit_status = 1;
    full.message = std::strerror(ENOSPC);
    full.time_limit_s = 60.0;
    cases.push_back(std::move(full));
  }
  // Two outputs of one command naming one file.
  Case world_twice;
  world_twice.klass = "output_target";
  world_twice.name = "output_world_out_and_dump_are_one_file";
  world_twice.setup = [](const fs::path& d) { base_files(d); };
  world_twice.args = {"world", "{d}/s.yaml", "--out", "{d}/m.bt", "--dump", "{d}/sub/../m.bt"};
  world_twice.message = "name the same file";
  cases.push_back(world_twice);
  Case lidar_twice = world_twice;
  lidar_twice.name = "output_lidar_out_and_pattern_out_are_one_file";
  lidar_twice.args = {"lidar", "{d}/s.yaml", "--out", "{d}/f.pcd", "--pattern-out", "{d}/f.pcd"};
  cases.push_back(lidar_twice);
  return cases;
}

/// `conisim run`'s default output is "<scenario name>.h5": a name may not choose a directory.
std::vector<Case> name_cases() {
  std::vector<Case> cases;
  const std::vector<std::pair<std::string, std::string>> names = {
      {"parent_directory", "../escape"},
      {"absolute", "/tmp/conisim_escape"},
      {"subdirectory", "sub/x"},
      {"dot_dot", ".."},
      {"dot", "."},
  };
  for (const auto& [what, name] : names) {
    Case k;
    k.klass = "name_from_file";
    k.name = "name_" + what;
    k.setup = [name = name](const fs::path& d) {
      base_files(d);
      std::string s = kScenario;
      s.replace(s.find("hostile"), 7, "\"" + name + "\"");
      write_file(d / "n.yaml", s);
    };
    k.args = {"run", "{d}/n.yaml", "--set", "sim.duration_s=0.2"};
    k.message = "cannot name a file";
    cases.push_back(std::move(k));
  }
  return cases;
}

/// `conisim campaign --out DIR`: the directory and the files the campaign writes in it.
std::vector<Case> campaign_output_cases() {
  std::vector<Case> cases;
  auto campaign = [](const std::string& name, Setup make, const std::string& out, const std::string& message) {
    Case k;
    k.klass = "output_target";
    k.name = "campaign_" + name;
    k.setup = [make](const fs::path& d) {
      base_files(d);
      write_file(d / "c.yaml", kCampaign);
      make(d);
    };
    k.args = {"campaign", "{d}/c.yaml", "--out", "{d}/" + out};
    k.message = message;
    return k;
  };
  cases.push_back(campaign(
      "out_is_a_file", [](const fs::path& d) { write_file(d / "o", "x"); }, "o", "not a directory"));
  cases.push_back(campaign(
      "journal_is_a_directory", [](const fs::path& d) { fs::create_directories(d / "o/journal.tsv"); }, "o",
      "is a directory"));
  cases.push_back(campaign(
      "campaign_h5_is_a_fifo",
      [](const fs::path& d) {
        fs::create_directories(d / "o");
        ::mkfifo((d / "o/campaign.h5").c_str(), 0644);
      },
      "o", "is a FIFO"));
  cases.push_back(campaign(
      "lock_is_a_symlink",
      [](const fs::path& d) {
        fs::create_directories(d / "o");
        fs::create_symlink(d / "s.yaml", d / "o/campaign.lock");
      },
      "o", "is a symbolic link"));
  cases.push_back(campaign(
      "parent_missing", [](const fs::path&) {}, "a/b", "does not exist"));
  cases.push_back(campaign(
      "journal_is_the_campaign_file",
      [](const fs::path& d) {
        std::string c = kCampaign;
        c.replace(c.find("base: s.yaml"), 12, "base: ../s.yaml");
        write_file(d / "o/journal.tsv", c);
      },
      "o", "is the input"));
  cases.back().args[1] = "{d}/o/journal.tsv";
  {
    // The base scenario written as campaign.h5 in the output directory.
    Case k = campaign(
        "campaign_h5_is_the_base_scenario",
        [](const fs::path& d) {
          write_file(d / "o/campaign.h5", kScenario);
          std::string c = kCampaign;
          c.replace(c.find("base: s.yaml"), 12, "base: o/campaign.h5");
          write_file(d / "c2.yaml", c);
        },
        "o", "is the input");
    k.args[1] = "{d}/c2.yaml";
    cases.push_back(k);
  }
  {
    // Another process holds the directory's lock (here: a descriptor this test keeps open).
    static int held = -1;
    Case k = campaign(
        "directory_in_use",
        [](const fs::path& d) {
          fs::create_directories(d / "o");
          held = ::open((d / "o/campaign.lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
          ::flock(held, LOCK_EX | LOCK_NB);
          const std::string pid = "31337\n";
          if (::write(held, pid.data(), pid.size()) < 0) held = -1;
        },
        "o", "in use by another conisim campaign (PID 31337)");
    k.check = [](const fs::path&, const std::string&, const std::string&) {
      ::close(held);
      held = -1;
    };
    cases.push_back(k);
  }
  {
    Case k = campaign(
        "disk_full", [](const fs::path&) {}, "disk/o", std::strerror(ENOSPC));
    k.klass = "disk_full";
    k.small_disk = true;
    k.exit_status = 1;
    k.may_change = {"disk/o", "disk/o/campaign.lock"};  // the lock is taken before the journal is written
    cases.push_back(k);
  }
  return cases;
}

std::vector<Case> all_cases() {
  std::vector<Case> all;
  for (auto&& group : {output_cases(), name_cases(), campaign_output_cases()})
    for (const auto& c : group) all.push_back(c);
  return all;
}

// ------------------------------------------------------------------------------------------

class Hostile : public ::testing::TestWithParam<Case> {};

TEST_P(Hostile, IsRefusedInTimeNamingThePlaceAndTouchingNoFile) {
  const Case& c = GetParam();
  if (c.root && ::geteuid() != 0) GTEST_SKIP() << "needs root";
  const fs::path dir = fs::temp_directory_path() / ("conisim_hostile_" + std::to_string(::getpid()) + "_" + c.name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::unique_ptr<test::SmallDisk> disk;
  c.setup(dir);
  if (c.small_disk) {
    disk = std::make_unique<test::SmallDisk>(64 * 1024, c.name);
    if (!disk->mounted()) {
      fs::remove_all(dir);
      GTEST_SKIP() << disk->why_not();
    }
    // The disk appears at {d}/disk, holding what setup put there.
    const fs::path staged = dir / "disk";
    if (fs::exists(staged))
      for (const auto& e : fs::directory_iterator(staged)) fs::copy(e.path(), disk->dir() / e.path().filename());
    fs::remove_all(staged);
    fs::create_directory_symlink(disk->dir(), staged);
    disk->fill();
  }
  if (fs::exists(dir / "ro")) {
    struct statvfs vfs {};
    if (::statvfs((dir / "ro").c_str(), &vfs) != 0 || !(vfs.f_flag & ST_RDONLY)) {
      fs::remove_all(dir);
      GTEST_SKIP() << "no read-only file system could be mounted";
    }
  }
  auto before = snapshot(dir);
  auto before_disk = disk ? snapshot(disk->dir()) : std::map<std::string, std::string>{};
  const CliRun r = run_cli(dir, c.args, c.time_limit_s);
  EXPECT_NE(r.status, -1) << "killed after the time limit of " << c.time_limit_s << " s";
  EXPECT_EQ(r.status, c.exit_status) << "stderr: " << r.err;
  EXPECT_NE(r.err.find(c.message), std::string::npos) << "stderr does not name '" << c.message << "': " << r.err;
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
  EXPECT_LT(r.seconds, c.time_limit_s);
  auto after = snapshot(dir);
  auto after_disk = disk ? snapshot(disk->dir()) : std::map<std::string, std::string>{};
  // The paths the case allows to change, in the scratch directory and (under disk/) on the disk.
  auto drop_allowed = [&](std::map<std::string, std::string>& s) {
    for (const auto& m : c.may_change) {
      s.erase(m);
      if (m.rfind("disk/", 0) == 0) s.erase(m.substr(5));
    }
  };
  for (auto* s : {&before, &after, &before_disk, &after_disk}) drop_allowed(*s);
  EXPECT_EQ(after, before) << "files in the scratch directory were created, removed or changed";
  EXPECT_EQ(after_disk, before_disk) << "files on the small disk were created, removed or changed";
  if (c.check) c.check(dir, r.out, r.err);
  disk.reset();
  // A read-only mount inside the scratch directory comes off before it is removed.
  ::umount2((dir / "ro").c_str(), MNT_DETACH);
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Cases, Hostile, ::testing::ValuesIn(all_cases()),
                         [](const ::testing::TestParamInfo<Case>& info) { return info.param.name; });

}  // namespace
}  // namespace conisim::hostile
