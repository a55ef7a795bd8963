// A per-process scratch directory for tests that write files: created on first use, removed with
// everything in it when the test program exits (also when a test fails half-way).
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace spart::test {

inline const std::filesystem::path& scratch_dir() {
  struct Directory {
    std::filesystem::path path =
        std::filesystem::temp_directory_path() / ("spart_test_" + std::to_string(::getpid()));
    Directory() { std::filesystem::create_directories(path); }
    ~Directory() {
      std::error_code ignored;
      std::filesystem::remove_all(path, ignored);
    }
  };
  static const Directory directory;
  return directory.path;
}

}  // namespace spart::test
