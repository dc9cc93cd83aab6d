#pragma once
// SHA-256 (FIPS 180-4) of a file's content: the provenance of code conisim did not build (a
// plugin library, a Python module) recorded beside every result it produced.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace conisim {

/// Lower-case hex digest of `data`.
std::string sha256_hex(std::string_view data);
/// Lower-case hex digest of a file's bytes; throws InputError naming the file if it cannot be read.
std::string sha256_file(const std::filesystem::path& file);

}  // namespace conisim
