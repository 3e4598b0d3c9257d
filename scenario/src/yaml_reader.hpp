#pragma once
// Strict reading of YAML maps: every key is either read or reported as unknown, and every error
// names the file, the key path, the line and the value.

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <set>
#include <string>
#include <vector>

#include "irk/errors.hpp"
#include "irk/option_ranges.hpp"

namespace irk {

/// Loads a YAML file: a regular file of at most FileLimits::kYaml bytes, UTF-8, one document.
/// @throws InputError naming the file (and the line) when it is missing, too large, not UTF-8,
///         malformed or holds a second document.
YAML::Node loadYamlFile(const std::string& path);

/// Checks the keys of map `node` at key path `path`: each a name, none twice, no merge key (<<).
/// @throws InputError naming the file, the key path and the line.
void checkMapKeys(const YAML::Node& node, const std::string& file, const std::string& path);

/// Runs `read` and turns any yaml-cpp exception it lets through into an InputError naming `path`
/// (a backstop: the readers name the key themselves wherever they can).
template <class Read>
auto guardYaml(const std::string& path, Read&& read) -> decltype(read()) {
  try {
    return read();
  } catch (const YAML::Exception& e) {
    throw InputError(path + ": malformed YAML: " + e.what());
  }
}

class YamlMap {
 public:
  /// `node` must be a map; `path` is its key path ("" at the top).
  YamlMap(const YAML::Node& node, std::string file, std::string path);

  bool has(const std::string& key) const;
  double number(const std::string& key) const;
  double number(const std::string& key, double fallback) const;
  /// A number within [lo, hi] (inclusive) — out of range is an error naming the range.
  double number(const std::string& key, double fallback, double lo, double hi) const;
  /// The number at range.key() within range (option_ranges.hpp, the table every door checks with).
  double number(const OptionRange& range, double fallback) const;
  int integer(const std::string& key, int fallback, int lo, int hi) const;
  bool boolean(const std::string& key, bool fallback) const;
  std::string text(const std::string& key) const;
  std::string text(const std::string& key, const std::string& fallback) const;
  /// One of `choices`.
  std::string choice(const std::string& key, const std::string& fallback,
                     const std::vector<std::string>& choices) const;
  /// A list of numbers, of `size` entries when size ≥ 0.
  Eigen::VectorXd vector(const std::string& key, int size = -1) const;
  Eigen::VectorXd vector(const std::string& key, const Eigen::VectorXd& fallback, int size) const;
  std::vector<std::string> texts(const std::string& key) const;
  /// A path resolved against the scenario file's folder.
  std::string path(const std::string& key) const;
  YamlMap map(const std::string& key) const;
  std::vector<YamlMap> maps(const std::string& key) const;
  YAML::Node node(const std::string& key) const;

  /// Every path() read through this map or the maps below it is appended to `sink` (may be null).
  void recordPathsInto(std::vector<std::string>* sink) { paths_ = sink; }
  /// Keys present in the map.
  std::vector<std::string> keys() const;

  /// Throws for the first key that was never read.
  void rejectUnknown() const;

  [[noreturn]] void fail(const std::string& key, const std::string& what) const;
  std::string keyPath(const std::string& key) const;
  const std::string& file() const { return file_; }

 private:
  YAML::Node node_;
  std::string file_, path_;
  mutable std::set<std::string> read_;
  std::vector<std::string>* paths_ = nullptr;
};

}  // namespace irk
