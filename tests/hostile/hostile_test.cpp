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

#include <algorithm>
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

/// A refusal of an input: exit 2 within the time limit, the message naming it, nothing touched.
Case refusal(const std::string& klass, const std::string& name, Setup setup, std::vector<std::string> args,
             const std::string& message, double limit_s = 3.0) {
  Case k;
  k.klass = klass;
  k.name = klass + "_" + name;
  // `regress` reads its campaign.h5 before the floors file: the floors cases need a real one.
  const bool real_campaign = args.size() > 1 && args[0] == "regress";
  k.setup = [setup, real_campaign](const fs::path& d) {
    base_files(d, real_campaign);
    setup(d);
  };
  k.args = std::move(args);
  k.message = message;
  k.time_limit_s = limit_s;
  return k;
}

std::string scenario_with(const std::string& extra) { return std::string(kScenario) + extra; }

/// Inputs that are not regular files, or too large, for every kind of input conisim reads.
std::vector<Case> input_cases() {
  std::vector<Case> cases;
  // How each input is named on the command line, with "@" for the bad file.
  struct Input {
    std::string name;
    std::function<void(const fs::path& d, const std::string& bad)> setup;  // files naming the bad one
    std::vector<std::string> args;
  };
  const std::vector<Input> inputs = {
      {"scenario", [](const fs::path&, const std::string&) {}, {"run", "@", "--out", "{d}/o.h5"}},
      {"include",
       [](const fs::path& d, const std::string& bad) {
         write_file(d / "i.yaml",
                    scenario_with("# x\n").replace(std::string(kScenario).find("trial]"), 6, "trial, " + bad + "]"));
       },
       {"run", "{d}/i.yaml", "--out", "{d}/o.h5"}},
      {"campaign_file", [](const fs::path&, const std::string&) {}, {"campaign", "@", "--out", "{d}/o"}},
      {"base_scenario",
       [](const fs::path& d, const std::string& bad) {
         std::string c = kCampaign;
         c.replace(c.find("base: s.yaml"), 12, "base: " + bad);
         write_file(d / "c.yaml", c);
       },
       {"campaign", "{d}/c.yaml", "--out", "{d}/o"}},
      {"floors", [](const fs::path&, const std::string&) {}, {"regress", "{d}/shard/campaign.h5", "--floors", "@"}},
      {"point_cloud_csv",
       [](const fs::path&, const std::string&) {},
       {"plan", "--points", "@.csv", "--position", "0,0,1", "--goal", "5,0,1", "--out", "{d}/t.csv"}},
      {"point_cloud_pcd",
       [](const fs::path&, const std::string&) {},
       {"plan", "--points", "@.pcd", "--position", "0,0,1", "--goal", "5,0,1", "--out", "{d}/t.csv"}},
      {"scan_pattern",
       [](const fs::path&, const std::string&) {},
       {"lidar", "{d}/s.yaml", "--set", "lidar.pattern.type=csv", "--set", "lidar.pattern.csv_file=@", "--out",
        "{d}/f.pcd"}},
      {"octomap",
       [](const fs::path&, const std::string&) {},
       {"world", "{d}/s.yaml", "--set", "world.source=octomap", "--set", "world.octomap_file=@.bt", "--dump",
        "{d}/w.yaml"}},
  };
  struct Bad {
    std::string name;
    std::function<void(const fs::path& p)> make;  // makes the bad file at p
    std::string reason;
    bool root = false;
    std::string stem = "bad";  // the bad file's name, before the extension its input kind wants
  };
  const std::vector<Bad> bads = {
      {"a_device", [](const fs::path& p) { ::mknod(p.c_str(), S_IFCHR | 0666, makedev(1, 5)); },  // /dev/zero's numbers
       "is a character device, not a regular file", true},
      {"a_fifo", [](const fs::path& p) { ::mkfifo(p.c_str(), 0644); }, "is a FIFO, not a regular file"},
      {"a_directory", [](const fs::path& p) { fs::create_directories(p); }, "is a directory, not a regular file"},
      // Longer than a file system allows (NAME_MAX 255): a located refusal, not a std::filesystem
      // exception (the campaign fuzzer found one, at campaign.base). Nothing is made.
      {"a_name_too_long", [](const fs::path&) {}, "File name too long", false, std::string(300, 'n')},
  };
  for (const auto& in : inputs) {
    for (const auto& bad : bads) {
      const bool pcd = in.args.size() > 2 && std::find(in.args.begin(), in.args.end(), "@.pcd") != in.args.end();
      const bool csv = std::find(in.args.begin(), in.args.end(), "@.csv") != in.args.end();
      const bool bt = std::find(in.args.begin(), in.args.end(), "world.octomap_file=@.bt") != in.args.end();
      const std::string file = bad.stem + (pcd ? ".pcd" : csv ? ".csv" : bt ? ".bt" : ".yaml");
      std::vector<std::string> args;
      for (std::string a : in.args) {
        for (const char* pattern : {"@.pcd", "@.csv", "@.bt", "@"})
          if (const auto at = a.find(pattern); at != std::string::npos) {
            a.replace(at, std::strlen(pattern), "{d}/" + file);
            break;
          }
        args.push_back(a);
      }
      const auto setup = in.setup;
      const auto make = bad.make;
      Case k = refusal(
          "input_kind", in.name + "_" + bad.name,
          [setup, make, file](const fs::path& d) {
            make(d / file);
            setup(d, (d / file).string());
          },
          args, bad.reason);
      k.root = bad.root;
      cases.push_back(std::move(k));
    }
  }
  // Too large: a sparse file past the 16 MiB a YAML file may have.
  for (const auto& [name, args] : std::vector<std::pair<std::string, std::vector<std::string>>>{
           {"scenario", {"run", "{d}/big.yaml", "--out", "{d}/o.h5"}},
           {"campaign_file", {"campaign", "{d}/big.yaml", "--out", "{d}/o"}},
           {"floors", {"regress", "{d}/shard/campaign.h5", "--floors", "{d}/big.yaml"}}}) {
    cases.push_back(refusal(
        "input_size", name + "_over_16_MiB",
        [](const fs::path& d) {
          write_file(d / "big.yaml", "name: big\n");
          fs::resize_file(d / "big.yaml", (17u << 20));
        },
        args, "more than the 16.0 MiB"));
  }
  cases.push_back(refusal(
      "input_size", "missing_scenario_is_not_found", [](const fs::path&) {},
      {"run", "{d}/none.yaml", "--out", "{d}/o.h5"}, "no such file"));
  return cases;
}

/// Numbers and documents that would exhaust memory or time: refused, at their key, at once.
std::vector<Case> bomb_cases() {
  std::vector<Case> cases;
  // "Billion laughs": nine levels of ten aliases each, 10^9 values once expanded.
  std::string laughs = "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i <= 9; ++i) {
    laughs += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [";
    for (int j = 0; j < 10; ++j) laughs += std::string(j ? ", " : "") + "*a" + std::to_string(i - 1);
    laughs += "]\n";
  }
  cases.push_back(refusal(
      "bomb", "yaml_alias_expansion", [laughs](const fs::path& d) { write_file(d / "b.yaml", scenario_with(laughs)); },
      {"run", "{d}/b.yaml", "--out", "{d}/o.h5"}, "expands to more than"));
  cases.push_back(refusal(
      "bomb", "yaml_alias_expansion_in_a_campaign",
      [laughs](const fs::path& d) { write_file(d / "c.yaml", std::string(kCampaign) + laughs); },
      {"campaign", "{d}/c.yaml", "--out", "{d}/o"}, "expands to more than"));
  cases.push_back(refusal(
      "bomb", "yaml_nested_deeply",
      [](const fs::path& d) {
        write_file(d / "b.yaml", scenario_with("deep: " + std::string(200, '[') + std::string(200, ']') + "\n"));
      },
      {"run", "{d}/b.yaml", "--out", "{d}/o.h5"}, "nested deeper than"));
  const std::vector<std::pair<std::string, std::string>> numbers = {
      {"sim.duration_s=1e300", "sim.duration_s"},
      {"sim.duration_s=inf", "sim.duration_s"},
      {"sim.duration_s=nan", "sim.duration_s"},
      {"sim.record_rate_hz=1e300", "sim.record_rate_hz"},
      {"world.random_forest.pillars=100000000", "world.random_forest.pillars"},
      {"world.random_forest.size_xy_m=[1e300, 1e300]", "world.random_forest.size_xy_m"},
      {"world.random_forest.rings=1000000000", "world.random_forest.rings"},
      {"lidar.pattern.point_rate_hz=1e12", "lidar.pattern.point_rate_hz"},
      {"lidar.frame_rate_hz=1e-9", "lidar.frame_rate_hz"},
      {"uav_controller.mpc.horizon=1000000", "uav_controller.mpc.horizon"},
      {"planner.coni_oa.horizon=100000000", "planner.coni_oa.horizon"},
      {"world.random_forest.max_attempts=99999999999", "world.random_forest.max_attempts"},
  };
  for (std::size_t i = 0; i < numbers.size(); ++i)
    cases.push_back(refusal(
        "bomb", "number_" + std::to_string(i), [](const fs::path&) {},
        {"run", "{d}/s.yaml", "--set", numbers[i].first, "--out", "{d}/o.h5"}, numbers[i].second));
  // A day at the default record rate is more samples than a run records: refused before it starts.
  cases.push_back(refusal(
      "bomb", "a_day_recorded_at_100_hz", [](const fs::path&) {},
      {"run", "{d}/s.yaml", "--set", "sim.duration_s=86400", "--set", "sim.record_rate_hz=1000", "--out", "{d}/o.h5"},
      "samples, more than"));
  return cases;
}

/// Input that is half-accepted elsewhere: refused whole, with the place.
std::vector<Case> strict_cases() {
  std::vector<Case> cases;
  cases.push_back(refusal(
      "strict", "two_yaml_documents_in_a_scenario",
      [](const fs::path& d) { write_file(d / "m.yaml", std::string(kScenario) + "---\nname: other\n"); },
      {"run", "{d}/m.yaml", "--out", "{d}/o.h5"}, "a second YAML document"));
  cases.push_back(refusal(
      "strict", "two_yaml_documents_in_a_campaign",
      [](const fs::path& d) { write_file(d / "c.yaml", std::string(kCampaign) + "---\ncampaign: {}\n"); },
      {"campaign", "{d}/c.yaml", "--out", "{d}/o"}, "a second YAML document"));
  cases.push_back(refusal(
      "strict", "two_yaml_documents_in_a_floors_file",
      [](const fs::path& d) { write_file(d / "f.yaml", "campaign: x\n---\nslack: 1\n"); },
      {"regress", "{d}/shard/campaign.h5", "--floors", "{d}/f.yaml"}, "a second YAML document"));
  // yaml-cpp's own LoadAll never returns on these (found by the fuzzers; memory grows until killed).
  cases.push_back(refusal(
      "strict", "a_stray_comma_before_a_scenario",
      [](const fs::path& d) { write_file(d / "m.yaml", ", a]\n" + std::string(kScenario)); },
      {"run", "{d}/m.yaml", "--out", "{d}/o.h5"}, "m.yaml:1:1: malformed YAML: ',' where no value can start"));
  cases.push_back(refusal(
      "strict", "a_stray_comma_before_a_campaign",
      [](const fs::path& d) { write_file(d / "c.yaml", ",\n" + std::string(kCampaign)); },
      {"campaign", "{d}/c.yaml", "--out", "{d}/o"}, "c.yaml:1:1: malformed YAML: ',' where no value can start"));
  cases.push_back(refusal(
      "strict", "duplicate_key_in_a_campaign",
      [](const fs::path& d) {
        std::string c = kCampaign;
        c.replace(c.find("  seed: 3\n"), 10, "  seed: 3\n  seed: 4\n");
        write_file(d / "c.yaml", c);
      },
      {"campaign", "{d}/c.yaml", "--out", "{d}/o"}, "c.yaml:5:3: seed: duplicate key"));
  cases.push_back(refusal(
      "strict", "duplicate_key_in_a_scenario",
      [](const fs::path& d) { write_file(d / "m.yaml", std::string(kScenario) + "name: again\n"); },
      {"run", "{d}/m.yaml", "--out", "{d}/o.h5"}, "name: duplicate key"));
  cases.push_back(refusal(
      "strict", "two_axes_on_one_key",
      [](const fs::path& d) {
        write_file(d / "c.yaml",
                   std::string(kCampaign) + "    - {axis: again, key: planner.type, values: [coni_oa]}\n");
      },
      {"campaign", "{d}/c.yaml", "--out", "{d}/o"}, "both set planner.type"));
  cases.push_back(refusal(
      "strict", "cr_only_line_ends_in_a_scenario",
      [](const fs::path& d) {
        std::string t = kScenario;
        for (char& c : t)
          if (c == '\n') c = '\r';
        write_file(d / "m.yaml", t);
      },
      {"run", "{d}/m.yaml", "--out", "{d}/o.h5"}, "m.yaml:1:1: a line ends in a bare carriage return"));
  cases.push_back(refusal(
      "strict", "cr_only_line_ends_in_points",
      [](const fs::path& d) { write_file(d / "p.csv", "x,y,z\r2,0,1\r2,0.1,1\r"); },
      {"plan", "--points", "{d}/p.csv", "--position", "0,0,1", "--goal", "5,0,1", "--out", "{d}/t.csv"},
      "p.csv:1: a line ends in a bare carriage return"));
  cases.push_back(refusal(
      "strict", "a_nul_byte_in_a_scenario",
      [](const fs::path& d) { write_file(d / "m.yaml", std::string(kScenario) + std::string("x: 1\0\n", 6)); },
      {"run", "{d}/m.yaml", "--out", "{d}/o.h5"}, "a NUL byte"));
  cases.push_back(refusal(
      "strict", "a_bom_inside_a_scenario",
      [](const fs::path& d) { write_file(d / "m.yaml", std::string(kScenario) + "\xEF\xBB\xBFsim: {}\n"); },
      {"run", "{d}/m.yaml", "--out", "{d}/o.h5"}, "a byte-order mark"));
  cases.push_back(refusal(
      "strict", "a_pcd_field_named_twice",
      [](const fs::path& d) {
        write_file(d / "p.pcd",
                   "VERSION 0.7\nFIELDS x y x\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                   "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n");
      },
      {"plan", "--points", "{d}/p.pcd", "--position", "0,0,1", "--goal", "5,0,1", "--out", "{d}/t.csv"},
      "p.pcd:2: FIELDS names 'x' twice"));
  for (const auto& [name, shard] : std::vector<std::pair<std::string, std::string>>{{"overflowing_k", "99999999999/2"},
                                                                                    {"overflowing_n", "1/99999999999"},
                                                                                    {"zero_n", "1/0"},
                                                                                    {"k_past_n", "3/2"},
                                                                                    {"not_numbers", "a/b"},
                                                                                    {"three_parts", "1/2/3"},
                                                                                    {"trailing_text", "1/2x"},
                                                                                    {"negative", "-1/2"}}) {
    cases.push_back(refusal(
        "strict", "shard_" + name, [](const fs::path& d) { write_file(d / "c.yaml", kCampaign); },
        {"campaign", "{d}/c.yaml", "--out", "{d}/o", "--shard", shard}, "--shard: expected K/N"));
  }
  for (const auto& [name, jobs] :
       std::vector<std::pair<std::string, std::string>>{{"overflowing", "99999999999"}, {"zero", "0"}, {"text", "two"}})
    cases.push_back(refusal(
        "strict", "jobs_" + name, [](const fs::path& d) { write_file(d / "c.yaml", kCampaign); },
        {"campaign", "{d}/c.yaml", "--out", "{d}/o", "-j", jobs}, "-j"));
  // The message quotes at most a little of the file, invisible characters escaped.
  cases.push_back(refusal(
      "strict", "a_bad_csv_row_is_quoted_escaped_and_short",
      [](const fs::path& d) { write_file(d / "p.csv", "1,2,3\n4,\t5" + std::string(500, 'z') + "\n"); },
      {"plan", "--points", "{d}/p.csv", "--position", "0,0,1", "--goal", "5,0,1", "--out", "{d}/t.csv"},
      "p.csv:2: expected 'x,y,z' numbers, got '4,\\t5zzz"));
  return cases;
}

/// The first hardening pass's classes, kept: malformed values and files, located, exit 2.
std::vector<Case> earlier_cases() {
  std::vector<Case> cases;
  cases.push_back(refusal(
      "earlier", "a_word_for_a_number", [](const fs::path&) {},
      {"run", "{d}/s.yaml", "--set", "sim.duration_s=long", "--out", "{d}/o.h5"}, "sim.duration_s: expected a number"));
  cases.push_back(refusal(
      "earlier", "an_unknown_key_with_a_suggestion",
      [](const fs::path& d) { write_file(d / "m.yaml", std::string(kScenario) + "sim:\n  duraton_s: 3\n"); },
      {"run", "{d}/m.yaml", "--out", "{d}/o.h5"}, "did you mean 'duration_s'"));
  cases.push_back(refusal(
      "earlier", "a_missing_parameter_set",
      [](const fs::path& d) { write_file(d / "m.yaml", "name: m\ninclude: [nope]\n"); },
      {"run", "{d}/m.yaml", "--out", "{d}/o.h5"}, "parameter set 'nope' not found"));
  cases.push_back(refusal(
      "earlier", "an_include_cycle",
      [](const fs::path& d) {
        write_file(d / "a.yaml", "name: a\ninclude: [b.yaml]\n");
        write_file(d / "b.yaml", "include: [a.yaml]\n");
      },
      {"run", "{d}/a.yaml", "--out", "{d}/o.h5"}, "include cycle"));
  cases.push_back(refusal(
      "earlier", "malformed_yaml", [](const fs::path& d) { write_file(d / "m.yaml", "name: [unclosed\n"); },
      {"run", "{d}/m.yaml", "--out", "{d}/o.h5"}, "malformed YAML"));
  cases.push_back(refusal(
      "earlier", "a_truncated_campaign_file_for_table",
      [](const fs::path& d) { write_file(d / "t.h5", "\x89HDF\r\n\x1a\n truncated"); }, {"table", "{d}/t.h5"}, "t.h5"));
  cases.push_back(refusal(
      "earlier", "a_text_file_as_a_replay", [](const fs::path& d) { write_file(d / "t.h5", "not hdf5"); },
      {"run", "--replay", "{d}/t.h5", "--trial", "0", "--out", "{d}/o.h5"}, "t.h5"));
  cases.push_back(refusal(
      "earlier", "a_pcd_cut_short",
      [](const fs::path& d) {
        write_file(d / "p.pcd",
                   "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                   "WIDTH 10\nHEIGHT 1\nPOINTS 10\nDATA binary\nabc");
      },
      {"plan", "--points", "{d}/p.pcd", "--position", "0,0,1", "--goal", "5,0,1", "--out", "{d}/t.csv"}, "p.pcd"));
  cases.push_back(refusal(
      "earlier", "an_octomap_of_garbage",
      [](const fs::path& d) { write_file(d / "m.bt", "# Octomap OcTree binary file\ngarbage"); },
      {"world", "{d}/s.yaml", "--set", "world.source=octomap", "--set", "world.octomap_file={d}/m.bt", "--dump",
       "{d}/w.yaml"},
      "m.bt"));
  cases.push_back(refusal(
      "earlier", "a_pattern_row_out_of_range",
      [](const fs::path& d) { write_file(d / "p.csv", "Time/s,Azimuth/deg,Zenith/deg\n0,10,200\n"); },
      {"lidar", "{d}/s.yaml", "--set", "lidar.pattern.type=csv", "--set", "lidar.pattern.csv_file={d}/p.csv", "--out",
       "{d}/f.pcd"},
      "p.csv:2: zenith 200 deg outside [0, 180]"));
  return cases;
}

/// A damaged journal: the campaign resumes, re-runs what the journal cannot prove, and exits 0.
std::vector<Case> journal_cases() {
  std::vector<Case> cases;
  // The fixture's journal: its fingerprint and two records (trials 0 and 1).
  auto journal_lines = [] {
    std::vector<std::string> lines;
    std::istringstream in(read_file(campaign_fixture() / "out" / "journal.tsv"));
    for (std::string l; std::getline(in, l);) lines.push_back(l);
    return lines;
  };
  const std::vector<std::pair<std::string, std::function<std::string(std::vector<std::string>)>>> damage = {
      {"a_flipped_bit",
       [](std::vector<std::string> l) {
         l[1][l[1].size() / 2] ^= 0x04;
         return l[0] + "\n" + l[1] + "\n";
       }},
      {"an_index_out_of_range",
       [](std::vector<std::string> l) {  // index 99 with the line's own checksum: caught by the checksum
         l[1].replace(2, 1, "99");
         return l[0] + "\n" + l[1] + "\n";
       }},
      {"binary_garbage",
       [](std::vector<std::string> l) { return l[0] + "\n" + std::string("\x00\xff\x01R\tEND\n", 9); }},
      {"an_overlong_line", [](std::vector<std::string> l) { return l[0] + "\n" + std::string(100000, 'R') + "\n"; }},
      {"a_repeated_record", [](std::vector<std::string> l) { return l[0] + "\n" + l[1] + "\n" + l[1] + "\n"; }},
      {"a_torn_last_line", [](std::vector<std::string> l) { return l[0] + "\n" + l[1].substr(0, 30); }},
  };
  for (const auto& [name, make] : damage) {
    Case k;
    k.klass = "journal";
    k.name = "journal_" + name;
    const auto f = make;
    k.setup = [f, journal_lines](const fs::path& d) {
      base_files(d);
      write_file(d / "c.yaml", kCampaign);
      // The fixture's campaign, resumed here: the same campaign file and base, so the same fingerprint.
      fs::copy_file(campaign_fixture() / "c.yaml", d / "c.yaml", fs::copy_options::overwrite_existing);
      write_file(d / "o" / "journal.tsv", f(journal_lines()));
    };
    k.args = {"campaign", "{d}/c.yaml", "--out", "{d}/o"};
    k.exit_status = 0;
    k.message = name == "a_repeated_record" ? "1 journal line discarded (1 duplicate)" : "journal line";
    k.time_limit_s = 60.0;
    // The resume also keeps the configuration it runs in o/base_resolved.yaml (docs/campaign.md).
    k.may_change = {"o/journal.tsv", "o/campaign.h5", "o/campaign.lock", "o/base_resolved.yaml"};
    k.check = [](const fs::path& d, const std::string& out, const std::string&) {
      EXPECT_NE(out.find("\"finished\":2"), std::string::npos) << out;
      EXPECT_TRUE(fs::exists(d / "o" / "campaign.h5"));
    };
    cases.push_back(std::move(k));
  }
  return cases;
}

std::vector<Case> all_cases() {
  std::vector<Case> all;
  for (auto&& group : {output_cases(), name_cases(), campaign_output_cases(), input_cases(), bomb_cases(),
                       strict_cases(), earlier_cases(), journal_cases()})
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
