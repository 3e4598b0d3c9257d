#include "campaign.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "irk/errors.hpp"

namespace irk::apps {

namespace {

namespace fs = std::filesystem;

// The folder holding the package irk: the installed one beside this irk (PREFIX/bin/irk ->
// PREFIX/IRK_PYTHON_SITE_DIR/irk), else the build tree's.
fs::path packageFolder() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
#ifdef IRK_PYTHON_SITE_DIR
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / IRK_PYTHON_SITE_DIR;
    if (fs::exists(installed / "irk" / "campaign" / "__main__.py", ec)) return installed;
  }
#endif
#ifdef IRK_PYTHON_BUILD_DIR
  if (fs::exists(fs::path(IRK_PYTHON_BUILD_DIR) / "irk" / "campaign" / "__main__.py", ec)) return IRK_PYTHON_BUILD_DIR;
#endif
  throw InputError("campaign: the Python package irk.campaign is not found beside this irk (build the target "
                   "irk_python, or install irk with its Python module)");
}

}  // namespace

void runCampaign(const std::vector<std::string>& args) {
#ifndef IRK_PYTHON_EXECUTABLE
  (void)args;
  throw InputError("campaign: this irk was built without its Python module (it needs python3-dev, pybind11-dev, "
                   "python3-numpy; the campaign also python3-distributed)");
#else
  const std::string folder = packageFolder().string();
  const char* before = std::getenv("PYTHONPATH");
  const std::string path = before && *before ? folder + ":" + before : folder;
  ::setenv("PYTHONPATH", path.c_str(), 1);
  std::vector<std::string> words = {IRK_PYTHON_EXECUTABLE, "-m", "irk.campaign"};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  ::execv(argv[0], argv.data());
  throw InputError(std::string("campaign: cannot run ") + IRK_PYTHON_EXECUTABLE + " (" + std::strerror(errno) + ")");
#endif
}

}  // namespace irk::apps
