#include "conisim/io/output_file.hpp"

#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "../support/small_disk.hpp"
#include "conisim/core/fields.hpp"

namespace conisim::io {
namespace {

namespace fs = std::filesystem;

class OutputFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("conisim_output_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  static std::string read(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  /// The names in `dir` (temporary files included).
  static std::vector<std::string> names(const fs::path& dir) {
    std::vector<std::string> n;
    for (const auto& e : fs::directory_iterator(dir)) n.push_back(e.path().filename().string());
    std::sort(n.begin(), n.end());
    return n;
  }
  /// The InputError message of check_output_file (empty when it accepts).
  static std::string refusal(const fs::path& out, const std::vector<fs::path>& inputs = {}) {
    try {
      check_output_file(out, inputs);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
  fs::path dir_;
};

TEST_F(OutputFile, AWriteLeavesExactlyTheTargetWithItsBytes) {
  const std::string bytes("a\0b\nc", 5);
  write_file_atomically(dir_ / "out.bin", bytes);
  EXPECT_EQ(read(dir_ / "out.bin"), bytes);
  write_file_atomically(dir_ / "out.bin", [](std::ostream& o) { o << "second"; });  // replaced whole
  EXPECT_EQ(read(dir_ / "out.bin"), "second");
  EXPECT_EQ(names(dir_), std::vector<std::string>{"out.bin"});
}

TEST_F(OutputFile, AStreamErrorInsideTheWriterIsAWriteErrorAndWritesNothing) {
  std::ofstream(dir_ / "keep.txt") << "old";
  EXPECT_THROW(write_file_atomically(dir_ / "keep.txt", [](std::ostream& o) { o.setstate(std::ios::badbit); }),
               WriteError);
  EXPECT_EQ(read(dir_ / "keep.txt"), "old");
  EXPECT_EQ(names(dir_), std::vector<std::string>{"keep.txt"});
}

TEST_F(OutputFile, AMissingDirectoryIsAWriteErrorNamingThePathAndTheReason) {
  try {
    write_file_atomically(dir_ / "no_such_dir" / "x.txt", "x");
    FAIL() << "no error";
  } catch (const WriteError& e) {
    EXPECT_NE(std::string(e.what()).find((dir_ / "no_such_dir" / "x.txt").string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(std::strerror(ENOENT)), std::string::npos) << e.what();
  }
}

// A full disk: exit-1 error with the system's reason, the old target untouched, no temporary file.
TEST_F(OutputFile, AFullDiskLeavesTheTargetUntouchedAndNoTemporaryFile) {
  const test::SmallDisk disk(64 * 1024, "full");
  if (!disk.mounted()) GTEST_SKIP() << disk.why_not();
  std::ofstream(disk.dir() / "target.txt") << "old content";
  disk.fill();
  try {
    write_file_atomically(disk.dir() / "target.txt", std::string(200 * 1024, 'n'));
    FAIL() << "no error on a full disk";
  } catch (const WriteError& e) {
    EXPECT_NE(std::string(e.what()).find(std::strerror(ENOSPC)), std::string::npos) << e.what();
  }
  EXPECT_EQ(read(disk.dir() / "target.txt"), "old content");
  EXPECT_EQ(names(disk.dir()), (std::vector<std::string>{"fill", "target.txt"}));
}

TEST_F(OutputFile, ANonRegularTargetIsRefused) {
  fs::create_directories(dir_ / "a_dir");
  ASSERT_EQ(::mkfifo((dir_ / "a_fifo").c_str(), 0644), 0);
  std::ofstream(dir_ / "real.txt") << "x";
  fs::create_symlink(dir_ / "real.txt", dir_ / "a_link");
  const int sock = ::socket(AF_UNIX, SOCK_STREAM, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  const std::string sock_path = (dir_ / "a_sock").string();
  ASSERT_LT(sock_path.size(), sizeof addr.sun_path);
  std::strncpy(addr.sun_path, sock_path.c_str(), sizeof addr.sun_path - 1);
  ASSERT_EQ(::bind(sock, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  EXPECT_NE(refusal(dir_ / "a_dir").find("is a directory"), std::string::npos);
  EXPECT_NE(refusal(dir_ / "a_fifo").find("is a FIFO"), std::string::npos);
  EXPECT_NE(refusal(dir_ / "a_link").find("is a symbolic link"), std::string::npos);
  EXPECT_NE(refusal(dir_ / "a_sock").find("is a socket"), std::string::npos);
  EXPECT_NE(refusal("/dev/null").find("is a character device"), std::string::npos);
  ::close(sock);
  // The checks come first: write_file_atomically itself never renames over one either.
  EXPECT_THROW(write_file_atomically(dir_ / "a_fifo", "x"), WriteError);
  struct stat st {};
  ASSERT_EQ(::lstat((dir_ / "a_fifo").c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
  EXPECT_EQ(refusal(dir_ / "real.txt"), "");  // a regular file is replaced
  EXPECT_EQ(refusal(dir_ / "new.txt"), "");   // a new name in a writable directory
}

TEST_F(OutputFile, AnInputIsNeverAnOutputHoweverItIsSpelled) {
  fs::create_directories(dir_ / "sub");
  std::ofstream(dir_ / "in.yaml") << "x";
  fs::create_hard_link(dir_ / "in.yaml", dir_ / "sub" / "hard.yaml");
  const std::vector<fs::path> inputs = {dir_ / "in.yaml"};
  EXPECT_NE(refusal(dir_ / "in.yaml", inputs).find("is the input"), std::string::npos);
  EXPECT_NE(refusal(dir_ / "sub" / ".." / "in.yaml", inputs).find("is the input"), std::string::npos);
  EXPECT_NE(refusal(dir_ / "sub" / "hard.yaml", inputs).find("is the input"), std::string::npos);
  EXPECT_EQ(refusal(dir_ / "other.yaml", inputs), "");
}

TEST_F(OutputFile, AMissingOrUnusableDirectoryIsRefused) {
  std::ofstream(dir_ / "file") << "x";
  EXPECT_NE(refusal(dir_ / "none" / "out.h5").find("does not exist"), std::string::npos);
  EXPECT_NE(refusal(dir_ / "file" / "out.h5"), "");  // a path through a regular file
  EXPECT_NE(refusal(""), "");
  EXPECT_THROW(check_output_directory(dir_ / "file"), InputError);
  EXPECT_THROW(check_output_directory(dir_ / "none" / "deeper"), InputError);
  EXPECT_NO_THROW(check_output_directory(dir_ / "new_campaign"));
  EXPECT_NO_THROW(check_output_directory(dir_));
}

TEST_F(OutputFile, ANameFromAFileMayOnlyNameAFileInTheOutputDirectory) {
  for (const char* bad : {"", ".", "..", "../x", "a/b", "/etc/passwd"})
    EXPECT_THROW(check_file_name(bad, "scenario name"), InputError) << bad;
  EXPECT_THROW(check_file_name(std::string("a\0b", 3), "scenario name"), InputError);
  for (const char* good : {"default", "leader_following-sparse.v2", "..x", "a b"})
    EXPECT_NO_THROW(check_file_name(good, "scenario name")) << good;
}

}  // namespace
}  // namespace conisim::io
