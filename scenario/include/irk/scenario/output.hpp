#pragma once
// Where the commands write. Two promises: nothing irk did not write is ever deleted or replaced,
// and a result is never lost: an old result stays whole until the new one is complete, then the
// two are swapped in one step. Every check that can be made before a run is made before it, and
// one irk at a time writes an output (OutputLock).

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace irk {

/// The marker file in every folder irk writes; its first line names the command that wrote it,
/// and, once the result is complete, it lists the files irk wrote there (the manifest).
inline constexpr const char* kOutputMarker = ".irk-output";
/// The file in a folder that is not (yet) a result.
inline constexpr const char* kIncompleteMarker = "INCOMPLETE";
/// The stems of the run folders of an `irk run` sweep (OUTPUT/latency_4, OUTPUT/velocity_gain_50):
/// in a folder whose marker lists no files (an unfinished sweep), such a folder holding the names irk
/// gives a run's files counts as irk's.
inline constexpr std::array<const char*, 3> kSweepRunStems = {"latency", "velocity_gain", "camera_rate"};

/// `path` made absolute, without trailing slashes, `.` or `..`, with symbolic links resolved as
/// far as it exists.
std::filesystem::path normalisedPath(const std::string& path);

/// Refuses an output that is, contains or lies inside one of `inputs` (files or folders the
/// command reads), or that is the current folder or one of its ancestors.
/// @throws InputError naming `option`, the output and the input.
void checkNotAnInput(const std::filesystem::path& output, const std::vector<std::string>& inputs,
                     const std::string& option);

/// One writer per output: an advisory lock (flock) on the file ".NAME.irk-lock" beside the target
/// (shortened with a hash for a long NAME), held while the object lives. A second writer is refused
/// at once, naming the first one's pid, which the file holds. The lock file is born whole: made
/// unnamed (O_TMPFILE), its line written and locked, then linked at its name, so that irk's lock
/// file always starts with "irk lock: pid "; a file of that name that does not (an empty one
/// included), a link or a folder is a user's: refused, never touched. The file is removed when the
/// lock is released; one left by a killed irk (whose flock died with it) is taken over.
///
/// While the folder the lock guards may be without irk's marks (being made, moved into place or
/// removed), setUnmarked(true) says so in the file's second line, and the file then stays when the
/// holder ends with the folder still there: the irk that takes the lock over next reads it
/// (unmarked()) and takes over the folder it finds there when it holds nothing but irk's files,
/// an empty folder included. Without that line an empty folder there is a user's.
class OutputLock {
 public:
  /// `said` begins every error line (the option and the target).
  /// @throws InputError when another irk holds the lock, or the name is taken by a file not irk's.
  OutputLock(const std::filesystem::path& target, const std::string& said, const std::string& command);
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

  const std::filesystem::path& path() const { return path_; }

  /// Whether the target may now be without irk's marks: taken over so from a killed irk, or set.
  bool unmarked() const { return unmarked_; }
  /// Says in the lock file whether the target may be without irk's marks from now on.
  /// @throws InputError when the lock file cannot be written.
  void setUnmarked(bool unmarked);

 private:
  void writeText();

  std::filesystem::path path_, target_;
  std::string command_;
  int fd_ = -1;
  bool unmarked_ = false;
};

/// Folders created for an output (the missing ones above it); removed again, when still empty,
/// unless keep() is called.
class CreatedFolders {
 public:
  CreatedFolders() = default;
  ~CreatedFolders();
  /// Creates `folder` and the missing folders above it. @throws InputError when one cannot be.
  void make(const std::filesystem::path& folder);
  CreatedFolders(const CreatedFolders&) = delete;
  CreatedFolders& operator=(const CreatedFolders&) = delete;
  void keep() { created_.clear(); }

 private:
  std::vector<std::filesystem::path> created_;  ///< Outermost first.
};

/// An output folder: written as a sibling "NAME.partial" (holding INCOMPLETE and the marker), then
/// swapped into place by commit(). The constructor takes the locks (of the target and of the partial
/// folder's name, which another irk could give as its output) and makes every check and
/// creates the partial folder, so that a run never ends in "cannot write":
/// - the output may not be an input or hold one (checkNotAnInput);
/// - an existing folder is replaced only when irk wrote it (its marker), `force` is set and it
///   holds nothing but the files irk listed in its marker (or, for a marker without a list, files
///   named as irk names its outputs); any other file or folder there is refused whatever the flags;
/// - an existing partial folder is reused only with `force`, only when irk wrote it, it holds
///   INCOMPLETE (a complete result that happens to be named NAME.partial is left alone) and
///   nothing but irk's files;
/// - the name must fit the file system, the folder above must be writable and hold
///   `expected_bytes` more.
class OutputFolder {
 public:
  /// @throws InputError (one line naming the path) when any check fails; nothing is written then.
  OutputFolder(const std::string& requested, const std::string& command, bool force,
               const std::vector<std::string>& inputs, std::uintmax_t expected_bytes);
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  const std::filesystem::path& target() const { return target_; }
  /// Where to write until commit().
  const std::filesystem::path& partial() const { return partial_; }

  /// Lists the files in the marker, removes INCOMPLETE and puts the partial folder in the target's
  /// place in one step (the old result, if any, is then deleted, file by file of its own).
  /// @throws std::runtime_error when the file system refuses, or the old result gained a file irk
  ///         did not write (the new result is then kept in the partial folder).
  void commit();

 private:
  std::filesystem::path target_, partial_;
  std::string command_;
  bool replace_ = false;
  CreatedFolders created_;  // destroyed after the locks (the lock files lie in them)
  std::optional<OutputLock> lock_;
  std::optional<OutputLock> partial_lock_;  ///< NAME.partial's own, for an irk that names it as its output
};

/// An output file, written whole by write(): to a temporary file beside it, then renamed over the
/// target in one step. An existing file is replaced only when `force` is set and it holds
/// `marker` where irk puts it: a marker starting with `#` (or `<!--`, an XML file's) is the start of the first line (followed
/// by the line's end or a space); a marker `"key": "value"` is a member of the file's top-level
/// JSON object or, for an HTML page, of the JSON object in its `<script id="irk-data">` element.
/// The constructor takes the lock and makes every check (and tries a temporary file).
class OutputFile {
 public:
  /// @throws InputError (one line naming the path) when any check fails; nothing is written then.
  OutputFile(const std::string& requested, const std::string& option, const std::string& marker, bool force,
             const std::vector<std::string>& inputs);

  const std::filesystem::path& target() const { return target_; }
  /// @throws InputError when the file cannot be written (nothing is replaced then);
  ///         std::runtime_error when a file appeared at the target since the checks, or the irk file
  ///         there is no longer irk's: it is left, and the result kept in the temporary file.
  void write(const std::string& contents) const;

 private:
  std::filesystem::path target_;
  std::filesystem::path temp_;  ///< Beside the target: .NAME.irk-PID (shortened for a long NAME)
  std::string marker_;
  bool replace_ = false;  ///< An irk file was there at the checks.
  std::optional<OutputLock> lock_;
};

}  // namespace irk
