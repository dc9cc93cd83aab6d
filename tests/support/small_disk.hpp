#pragma once
// A small tmpfs for disk-full tests: mounted when the tests run as root (and the system lets them
// mount), unmounted at the end. Tests that need it skip themselves, reported as skipped, otherwise.
#include <sys/mount.h>
#include <unistd.h>

#include <filesystem>
#include <string>

namespace conisim::test {

class SmallDisk {
 public:
  /// A tmpfs of `bytes` at a fresh directory under the system's temporary directory.
  explicit SmallDisk(std::size_t bytes, const std::string& name) {
    dir_ = std::filesystem::temp_directory_path() / ("conisim_disk_" + std::to_string(::getpid()) + "_" + name);
    std::filesystem::create_directories(dir_);
    if (::geteuid() != 0) {
      why_ = "not root: no tmpfs can be mounted";
      return;
    }
    const std::string options = "size=" + std::to_string(bytes) + ",mode=0777";
    if (::mount("tmpfs", dir_.c_str(), "tmpfs", 0, options.c_str()) != 0) {
      why_ = "mounting a tmpfs failed (a container without CAP_SYS_ADMIN?)";
      return;
    }
    mounted_ = true;
  }
  ~SmallDisk() {
    if (mounted_) ::umount2(dir_.c_str(), MNT_DETACH);
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  SmallDisk(const SmallDisk&) = delete;
  SmallDisk& operator=(const SmallDisk&) = delete;

  bool mounted() const { return mounted_; }
  const std::string& why_not() const { return why_; }
  const std::filesystem::path& dir() const { return dir_; }
  /// Fills the disk to its last byte (a file `fill`), so that any later write fails with ENOSPC.
  void fill() const {
    const std::string block(4096, 'x');
    FILE* f = std::fopen((dir_ / "fill").c_str(), "wb");
    if (!f) return;
    while (std::fwrite(block.data(), 1, block.size(), f) == block.size()) {
    }
    for (char c = 'x'; std::fwrite(&c, 1, 1, f) == 1;) {
    }
    std::fclose(f);
  }

 private:
  std::filesystem::path dir_;
  bool mounted_ = false;
  std::string why_;
};

}  // namespace conisim::test
