// Which files in an output irk wrote: the manifest in a folder's marker, the names irk gives its
// outputs (for a marker without one), and the markers of output files.

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <array>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "irk/scenario/output.hpp"
#include "irk/scenario/text.hpp"
#include "output_files.hpp"

namespace irk::detail {

namespace fs = std::filesystem;

namespace {

constexpr const char* kFilesLine = "files:";
constexpr std::uintmax_t kMarkerMaxBytes = 1u << 20;

struct Entry {
  bool folder = false;
  std::uintmax_t size = 0;
  long long time = 0;  ///< Modification time, whole seconds.
};

// The manifest of a marker: `listed` when it has one.
struct Manifest {
  bool listed = false;
  std::map<std::string, Entry> entries;
};

// What lstat says of `path`, as an entry; false for anything but a regular file or a folder.
bool entryOf(const fs::path& path, Entry& entry) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) return false;
  if (!S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode)) return false;
  entry.folder = S_ISDIR(st.st_mode);
  entry.size = entry.folder ? 0 : static_cast<std::uintmax_t>(st.st_size);
  entry.time = entry.folder ? 0 : static_cast<long long>(st.st_mtim.tv_sec);
  return true;
}

// The names in `folder`, sorted.
std::vector<std::string> namesIn(const fs::path& folder) {
  std::vector<std::string> names;
  std::error_code ec;
  for (auto it = fs::directory_iterator(folder, ec); !ec && it != fs::directory_iterator(); it.increment(ec)) {
    names.push_back(it->path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

// Every file and folder below `folder` (paths relative to `top`), the marker and INCOMPLETE left out.
void listEntries(const fs::path& top, const std::string& prefix, std::map<std::string, Entry>& out) {
  for (const std::string& name : namesIn(top / prefix)) {
    if (prefix.empty() && (name == kOutputMarker || name == kIncompleteMarker)) continue;
    const std::string rel = prefix + name;
    Entry entry;
    if (!entryOf(top / rel, entry)) continue;
    out[rel] = entry;
    if (entry.folder) listEntries(top, rel + "/", out);
  }
}

Manifest readManifest(const fs::path& folder) {
  Manifest m;
  std::error_code ec;
  const fs::path marker = folder / kOutputMarker;
  if (!fs::is_regular_file(fs::symlink_status(marker, ec)) || fs::file_size(marker, ec) > kMarkerMaxBytes) return m;
  std::ifstream f(marker);
  std::string line;
  while (std::getline(f, line) && line != kFilesLine) {
  }
  if (!f) return m;
  m.listed = true;
  while (std::getline(f, line)) {
    std::istringstream in(line);
    std::string kind, path;
    Entry e;
    in >> kind;
    if (kind == "folder") {
      e.folder = true;
    } else if (kind != "file" || !(in >> e.size >> e.time)) {
      continue;  // not a line of irk's: names nothing
    }
    in >> std::ws;
    std::getline(in, path);
    if (!path.empty()) m.entries[path] = e;
  }
  return m;
}

bool irkNamesItSo(const std::string& rel, bool folder);

// A sweep's run folder (STEM_NUMBER, or its NAME.partial while it is written) of kSweepRunStems.
bool isSweepRunFolder(const std::string& name) {
  std::string stem = name;
  if (stem.size() > 8 && stem.compare(stem.size() - 8, 8, ".partial") == 0) stem.resize(stem.size() - 8);
  for (const char* s : kSweepRunStems) {
    const std::string prefix = std::string(s) + "_";
    if (stem.size() > prefix.size() && stem.compare(0, prefix.size(), prefix) == 0 &&
        isDecimalNumber(stem.substr(prefix.size())))
      return true;
  }
  return false;
}

// The names of a sweep's runs: their folders, what a run writes in them (its marks included), and
// the lock files of their names ("." NAME ".irk-lock", left by a killed irk).
bool sweepNamesItSo(const std::string& rel, bool folder) {
  if (!folder && rel.size() > 10 && rel[0] == '.' && rel.compare(rel.size() - 9, 9, ".irk-lock") == 0)
    return isSweepRunFolder(rel.substr(1, rel.size() - 10));
  const std::size_t slash = rel.find('/');
  if (!isSweepRunFolder(rel.substr(0, slash))) return false;
  if (slash == std::string::npos) return folder;
  const std::string inner = rel.substr(slash + 1);
  if (!folder && (inner == kOutputMarker || inner == kIncompleteMarker)) return true;
  return irkNamesItSo(inner, folder);
}

// The names irk gives its outputs (run, replay, bench --growth, a sweep of run), for a marker without a
// manifest.
bool irkNamesItSo(const std::string& rel, bool folder) {
  if (sweepNamesItSo(rel, folder)) return true;
  static const std::array<const char*, 8> methods = {"irk",          "irk_plain",    "pinv",
                                                     "dls",          "adaptive_dls", "gpm_obstacle",
                                                     "gpm_manipulability", "weighted_sum"};
  static const std::array<const char*, 6> figures = {"joint_velocities", "tracking_error", "clearance",
                                                     "sigma_min",        "rung",           "stroboscope"};
  if (folder) return rel == "plots";
  for (const char* top : {"summary.json", "view.html", "growth.json", "growth_joints.png", "growth_rows.png",
                          "sweep.json", "sweep.png", "sweep.svg"}) {
    if (rel == top) return true;
  }
  for (const char* m : methods) {
    if (rel == std::string(m) + ".csv") return true;
  }
  for (const char* f : figures) {
    if (rel == std::string("plots/") + f + ".png" || rel == std::string("plots/") + f + ".svg") return true;
  }
  return false;
}

// Why the entry `rel` of `folder` is not irk's; empty when it is.
std::string notOurs(const Manifest& m, const fs::path& folder, const std::string& rel) {
  Entry now;
  if (!entryOf(folder / rel, now)) return "which irk did not write (irk writes only files and folders)";
  if (!m.listed) {
    if (irkNamesItSo(rel, now.folder)) return "";
    return "which irk did not write (" + std::string(kOutputMarker) +
           " lists no files, so only the names irk gives its outputs count as its own)";
  }
  const auto listed = m.entries.find(rel);
  if (listed == m.entries.end() || listed->second.folder != now.folder) {
    return "which irk did not write (it is not in the list of irk's files in " + std::string(kOutputMarker) + ")";
  }
  if (listed->second.size != now.size || listed->second.time != now.time) {
    return "which was changed after irk wrote it (its size or time is not the one in " + std::string(kOutputMarker) +
           ")";
  }
  return "";
}

// A name as one line of an error: control characters as \xNN.
std::string oneLine(const std::string& name) {
  std::string out;
  for (const char c : name) {
    if (static_cast<unsigned char>(c) >= 0x20 && c != 0x7f) {
      out += c;
    } else {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", static_cast<unsigned char>(c));
      out += hex;
    }
  }
  return out;
}

std::string firstForeignBelow(const Manifest& m, const fs::path& folder, const std::string& prefix) {
  for (const std::string& name : namesIn(folder / prefix)) {
    if (prefix.empty() && (name == kOutputMarker || name == kIncompleteMarker)) continue;
    const std::string rel = prefix + name;
    const std::string why = notOurs(m, folder, rel);
    if (!why.empty()) return oneLine(rel) + ", " + why;
    if (fs::is_directory(fs::symlink_status(folder / rel))) {
      std::string below = firstForeignBelow(m, folder, rel + "/");
      if (!below.empty()) return below;
    }
  }
  return "";
}

// Deletes irk's entries below `prefix`; returns whether all are gone.
bool removeOwnBelow(const Manifest& m, const fs::path& folder, const std::string& prefix) {
  bool all = true;
  for (const std::string& name : namesIn(folder / prefix)) {
    if (prefix.empty() && (name == kOutputMarker || name == kIncompleteMarker)) continue;
    const std::string rel = prefix + name;
    if (!notOurs(m, folder, rel).empty()) {
      all = false;
      continue;
    }
    const fs::path path = folder / rel;
    if (fs::is_directory(fs::symlink_status(path))) {
      const bool removed = removeOwnBelow(m, folder, rel + "/") && ::rmdir(path.c_str()) == 0;
      all = all && removed;
    } else if (::unlink(path.c_str()) != 0) {
      all = false;
    }
  }
  return all;
}

// The JSON document a marker `"key": "value"` is looked for in: the file, or a page's data element.
nlohmann::json documentOf(const std::string& text) {
  std::string_view doc = text;
  if (text.rfind("<!DOCTYPE html>", 0) == 0) {
    const std::string open = "<script id=\"irk-data\" type=\"application/json\">";
    const std::size_t start = text.find(open);
    if (start == std::string::npos) return nullptr;
    const std::size_t end = text.find("</script>", start);
    if (end == std::string::npos) return nullptr;
    doc = std::string_view(text).substr(start + open.size(), end - start - open.size());
  }
  return nlohmann::json::parse(doc.begin(), doc.end(), nullptr, false);
}

}  // namespace

void writeManifest(const fs::path& folder, const std::string& command) {
  std::map<std::string, Entry> entries;
  listEntries(folder, "", entries);
  std::ostringstream text;
  text << "irk " << command << "\n"
       << "This folder was written by irk; `irk " << command
       << " --force` may replace it while it holds nothing but the files listed here.\n"
       << kFilesLine << "\n";
  for (const auto& [path, e] : entries) {
    if (e.folder) text << "folder " << path << "\n";
    else text << "file " << e.size << " " << e.time << " " << path << "\n";
  }
  // Over the marker in place: its first line, the same before and after, is never missing.
  const fs::path marker = folder / kOutputMarker;
  const int fd = ::open(marker.c_str(), O_WRONLY | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0666);
  if (fd < 0) systemFail("cannot write", marker, errno);
  const bool written = overwrite(fd, text.str());
  const int error = errno;
  ::close(fd);
  if (!written) systemFail("cannot write", marker, error);
}

bool overwrite(int fd, const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::pwrite(fd, text.data() + done, text.size() - done, static_cast<off_t>(done));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return ::ftruncate(fd, static_cast<off_t>(text.size())) == 0;
}

std::string firstForeignEntry(const fs::path& folder) { return firstForeignBelow(readManifest(folder), folder, ""); }

bool removeOwnEntries(const fs::path& folder) {
  const Manifest m = readManifest(folder);
  if (!removeOwnBelow(m, folder, "")) return false;
  ::unlink((folder / kIncompleteMarker).c_str());
  ::unlink((folder / kOutputMarker).c_str());
  return ::rmdir(folder.c_str()) == 0;
}

bool firstLineIsIrks(const fs::path& path, std::uintmax_t max_bytes, bool empty_ok) {
  std::error_code ec;
  if (!fs::is_regular_file(fs::symlink_status(path, ec))) return false;
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec || size > max_bytes) return false;
  if (size == 0) return empty_ok;
  std::ifstream f(path);
  std::string line;
  return std::getline(f, line) && line.rfind("irk ", 0) == 0;
}

bool holdsOnlyMarks(const fs::path& folder) {
  std::error_code ec;
  if (!fs::is_directory(fs::symlink_status(folder, ec))) return false;
  for (const std::string& name : namesIn(folder)) {
    if (name != kOutputMarker && name != kIncompleteMarker) return false;
    if (!firstLineIsIrks(folder / name, 4096, true)) return false;
  }
  return true;
}

bool fileHasMarker(const fs::path& path, const std::string& marker) {
  std::error_code ec;
  if (!fs::is_regular_file(fs::symlink_status(path, ec)) || fs::file_size(path, ec) > (16u << 20)) return false;
  std::ifstream f(path, std::ios::binary);
  std::stringstream buffer;
  buffer << f.rdbuf();
  const std::string text = buffer.str();
  if (marker.rfind('#', 0) == 0 || marker.rfind("<!--", 0) == 0) {  // the start of the first line
    const std::string first = text.substr(0, text.find('\n'));
    return first.rfind(marker, 0) == 0 &&
           (first.size() == marker.size() || first[marker.size()] == ' ' || first[marker.size()] == '\r');
  }
  // "key": "value", a member of the document's top-level object
  const nlohmann::json pair = nlohmann::json::parse("{" + marker + "}", nullptr, false);
  if (!pair.is_object() || pair.size() != 1) return false;
  const nlohmann::json doc = documentOf(text);
  const auto member = pair.begin();
  return doc.is_object() && doc.contains(member.key()) && doc[member.key()] == member.value();
}

}  // namespace irk::detail
