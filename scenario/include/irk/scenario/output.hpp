#pragma once
// Where the commands write. Two promises: nothing irk did not write is ever deleted or replaced,
// and a result is never lost: an old result stays whole until the new one is complete, then the
// two are swapped in one step. Every check that can be made before a run is made before it.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace irk {

/// The marker file in every folder irk writes; its first line names the command that wrote it.
inline constexpr const char* kOutputMarker = ".irk-output";
/// The file in a folder that is not (yet) a result.
inline constexpr const char* kIncompleteMarker = "INCOMPLETE";

/// `path` made absolute, without trailing slashes, `.` or `..`, with symbolic links resolved as
/// far as it exists.
std::filesystem::path normalisedPath(const std::string& path);

/// Refuses an output that is, contains or lies inside one of `inputs` (files or folders the
/// command reads), or that is the current folder or one of its ancestors.
/// @throws InputError naming `option`, the output and the input.
void checkNotAnInput(const std::filesystem::path& output, const std::vector<std::string>& inputs,
                     const std::string& option);

/// An output folder: written as a sibling "NAME.partial" (holding INCOMPLETE and the marker), then
/// swapped into place by commit(). The constructor makes every check and creates the partial
/// folder, so that a run never ends in "cannot write":
/// - the output may not be an input or hold one (checkNotAnInput);
/// - an existing folder is replaced only when irk wrote it (its marker) and `force` is set; any
///   other file or folder there is refused whatever the flags;
/// - an existing partial folder is reused only with `force`, and only when irk wrote it;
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

  /// Removes INCOMPLETE and puts the partial folder in the target's place in one step (the old
  /// result, if any, is then deleted). @throws std::runtime_error when the file system refuses.
  void commit();

 private:
  std::filesystem::path target_, partial_;
  std::string command_;
  bool replace_ = false;
};

/// An output file, written whole by write(): to a temporary file beside it, then renamed over the
/// target in one step. An existing file is replaced only when `force` is set and it holds
/// `marker` (irk wrote it). The constructor makes every check (and tries a temporary file).
class OutputFile {
 public:
  /// @throws InputError (one line naming the path) when any check fails; nothing is written then.
  OutputFile(const std::string& requested, const std::string& option, const std::string& marker, bool force,
             const std::vector<std::string>& inputs);

  const std::filesystem::path& target() const { return target_; }
  /// @throws InputError when the file cannot be written (nothing is replaced then).
  void write(const std::string& contents) const;

 private:
  std::filesystem::path target_;
  std::filesystem::path temp_;  ///< Beside the target: .NAME.irk-PID
  std::string marker_;
};

}  // namespace irk
