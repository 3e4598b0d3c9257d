#include "irk/scenario/output.hpp"

#include <fcntl.h>
#include <stdio.h>  // renameat2 (glibc >= 2.28)
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <functional>
#include <sstream>

#include "irk/errors.hpp"
#include "output_files.hpp"

namespace irk {

namespace fs = std::filesystem;

namespace {

std::string mib(std::uintmax_t bytes) {
  std::ostringstream s;
  s.precision(1);
  s << std::fixed << static_cast<double>(bytes) / (1024.0 * 1024.0) << " MiB";
  return s.str();
}

// Is `inner` equal to `outer` or below it (both normalised)?
bool within(const fs::path& inner, const fs::path& outer) {
  auto i = inner.begin();
  for (auto o = outer.begin(); o != outer.end(); ++o, ++i) {
    if (o->empty()) continue;  // a trailing separator
    if (i == inner.end() || *i != *o) return false;
  }
  return true;
}

// The nearest folder of `path` that exists (the path itself when it does).
fs::path existingAncestor(fs::path path) {
  std::error_code ec;
  while (!path.empty() && !fs::exists(path, ec)) {
    if (path == path.parent_path()) break;
    path = path.parent_path();
  }
  return path;
}

// Did irk write this folder? Its marker file's first line names an irk command.
bool irkWrote(const fs::path& folder) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec) || fs::is_symlink(folder, ec)) return false;
  return detail::firstLineIsIrks(folder / kOutputMarker, 1u << 20, false);
}

void writeMarker(const fs::path& folder, const std::string& command) {
  std::ofstream marker(folder / kOutputMarker);
  marker << "irk " << command << "\n"
         << "This folder is an unfinished result of irk; `irk " << command << " --force` may replace it.\n";
  std::ofstream incomplete(folder / kIncompleteMarker);
  incomplete << "irk " << command << " was interrupted or failed, or is still running: this folder is not a result.\n";
  marker.flush();
  incomplete.flush();
  if (!marker || !incomplete) detail::systemFail("cannot write", folder, errno);
}

// A name longer than the file system takes is refused.
void checkNameFits(const std::string& name, std::size_t limit, const std::string& said) {
  if (name.size() > limit) {
    throw InputError(said + ": the name is " + std::to_string(name.size()) + " bytes long, over the file system's " +
                     std::to_string(limit));
  }
}

// An existing folder of irk's, to be replaced or reused, must hold nothing but irk's files;
// `where` names it after `said` ("" for the target itself).
void checkOnlyIrkFiles(const fs::path& folder, const std::string& said, const std::string& where) {
  const std::string foreign = detail::firstForeignEntry(folder);
  if (foreign.empty()) return;
  throw InputError(said + ": " + where + "holds " + foreign +
                   ": irk replaces only a folder that holds nothing but its own files; move that out, or choose a new "
                   "folder");
}

// The folder above must be a writable folder (or not exist yet below one); returns the nearest
// existing ancestor.
fs::path checkWritableParent(const fs::path& target, const std::string& option) {
  const fs::path parent = target.parent_path();
  const fs::path existing = existingAncestor(parent);
  std::error_code ec;
  if (!fs::is_directory(existing, ec)) {
    throw InputError(option + " " + target.string() + ": " + existing.string() + " is a file, not a folder");
  }
  if (::access(existing.c_str(), W_OK | X_OK) != 0) {
    throw InputError(option + " " + target.string() + ": the folder " + existing.string() + " cannot be written (" +
                     std::strerror(errno) + ")");
  }
  return existing;
}

// The folder above must have room for what the output will hold.
void checkFreeSpace(const fs::path& existing, std::uintmax_t expected_bytes, const std::string& said) {
  struct statvfs fs_info {};
  if (::statvfs(existing.c_str(), &fs_info) != 0) return;
  const std::uintmax_t free_bytes = static_cast<std::uintmax_t>(fs_info.f_bavail) * fs_info.f_frsize;
  if (expected_bytes > free_bytes) {
    throw InputError(said + ": the output would take about " + mib(expected_bytes) + ", but " + existing.string() +
                     " has " + mib(free_bytes) + " free");
  }
}

// Is there a result at `target` to replace? Only irk's, with --force, holding only irk's files.
bool replacesTarget(const fs::path& target, bool force, const std::string& said) {
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(target, ec))) return false;
  if (!irkWrote(target)) {
    throw InputError(said + ": exists and was not written by irk (no " + std::string(kOutputMarker) +
                     " in it): irk replaces only its own results; choose a new folder");
  }
  if (!force) throw InputError(said + ": exists already, written by irk (use --force to replace it)");
  // An unfinished folder (another irk's NAME.partial, being written or deleted) is no result.
  if (fs::exists(fs::symlink_status(target / kIncompleteMarker, ec))) {
    throw InputError(said + ": holds INCOMPLETE: it is an unfinished folder of irk, which another irk may be writing; "
                     "irk replaces only complete results (give the name without .partial to reuse it)");
  }
  checkOnlyIrkFiles(target, said, "");
  return true;
}

// An earlier run's unfinished folder at `partial` is deleted, with --force, when it is irk's:
// its marker, INCOMPLETE (a complete result that is merely named so is left alone), and nothing
// but irk's files; or, when the lock file of its name says a killed irk was making, moving or
// removing it, whatever of irk's it holds, an empty folder included (else an empty folder is a
// user's).
void clearPartial(const fs::path& partial, bool force, const std::string& said, OutputLock& lock) {
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(partial, ec))) return;
  const bool unmarked = lock.unmarked();
  const bool only_marks = unmarked && detail::holdsOnlyMarks(partial);
  if (!only_marks && !irkWrote(partial)) {
    throw InputError(said + ": " + partial.string() + " exists and was not written by irk: move it away first");
  }
  if (!unmarked && !fs::is_regular_file(fs::symlink_status(partial / kIncompleteMarker, ec))) {
    throw InputError(said + ": " + partial.string() +
                     " is a complete result of irk (it has no INCOMPLETE), not an unfinished one: irk leaves it; "
                     "move it away or choose another name");
  }
  if (!force) {
    throw InputError(said + ": " + partial.string() +
                     " holds an incomplete result of an earlier run (use --force to reuse that folder)");
  }
  checkOnlyIrkFiles(partial, said, partial.string() + " ");
  lock.setUnmarked(true);
  if (!detail::removeOwnEntries(partial)) {
    throw InputError(said + ": " + partial.string() + " cannot be emptied of the earlier run's files (" +
                     detail::firstForeignEntry(partial) + ")");
  }
}

}  // namespace

namespace detail {

std::size_t nameMax(const fs::path& folder) {
  const long n = ::pathconf(folder.c_str(), _PC_NAME_MAX);
  return n > 0 ? static_cast<std::size_t>(n) : 255;
}

std::string siblingName(const std::string& name, const std::string& prefix, const std::string& suffix,
                        std::size_t limit) {
  std::string whole = prefix + name + suffix;
  if (whole.size() <= limit) return whole;
  char hash[24];
  std::snprintf(hash, sizeof hash, "-%016zx", std::hash<std::string>{}(name));
  const std::size_t room = limit - prefix.size() - suffix.size() - 17;
  return prefix + name.substr(0, room) + hash + suffix;
}

void systemFail(const std::string& what, const fs::path& path, int error) {
  throw InputError(path.string() + ": " + what + " (" + std::strerror(error) + ")");
}

}  // namespace detail

fs::path normalisedPath(const std::string& path) {
  std::string p = path;
  while (p.size() > 1 && p.back() == '/') p.pop_back();
  std::error_code ec;
  if (fs::is_symlink(fs::symlink_status(p, ec)) && !fs::exists(p, ec)) {
    throw InputError(p + ": is a symbolic link to nothing (" + fs::read_symlink(p, ec).string() + "): name a real path");
  }
  fs::path out = fs::weakly_canonical(fs::absolute(p), ec);
  if (ec) out = fs::absolute(p).lexically_normal();
  // weakly_canonical keeps a trailing separator of a path that does not exist.
  std::string s = out.string();
  while (s.size() > 1 && s.back() == '/') s.pop_back();
  return s;
}

void checkNotAnInput(const fs::path& output, const std::vector<std::string>& inputs, const std::string& option) {
  const std::string said = option + " " + output.string();
  std::error_code ec;
  const fs::path cwd = normalisedPath(fs::current_path(ec).string());
  if (within(cwd, output)) {
    throw InputError(said + ": is the current folder or one of its ancestors: choose a new folder for the output");
  }
  for (const std::string& input : inputs) {
    if (input.empty()) continue;
    const fs::path in = normalisedPath(input);
    if (in == output) throw InputError(said + ": is an input (" + input + "): choose another output");
    if (within(in, output)) throw InputError(said + ": holds an input (" + input + "): choose another output");
    if (within(output, in)) throw InputError(said + ": lies inside an input (" + input + "): choose another output");
  }
}

OutputFolder::OutputFolder(const std::string& requested, const std::string& command, bool force,
                           const std::vector<std::string>& inputs, std::uintmax_t expected_bytes)
    : command_(command) {
  if (requested.empty()) throw InputError("-o: expected an output folder, got an empty name");
  target_ = normalisedPath(requested);
  const std::string said = "-o " + target_.string();
  if (target_ == target_.root_path()) throw InputError(said + ": is the root folder: choose a new folder");
  checkNotAnInput(target_, inputs, "-o");
  const fs::path existing = checkWritableParent(target_, "-o");
  const std::string name = target_.filename().string();
  const std::size_t limit = detail::nameMax(existing);
  checkNameFits(name, limit, said);
  // NAME.partial, or for a name too long for the suffix a shortened one with a hash of the whole.
  partial_ = target_.parent_path() / detail::siblingName(name, "", ".partial", limit);
  checkFreeSpace(existing, expected_bytes, said);
  // From here to the end of commit(), one irk at a time (the folders above made for the lock file
  // are removed again when the output is refused).
  created_.make(target_.parent_path());
  lock_.emplace(target_, said, command_);
  partial_lock_.emplace(partial_, said, command_);
  replace_ = replacesTarget(target_, force, said);
  clearPartial(partial_, force, said, *partial_lock_);
  // From mkdir to its marks, the folder is without them: the lock file says so meanwhile.
  partial_lock_->setUnmarked(true);
  if (::mkdir(partial_.c_str(), 0777) != 0) detail::systemFail("cannot create the folder", partial_, errno);
  writeMarker(partial_, command_);
  partial_lock_->setUnmarked(false);
  created_.keep();
}
void OutputFolder::commit() {
  detail::writeManifest(partial_, command_);
  // From here the partial folder is a result without INCOMPLETE, then the old result being deleted.
  partial_lock_->setUnmarked(true);
  std::error_code ec;
  fs::remove(partial_ / kIncompleteMarker, ec);
  // The new result stays in the partial folder, saying so, when it cannot be moved into place.
  const auto kept = [&](const std::string& why) {
    std::ofstream(partial_ / kIncompleteMarker) << "irk " << command_ << ": the result could not be moved into place\n";
    partial_lock_->setUnmarked(false);
    return std::runtime_error(why + "; the result is kept in " + partial_.string());
  };
  if (replace_ && !fs::exists(fs::symlink_status(target_, ec))) replace_ = false;  // removed during the run
  if (!replace_) {
    // RENAME_NOREPLACE: never over something that appeared meanwhile.
    if (::renameat2(AT_FDCWD, partial_.c_str(), AT_FDCWD, target_.c_str(), RENAME_NOREPLACE) == 0) return;
    if (errno != EINVAL && errno != ENOSYS) {
      throw kept(partial_.string() + ": cannot be renamed to " + target_.string() + " (" + std::strerror(errno) + ")");
    }
    if (fs::exists(fs::symlink_status(target_, ec))) throw kept(target_.string() + " appeared during the run");
    fs::rename(partial_, target_);
    return;
  }
  // A file put into the old result during the run is not irk's to delete.
  const std::string foreign = detail::firstForeignEntry(target_);
  if (!foreign.empty()) throw kept(target_.string() + " gained " + foreign + " during the run, so irk leaves it");
  // Swap the new result and the old one in one step, then delete the old one's files.
  if (::renameat2(AT_FDCWD, partial_.c_str(), AT_FDCWD, target_.c_str(), RENAME_EXCHANGE) == 0) {
    std::ofstream(partial_ / kIncompleteMarker) << "irk " << command_ << ": the previous result, being deleted\n";
    detail::removeOwnEntries(partial_);
    return;
  }
  if (errno != EINVAL && errno != ENOSYS) {
    throw kept(partial_.string() + ": cannot be swapped with " + target_.string() + " (" + std::strerror(errno) + ")");
  }
  // A file system without exchange: the old result steps aside under a clear name first.
  const fs::path old = partial_.string() + ".old";
  if (fs::exists(fs::symlink_status(old, ec))) throw kept(old.string() + " is in the way of the old result");
  fs::rename(target_, old);
  fs::rename(partial_, target_);
  detail::removeOwnEntries(old);
}

OutputFile::OutputFile(const std::string& requested, const std::string& option, const std::string& marker, bool force,
                       const std::vector<std::string>& inputs)
    : marker_(marker) {
  if (requested.empty()) throw InputError(option + ": expected a file name, got an empty one");
  if (requested.back() == '/') throw InputError(option + " " + requested + ": expected a file name, got a folder");
  target_ = normalisedPath(requested);
  const std::string said = option + " " + target_.string();
  checkNotAnInput(target_, inputs, option);
  const fs::path folder = target_.parent_path();
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) throw InputError(said + ": the folder " + folder.string() + " does not exist");
  checkWritableParent(target_, option);
  const std::string name = target_.filename().string();
  const std::size_t limit = detail::nameMax(folder);
  checkNameFits(name, limit, said);
  lock_.emplace(target_, said, option);  // to the end of the command
  const fs::file_status status = fs::symlink_status(target_, ec);
  if (fs::exists(status)) {
    if (!detail::fileHasMarker(target_, marker_)) {
      throw InputError(said + ": exists and was not written by irk: irk replaces only its own files; choose another name");
    }
    if (!force) throw InputError(said + ": exists already, written by irk (use --force to replace it)");
    replace_ = true;
  }
  // Try the temporary file now, so that a long run never ends in "cannot write".
  temp_ = folder / detail::siblingName(name, ".", ".irk-" + std::to_string(::getpid()), limit);
  const int fd = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0666);
  if (fd < 0) detail::systemFail("cannot write in this folder", folder, errno);
  ::close(fd);
  ::unlink(temp_.c_str());
}

void OutputFile::write(const std::string& contents) const {
  const fs::path& temp = temp_;
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0666);
  if (fd < 0) detail::systemFail("cannot write", temp, errno);
  std::size_t done = 0;
  while (done < contents.size()) {
    const ssize_t n = ::write(fd, contents.data() + done, contents.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int error = errno;
      ::close(fd);
      ::unlink(temp.c_str());
      detail::systemFail("cannot write", target_, error);
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    const int error = errno;
    ::unlink(temp.c_str());
    detail::systemFail("cannot write", target_, error);
  }
  // A file that appeared, or became a user's, since the checks is left as it is (the result kept).
  const auto kept = [&](const std::string& why) {
    return std::runtime_error(target_.string() + " " + why + ", so irk leaves it; the result is kept in " + temp.string());
  };
  std::error_code ec;
  if (replace_ && !detail::fileHasMarker(target_, marker_) && fs::exists(fs::symlink_status(target_, ec))) {
    throw kept("was changed during the run and is no longer irk's");
  }
  int done_rename = replace_ ? ::rename(temp.c_str(), target_.c_str())
                             : ::renameat2(AT_FDCWD, temp.c_str(), AT_FDCWD, target_.c_str(), RENAME_NOREPLACE);
  if (done_rename != 0 && !replace_ && (errno == EINVAL || errno == ENOSYS)) {  // no RENAME_NOREPLACE here
    if (fs::exists(fs::symlink_status(target_, ec))) throw kept("appeared during the run");
    done_rename = ::rename(temp.c_str(), target_.c_str());
  }
  if (done_rename != 0) {
    const int error = errno;
    if (error == EEXIST) throw kept("appeared during the run");
    ::unlink(temp.c_str());
    detail::systemFail("cannot be replaced", target_, error);
  }
}

}  // namespace irk
