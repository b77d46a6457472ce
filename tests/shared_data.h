#pragma once
// The shared real meshes live outside the repository (../shared/data). Tests
// on them skip where the data is absent, loudly, and fail in CI, where it is
// always there: a CI run whose shared-mesh tests all skipped would be green
// with none of them run.
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>

namespace hquad::testing_util {

/// True when the environment says this is a CI run (CI set to anything but
/// empty, "0" or "false"; .ci/run exports CI=true).
inline bool running_in_ci() {
  const char* ci = std::getenv("CI");
  return ci && *ci && std::strcmp(ci, "0") != 0 && std::strcmp(ci, "false") != 0;
}

/// `relative` under the shared data directory: $HQUAD_SHARED_DIR/data when
/// that is set in the environment, else the build's HQUAD_SHARED_DIR/data.
inline std::filesystem::path shared_data(const std::string& relative) {
  const char* env = std::getenv("HQUAD_SHARED_DIR");
  return std::filesystem::path(env && *env ? env : HQUAD_SHARED_DIR) / "data" / relative;
}

inline std::string missing_shared_data_message(const std::filesystem::path& p) {
  return "SHARED DATA MISSING: " + p.string() +
         " does not exist; the tests on the shared real meshes did not run (in CI this is a failure)";
}

}  // namespace hquad::testing_util

/// In a test body: skips the test (with a banner on stderr) when `where` does
/// not exist, or fails it when running in CI.
#define HQUAD_REQUIRE_SHARED_DATA(where)                                                               \
  do {                                                                                                \
    const std::filesystem::path hquad_required_ = (where);                                             \
    if (!std::filesystem::exists(hquad_required_)) {                                                  \
      const std::string hquad_msg_ = ::hquad::testing_util::missing_shared_data_message(hquad_required_); \
      if (::hquad::testing_util::running_in_ci()) GTEST_FAIL() << hquad_msg_;                         \
      std::cerr << "\n*** " << hquad_msg_ << " ***\n\n";                                              \
      GTEST_SKIP() << hquad_msg_;                                                                     \
    }                                                                                                 \
  } while (0)
