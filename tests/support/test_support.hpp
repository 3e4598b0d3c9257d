#pragma once
// Helpers shared by the test suite.

#include <gtest/gtest.h>

#include <unistd.h>

#include <Eigen/Core>
#include <filesystem>
#include <fstream>
#include <string>

namespace irk::test {

/// Checks that a and b have the same shape and agree to `tol` (max absolute difference), and that
/// neither holds NaN or Inf. Prints both and the worst entry otherwise.
::testing::AssertionResult CompareMatrices(const Eigen::Ref<const Eigen::MatrixXd>& a,
                                           const Eigen::Ref<const Eigen::MatrixXd>& b, double tol);

/// The ../shared folder (real robots and point clouds), from IRK_SHARED_DIR in the environment or
/// the build's default; empty when absent.
std::string sharedDir();

/// The repository's top folder.
std::string projectDir();

/// Heap allocations counted on this thread between beginCounting() and endCounting(). Not
/// available in sanitizer builds (the sanitizers own malloc).
bool allocationCountingAvailable();
void beginCountingAllocations();
long endCountingAllocations();

/// A fresh folder in the temporary folder, named by `prefix` and the process, removed with all it
/// holds when the object goes.
class TempFolder {
 public:
  explicit TempFolder(const std::string& prefix)
      : path_(std::filesystem::temp_directory_path() / (prefix + "_" + std::to_string(::getpid()))) {
    std::filesystem::create_directories(path_);
  }
  ~TempFolder() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempFolder(const TempFolder&) = delete;
  TempFolder& operator=(const TempFolder&) = delete;
  /// Writes `bytes` to the file `name` in the folder; returns its path.
  std::string write(const std::string& name, const std::string& bytes) const {
    std::ofstream(path_ / name, std::ios::binary) << bytes;
    return path(name);
  }
  std::string path(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

}  // namespace irk::test

/// Skips an allocation test where allocations cannot be counted (sanitizer builds).
#define IRK_REQUIRE_ALLOCATION_COUNTER()                                                      \
  do {                                                                                        \
    if (!::irk::test::allocationCountingAvailable()) {                                        \
      GTEST_SKIP() << "allocation counting is off in sanitizer builds (they interpose malloc)"; \
    }                                                                                         \
  } while (0)

/// Skips the test with a clear message when ../shared is absent.
#define IRK_REQUIRE_SHARED()                                                              \
  do {                                                                                    \
    if (::irk::test::sharedDir().empty()) {                                               \
      GTEST_SKIP() << "the shared data folder (../shared, or IRK_SHARED_DIR) is absent: " \
                      "real-robot checks skipped";                                        \
    }                                                                                     \
  } while (0)

/// At the end of a test that loops over the robots or scenarios of ../shared as well as the
/// project's: when ../shared is absent the project's checks have run, and the test is marked
/// skipped naming what was not checked, so that ctest shows a skip rather than a pass.
#define IRK_SKIPPED_WITHOUT_SHARED(what)                                                     \
  do {                                                                                       \
    if (::irk::test::sharedDir().empty()) {                                                  \
      GTEST_SKIP() << "the shared data folder (../shared, or IRK_SHARED_DIR) is absent: "    \
                   << what << " not checked (the project's were)";                           \
    }                                                                                        \
  } while (0)
