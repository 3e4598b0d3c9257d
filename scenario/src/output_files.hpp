#pragma once
// The parts of the output rules shared by output.cpp, output_lock.cpp and output_manifest.cpp:
// names beside a target, and which files in a folder irk wrote.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

namespace irk::detail {

/// The longest file name the file system of `folder` takes.
std::size_t nameMax(const std::filesystem::path& folder);

/// prefix + name + suffix, or, when that is longer than `limit`, a shortened name with a hash of
/// the whole in its place (the same name every time).
std::string siblingName(const std::string& name, const std::string& prefix, const std::string& suffix,
                        std::size_t limit);

/// @throws InputError "PATH: WHAT (the system's reason)".
[[noreturn]] void systemFail(const std::string& what, const std::filesystem::path& path, int error);

/// Writes the marker of `folder`: the command, and the manifest of every file and folder in it now
/// (its size and modification time), so that --force can tell irk's files from a user's.
void writeManifest(const std::filesystem::path& folder, const std::string& command);

/// Writes `text` over the start of the open file `fd` and cuts the file to its length: a file that
/// began with the same line never lacks it, not even when irk is killed between. False on a failure
/// (errno says which).
bool overwrite(int fd, const std::string& text);

/// The first entry of `folder` (in name order, depth first) that irk did not write, with why, as
/// "NAME, which irk did not write (...)"; empty when every entry is irk's: listed in the manifest
/// with the same size and time, or, for a marker without a manifest (a run that was killed, or an
/// irk before the manifest), named as irk names its outputs. INCOMPLETE and the marker are irk's.
std::string firstForeignEntry(const std::filesystem::path& folder);

/// Deletes the entries of `folder` that irk wrote (as firstForeignEntry tells), the marker last,
/// and the folder when nothing else is left. Returns whether the folder is gone.
bool removeOwnEntries(const std::filesystem::path& folder);

/// Is `path` a regular file (not a link) of at most `max_bytes` whose first line starts with "irk "
/// (irk's marker and INCOMPLETE start so)? An empty file counts only when `empty_ok`.
bool firstLineIsIrks(const std::filesystem::path& path, std::uintmax_t max_bytes, bool empty_ok);

/// Does `folder` hold nothing but a marker and INCOMPLETE, each empty or irk's (of at most 4 KiB),
/// or nothing at all? That is what a run killed as it made, moved or removed its partial folder
/// leaves; irk takes it as its own only when its lock file says a run was doing so.
bool holdsOnlyMarks(const std::filesystem::path& folder);

/// Does the file at `path` hold `marker` where irk puts it (OutputFile)? Reads at most 16 MiB.
bool fileHasMarker(const std::filesystem::path& path, const std::string& marker);

}  // namespace irk::detail
