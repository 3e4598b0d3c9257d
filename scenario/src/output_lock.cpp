// One writer per output: the lock file beside the target (OutputLock), and the folders created
// above an output that are removed again when the output is refused (CreatedFolders).

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <string>
#include <thread>

#include "irk/errors.hpp"
#include "irk/scenario/output.hpp"
#include "output_files.hpp"

namespace irk {

namespace fs = std::filesystem;

namespace {

constexpr const char* kLockStart = "irk lock: pid ";
constexpr const char* kUnmarkedLine = "\nunmarked: ";
constexpr off_t kLockMaxBytes = 4096;

std::string readAll(int fd) {
  std::string text(static_cast<std::size_t>(kLockMaxBytes), '\0');
  const ssize_t n = ::pread(fd, text.data(), text.size(), 0);
  text.resize(n > 0 ? static_cast<std::size_t>(n) : 0);
  return text;
}

// An irk lock file starts "irk lock: pid N ..." from the moment it has its name.
bool isLockText(const std::string& text) { return text.rfind(kLockStart, 0) == 0; }

// The pid in a lock file's text, or 0.
long lockHolder(const std::string& text) {
  if (text.rfind(kLockStart, 0) != 0) return 0;
  return std::strtol(text.c_str() + std::strlen(kLockStart), nullptr, 10);
}

bool sameFile(const struct stat& a, const struct stat& b) { return a.st_dev == b.st_dev && a.st_ino == b.st_ino; }

// The holder writes its pid just after it takes the lock: wait a moment for it (the holder may
// also be an irk between its flock and its write, on a file system without O_TMPFILE).
long waitForHolder(int fd) {
  for (int k = 0; k < 100; ++k) {
    if (const long pid = lockHolder(readAll(fd))) return pid;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return 0;
}

// Removes the folders, innermost first, each only when empty.
void removeEmpty(std::vector<fs::path>& folders) {
  for (auto it = folders.rbegin(); it != folders.rend(); ++it) ::rmdir(it->c_str());
  folders.clear();
}

// A new lock file at `path`, locked and holding `text` before it has its name: made unnamed in its
// folder, then linked there. -1 with errno EEXIST when a file has the name already; -1 with errno
// EOPNOTSUPP when the file system cannot (no O_TMPFILE, or no /proc to link it by).
int createWhole(const fs::path& path, const std::string& text) {
  const int fd = ::open(path.parent_path().c_str(), O_TMPFILE | O_RDWR | O_CLOEXEC, 0644);
  if (fd < 0) {
    if (errno == EOPNOTSUPP || errno == EISDIR || errno == EINVAL) errno = EOPNOTSUPP;
    return -1;
  }
  const std::string self = "/proc/self/fd/" + std::to_string(fd);
  if (!detail::overwrite(fd, text) || ::flock(fd, LOCK_EX | LOCK_NB) != 0 ||
      ::linkat(AT_FDCWD, self.c_str(), AT_FDCWD, path.c_str(), AT_SYMLINK_FOLLOW) != 0) {
    const int error = errno;
    ::close(fd);
    errno = error == EEXIST ? EEXIST : error == ENOENT ? EOPNOTSUPP : error;
    return -1;
  }
  return fd;
}

// Without O_TMPFILE: made empty, then locked and written. A run killed in between leaves an empty
// file, which the next irk refuses as not irk's (it cannot tell it from a user's).
int createThenWrite(const fs::path& path, const std::string& text) {
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0) return -1;
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0 || !detail::overwrite(fd, text)) {
    const int error = errno;
    ::unlink(path.c_str());
    ::close(fd);
    errno = error == EWOULDBLOCK ? EEXIST : error;  // another irk opened it at once: its lock
    return -1;
  }
  return fd;
}

}  // namespace

OutputLock::OutputLock(const fs::path& target, const std::string& said, const std::string& command)
    : target_(target), command_(command) {
  const fs::path folder = target.parent_path();
  path_ = folder / detail::siblingName(target.filename().string(), ".", ".irk-lock", detail::nameMax(folder));
  const std::string not_ours = said + ": " + path_.string() + " exists and is not irk's lock file: move it away";
  const std::string text = std::string(kLockStart) + std::to_string(::getpid()) + ", irk " + command + " writing " +
                           target.filename().string() + "\n";
  for (int attempt = 0;; ++attempt) {
    int fd = createWhole(path_, text);
    if (fd < 0 && errno == EOPNOTSUPP) fd = createThenWrite(path_, text);
    if (fd >= 0) {
      fd_ = fd;
      return;
    }
    if (errno != EEXIST) detail::systemFail("cannot create the lock file", path_, errno);
    fd = ::open(path_.c_str(), O_RDWR | O_NOFOLLOW | O_CLOEXEC | O_NONBLOCK);
    if (fd < 0) {
      if (errno == ENOENT && attempt < 100) continue;  // removed between the two opens: again
      if (errno == ELOOP || errno == EISDIR || errno == ENXIO) throw InputError(not_ours);
      detail::systemFail("cannot open the lock file", path_, errno);
    }
    struct stat opened {};
    if (::fstat(fd, &opened) != 0 || !S_ISREG(opened.st_mode) || opened.st_size > kLockMaxBytes) {
      ::close(fd);
      throw InputError(not_ours);
    }
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int error = errno;
      if (error != EWOULDBLOCK) {
        ::close(fd);
        detail::systemFail("cannot lock", path_, error);
      }
      const long pid = waitForHolder(fd);
      ::close(fd);
      throw InputError(said + ": another irk is writing there (pid " + (pid > 0 ? std::to_string(pid) : "unknown") +
                       "): wait for it to end, or choose another output");
    }
    // The holder before us removes the file as it ends: locked, the path must still name it.
    struct stat now {};
    if (::stat(path_.c_str(), &now) != 0 || !sameFile(now, opened)) {
      ::close(fd);
      if (attempt < 100) continue;
      detail::systemFail("cannot lock (the lock file keeps changing)", path_, EAGAIN);
    }
    // A killed irk's: taken over, with what it said of the target.
    const std::string left = readAll(fd);
    if (!isLockText(left)) {
      ::close(fd);
      throw InputError(not_ours);
    }
    fd_ = fd;
    unmarked_ = left.find(kUnmarkedLine) != std::string::npos;
    try {
      writeText();
    } catch (...) {
      ::close(fd_);
      throw;
    }
    return;
  }
}

void OutputLock::writeText() {
  const std::string name = target_.filename().string();
  std::string text = std::string(kLockStart) + std::to_string(::getpid()) + ", irk " + command_ + " writing " + name;
  if (unmarked_) {
    text += std::string(kUnmarkedLine) + name +
            " may be without irk's marks (being made, moved or removed): the next irk takes over what is left there";
  }
  text += "\n";
  if (!detail::overwrite(fd_, text)) detail::systemFail("cannot write the lock file", path_, errno);
}

void OutputLock::setUnmarked(bool unmarked) {
  if (unmarked == unmarked_) return;
  unmarked_ = unmarked;
  writeText();
}

OutputLock::~OutputLock() {
  if (fd_ < 0) return;
  // Kept for the next irk while it says the target there may lack its marks.
  std::error_code ec;
  const bool keep = unmarked_ && fs::exists(fs::symlink_status(target_, ec));
  // Removed while still locked; whoever opened it meanwhile finds the path gone and tries again.
  struct stat held {}, now {};
  if (!keep && ::fstat(fd_, &held) == 0 && ::stat(path_.c_str(), &now) == 0 && sameFile(held, now)) {
    ::unlink(path_.c_str());
  }
  ::close(fd_);
}

void CreatedFolders::make(const fs::path& folder) {
  std::vector<fs::path> missing;
  std::error_code ec;
  for (fs::path p = folder; !p.empty() && !fs::exists(fs::symlink_status(p, ec)); p = p.parent_path()) {
    missing.push_back(p);
    if (p == p.parent_path()) break;
  }
  for (auto it = missing.rbegin(); it != missing.rend(); ++it) {
    if (::mkdir(it->c_str(), 0777) == 0) {
      created_.push_back(*it);
    } else if (errno != EEXIST) {
      const int error = errno;
      detail::systemFail("cannot create the folder", *it, error);
    }
  }
}

CreatedFolders::~CreatedFolders() { removeEmpty(created_); }

}  // namespace irk
