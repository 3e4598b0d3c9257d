#include "mujoco_scene.hpp"

#include "irk/errors.hpp"

namespace irk {
namespace {

constexpr int kErrorSize = 1000;

// MuJoCo's default error handler prints, waits for Enter and exits the process; irk's errors are
// exceptions (x86_64 and aarch64 builds of MuJoCo carry unwind tables, so one passes through it).
[[noreturn]] void throwMujocoError(const char* message) {
  throw InputError(std::string("MuJoCo: ") + message);
}

// MuJoCo's default warning handler prints to stdout and appends to MUJOCO_LOG.TXT in the working
// directory; irk reads the warnings it cares for from mjData's counters (a full contact buffer:
// ClearanceProbe), so none is printed and no file is written.
void ignoreMujocoWarning(const char*) {}

void installErrorHandler() {
  static const bool installed = [] {
    mju_user_error = throwMujocoError;
    mju_user_warning = ignoreMujocoWarning;
    return true;
  }();
  (void)installed;
}

class Vfs {
 public:
  Vfs() : vfs_(new mjVFS) {
    installErrorHandler();
    mj_defaultVFS(vfs_.get());
  }
  ~Vfs() { mj_deleteVFS(vfs_.get()); }
  Vfs(const Vfs&) = delete;
  Vfs& operator=(const Vfs&) = delete;

  void add(const std::string& name, const std::string& contents, const std::string& origin) {
    if (contents.empty()) throw InputError(origin + ": the file '" + name + "' it names is empty");
    if (mj_makeEmptyFileVFS(vfs_.get(), name.c_str(), static_cast<int>(contents.size())) != 0)
      throw InputError(origin + ": MuJoCo's in-memory file system refused '" + name +
                       "' (a repeated name, or more than mjMAXVFS files)");
    const int i = mj_findFileVFS(vfs_.get(), name.c_str());
    std::copy(contents.begin(), contents.end(), static_cast<char*>(vfs_->filedata[i]));
  }
  const mjVFS* get() const { return vfs_.get(); }

 private:
  std::unique_ptr<mjVFS> vfs_;  // large (mjMAXVFS entries): on the heap
};

MujocoScene withData(mjModel* m, const char* error, const std::string& origin) {
  if (m == nullptr) {
    std::string message = error;  // "XML Error: …\nElement 'geom', line 1": one line
    for (char& c : message)
      if (c == '\n') c = ' ';
    while (!message.empty() && message.back() == ' ') message.pop_back();
    throw InputError(origin + ": MuJoCo does not compile it: " + message);
  }
  MujocoScene scene;
  scene.model.reset(m);
  scene.data.reset(mj_makeData(m));
  if (!scene.data) throw InputError(origin + ": MuJoCo could not allocate its data");
  return scene;
}

}  // namespace

MujocoScene MujocoScene::fromXml(const std::string& xml, const std::vector<MemoryFile>& files,
                                 const std::string& origin) {
  Vfs vfs;
  const std::string main_name = "irk_model.xml";
  vfs.add(main_name, xml, origin);
  for (const auto& [name, contents] : files) vfs.add(name, contents, origin);
  char error[kErrorSize] = "";
  mjModel* m = mj_loadXML(main_name.c_str(), vfs.get(), error, kErrorSize);
  return withData(m, error, origin);
}

MujocoScene MujocoScene::fromFile(const std::string& path) {
  installErrorHandler();
  char error[kErrorSize] = "";
  mjModel* m = mj_loadXML(path.c_str(), nullptr, error, kErrorSize);
  return withData(m, error, path);
}

}  // namespace irk
