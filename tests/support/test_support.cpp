#include "test_support.hpp"

#include <cmath>
#include <cstdlib>
#include <sstream>

namespace irk::test {

::testing::AssertionResult CompareMatrices(const Eigen::Ref<const Eigen::MatrixXd>& a,
                                           const Eigen::Ref<const Eigen::MatrixXd>& b, double tol) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) {
    return ::testing::AssertionFailure() << "shapes differ: " << a.rows() << "x" << a.cols()
                                         << " vs " << b.rows() << "x" << b.cols();
  }
  if (!a.allFinite() || !b.allFinite()) {
    return ::testing::AssertionFailure() << "non-finite entries:\n" << a << "\nvs\n" << b;
  }
  double worst = 0.0;
  Eigen::Index wr = 0, wc = 0;
  for (Eigen::Index c = 0; c < a.cols(); ++c) {
    for (Eigen::Index r = 0; r < a.rows(); ++r) {
      const double d = std::abs(a(r, c) - b(r, c));
      if (d > worst) {
        worst = d;
        wr = r;
        wc = c;
      }
    }
  }
  if (worst > tol) {
    return ::testing::AssertionFailure()
           << "max difference " << worst << " at (" << wr << "," << wc << ") exceeds " << tol
           << ":\n"
           << a << "\nvs\n"
           << b;
  }
  return ::testing::AssertionSuccess();
}

std::string sharedDir() {
  namespace fs = std::filesystem;
  const char* env = std::getenv("IRK_SHARED_DIR");
  const std::string dir = env && *env ? env : IRK_SHARED_DIR_DEFAULT;
  std::error_code ec;
  if (!fs::is_directory(fs::path(dir) / "robots", ec)) return {};
  return fs::absolute(dir).lexically_normal().string();
}

std::string projectDir() { return IRK_PROJECT_DIR; }

}  // namespace irk::test
