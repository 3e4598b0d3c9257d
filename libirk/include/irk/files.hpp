#pragma once
/// @file
/// Reading the files a user names: only regular files, of a bounded size, so that a FIFO, a device
/// or a runaway file gives an error naming it instead of a hang or unbounded memory.

#include <cstdint>
#include <string>
#include <string_view>

namespace irk {

/// Size limits of the files irk reads (bytes). Text formats are parsed into trees of nodes that take
/// many times the file's size, hence the lower limits.
struct FileLimits {
  static constexpr std::uintmax_t kUrdf = 32u << 20;        ///< URDF and SRDF (XML): 32 MiB.
  static constexpr std::uintmax_t kYaml = 1u << 20;         ///< Scenario, parameter and limit files: 1 MiB.
  static constexpr std::uintmax_t kData = 4ull << 30;       ///< Meshes, point clouds, OctoMap files: 4 GiB.
};

/// @return the size of `path` in bytes.
/// @throws InputError "PATH: no such file", "PATH: is a folder (a FIFO, a device...), expected a
///         KIND file" or "PATH: N MiB, over the limit of M MiB for a KIND file".
std::uintmax_t requireRegularFile(const std::string& path, std::uintmax_t max_bytes, const std::string& kind);

/// The whole of a regular file of at most `max_bytes` (requireRegularFile, then read).
/// @throws InputError as requireRegularFile, or "PATH: cannot be read".
std::string readFileText(const std::string& path, std::uintmax_t max_bytes, const std::string& kind);

/// The extension of `path` (".stl", ".pcd", ...) in lower case: irk reads a file's kind from its
/// extension whatever its case (a camera's "frame.XYZ", a CAD export's "link.STL").
std::string lowerExtension(const std::string& path);

/// The offset of the first byte of `text` that is not part of well-formed UTF-8 (overlong forms,
/// surrogates and code points past U+10FFFF are not), or std::string_view::npos.
std::size_t firstInvalidUtf8(std::string_view text);

/// True when `text` is well-formed UTF-8.
inline bool isValidUtf8(std::string_view text) { return firstInvalidUtf8(text) == std::string_view::npos; }

/// `text` with every byte that is not part of well-formed UTF-8 written as \xHH, for messages.
std::string escapeInvalidUtf8(std::string_view text);

}  // namespace irk
