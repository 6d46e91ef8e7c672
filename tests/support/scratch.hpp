// Test helpers for file-based tests: a scratch folder and the message of a thrown Error.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "kinsweep/core/error.hpp"

namespace kinsweep::testing {

/// A scratch folder for one test, removed at the end. The process id keeps it
/// apart from the same test's folder in another build's run, and from tests of
/// the same file that ctest runs side by side.
struct TempDir {
  std::filesystem::path path;
  explicit TempDir(const std::string& name)
      : path(std::filesystem::temp_directory_path() /
             ("kinsweep_test_" + name + "_" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~TempDir() { std::filesystem::remove_all(path); }
  /// Writes `text` to path/rel (creating folders); returns the file's path.
  std::string write(const std::string& rel, const std::string& text) const {
    const std::filesystem::path p = path / rel;
    std::filesystem::create_directories(p.parent_path());
    std::ofstream(p) << text;
    return p.string();
  }
};

/// The message of the Error `f` throws; fails the test when it throws nothing.
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no kinsweep::Error thrown";
  return "";
}

}  // namespace kinsweep::testing
