#include "yaml_reader.hpp"

#include <yaml-cpp/eventhandler.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <sstream>

#include "irk/errors.hpp"
#include "irk/files.hpp"

namespace irk {

namespace {
std::string lineOf(const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  return mark.line >= 0 ? " (line " + std::to_string(mark.line + 1) + ")" : "";
}
std::string shown(const YAML::Node& node) {
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a map";
  return "nothing";
}

// Counts documents without building them, and stops at the second one. yaml-cpp 0.7's LoadAll
// never ends on a stray ',' in block context (found by fuzzing; jbeder/yaml-cpp#1040): the parser
// reports the same empty document at the same place again and again, a null node each time, until
// memory runs out. A document that starts where the one before it started is that case.
class DocumentCounter : public YAML::EventHandler {
 public:
  struct Second {
    YAML::Mark mark;
  };
  explicit DocumentCounter(const std::string& text) : text_(text) {}
  void OnDocumentStart(const YAML::Mark& mark) override {
    if (first_ && first_->pos == mark.pos) {
      const auto at = static_cast<std::size_t>(mark.pos);
      const bool printable = at < text_.size() && text_[at] > ' ' && text_[at] < 127;
      throw YAML::ParserException(
          mark, printable ? "unexpected '" + std::string(1, text_[at]) + "' (outside a [list] or a {map})"
                          : std::string("unexpected text"));
    }
    if (first_) throw Second{mark};
    first_ = mark;
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}

 private:
  const std::string& text_;
  std::optional<YAML::Mark> first_;
};

// Where the second document of `text` starts, if it has one.
// @throws YAML::ParserException on a document yaml-cpp cannot get past.
std::optional<YAML::Mark> secondDocumentStart(const std::string& text) {
  std::istringstream stream(text);
  YAML::Parser parser(stream);
  DocumentCounter counter(text);
  try {
    while (parser.HandleNextDocument(counter)) {
    }
  } catch (const DocumentCounter::Second& s) {
    return s.mark;
  }
  return std::nullopt;
}
}  // namespace

YAML::Node loadYamlFile(const std::string& path) {
  const std::string text = readFileText(path, FileLimits::kYaml, "a YAML");
  // yaml-cpp reads bytes; a name that is not UTF-8 would reach summary.json and the CSV headers.
  if (const std::size_t bad = firstInvalidUtf8(text); bad != std::string::npos) {
    const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(bad), '\n');
    throw InputError(path + ": line " + std::to_string(line) + ": not valid UTF-8 text");
  }
  YAML::Node document;
  std::optional<YAML::Mark> second;
  try {
    document = YAML::Load(text);  // the first document only
    second = secondDocumentStart(text);
  } catch (const YAML::Exception& e) {
    throw InputError(path + ": malformed YAML: " + e.what());
  }
  if (second) {
    throw InputError(path + " (line " + std::to_string(second->line + 1) +
                     "): a second YAML document (after '---'): expected one document per file");
  }
  return document;
}

void checkMapKeys(const YAML::Node& node, const std::string& file, const std::string& path) {
  const std::string where = path.empty() ? std::string("(top level)") : path;
  std::set<std::string> seen;
  for (const auto& entry : node) {
    if (!entry.first.IsScalar()) {  // found by fuzzing: a key that is a list or a map
      throw InputError(file + ": " + where + lineOf(entry.first) + ": a key must be a name, got " + shown(entry.first));
    }
    const std::string& key = entry.first.Scalar();
    const std::string full = path.empty() ? key : path + "." + key;
    if (key == "<<" && entry.first.Tag() != "tag:yaml.org,2002:str") {
      throw InputError(file + ": " + full + lineOf(entry.first) +
                       ": YAML merge keys (<<) are not supported: write the keys out");
    }
    if (!seen.insert(key).second) {
      throw InputError(file + ": " + full + lineOf(entry.first) + ": duplicate key (given twice in " + where + ")");
    }
  }
}

YamlMap::YamlMap(const YAML::Node& node, std::string file, std::string path)
    : node_(node), file_(std::move(file)), path_(std::move(path)) {
  if (!node_.IsMap()) {
    throw InputError(file_ + ": " + (path_.empty() ? std::string("(top level)") : path_) + lineOf(node_) +
                     ": expected a map of keys, got " + shown(node_));
  }
  checkMapKeys(node_, file_, path_);
}

std::string YamlMap::keyPath(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

void YamlMap::fail(const std::string& key, const std::string& what) const {
  const YAML::Node child = node_[key];
  throw InputError(file_ + ": " + keyPath(key) + lineOf(child.IsDefined() ? child : node_) + ": " + what);
}

bool YamlMap::has(const std::string& key) const {
  const YAML::Node child = node_[key];
  if (!child.IsDefined()) return false;
  // `key:` with nothing after it is not "the default": say so rather than ignore what was written.
  if (child.IsNull()) fail(key, "no value given (write one, or remove the key to take the default)");
  return true;
}

YAML::Node YamlMap::node(const std::string& key) const {
  read_.insert(key);
  if (!has(key)) fail(key, "missing (required)");
  return node_[key];
}

double YamlMap::number(const std::string& key) const {
  const YAML::Node n = node(key);
  double value = 0.0;
  try {
    if (!n.IsScalar()) throw YAML::Exception(YAML::Mark(), "");
    value = n.as<double>();
  } catch (const YAML::Exception&) {
    fail(key, "expected a number, got " + shown(n));
  }
  if (!std::isfinite(value)) fail(key, "expected a finite number, got " + shown(n));
  return value;
}

double YamlMap::number(const std::string& key, double fallback) const {
  read_.insert(key);
  return has(key) ? number(key) : fallback;
}

double YamlMap::number(const std::string& key, double fallback, double lo, double hi) const {
  read_.insert(key);
  if (!has(key)) return fallback;  // an absent key takes the default, whatever the range
  const double value = number(key);
  if (!(value >= lo && value <= hi)) {
    fail(key, "expected a value in [" + formatNumber(lo) + ", " + formatNumber(hi) + "], got " + formatNumber(value));
  }
  return value;
}

double YamlMap::number(const OptionRange& range, double fallback) const {
  return number(range.key(), fallback, range.lo, range.hi);
}

int YamlMap::integer(const std::string& key, int fallback, int lo, int hi) const {
  const double value = number(key, fallback, lo, hi);
  if (value != std::floor(value)) fail(key, "expected a whole number, got " + formatNumber(value));
  return static_cast<int>(value);
}

bool YamlMap::boolean(const std::string& key, bool fallback) const {
  read_.insert(key);
  if (!has(key)) return fallback;
  const YAML::Node n = node(key);
  try {
    return n.as<bool>();
  } catch (const YAML::Exception&) {
    fail(key, "expected true or false, got " + shown(n));
  }
}

std::string YamlMap::text(const std::string& key) const {
  const YAML::Node n = node(key);
  if (!n.IsScalar()) fail(key, "expected a text value, got " + shown(n));
  return n.Scalar();
}

std::string YamlMap::text(const std::string& key, const std::string& fallback) const {
  read_.insert(key);
  return has(key) ? text(key) : fallback;
}

std::string YamlMap::choice(const std::string& key, const std::string& fallback,
                            const std::vector<std::string>& choices) const {
  const std::string value = text(key, fallback);
  for (const std::string& c : choices) {
    if (c == value) return value;
  }
  std::string list;
  for (const std::string& c : choices) list += (list.empty() ? "" : ", ") + c;
  fail(key, "expected one of " + list + ", got '" + value + "'");
}

Eigen::VectorXd YamlMap::vector(const std::string& key, int size) const {
  const YAML::Node n = node(key);
  if (!n.IsSequence()) fail(key, "expected a list of numbers, got " + shown(n));
  if (size >= 0 && static_cast<int>(n.size()) != size) {
    fail(key, "expected " + std::to_string(size) + " numbers, got " + std::to_string(n.size()));
  }
  Eigen::VectorXd v(static_cast<Eigen::Index>(n.size()));
  for (std::size_t i = 0; i < n.size(); ++i) {
    try {
      v[static_cast<Eigen::Index>(i)] = n[i].as<double>();
    } catch (const YAML::Exception&) {
      fail(key, "item " + std::to_string(i + 1) + ": expected a number, got " + shown(n[i]));
    }
    if (!std::isfinite(v[static_cast<Eigen::Index>(i)])) {
      fail(key, "item " + std::to_string(i + 1) + ": expected a finite number, got " + shown(n[i]));
    }
  }
  return v;
}

Eigen::VectorXd YamlMap::vector(const std::string& key, const Eigen::VectorXd& fallback, int size) const {
  read_.insert(key);
  return has(key) ? vector(key, size) : fallback;
}

std::vector<std::string> YamlMap::texts(const std::string& key) const {
  const YAML::Node n = node(key);
  std::vector<std::string> out;
  if (n.IsScalar()) return {n.Scalar()};
  if (!n.IsSequence()) fail(key, "expected a list of names, got " + shown(n));
  for (std::size_t i = 0; i < n.size(); ++i) {
    if (!n[i].IsScalar()) fail(key, "item " + std::to_string(i + 1) + ": expected a name, got " + shown(n[i]));
    out.push_back(n[i].Scalar());
  }
  return out;
}

std::string YamlMap::path(const std::string& key) const {
  const std::string value = text(key);
  if (value.empty()) fail(key, "expected a file name, got an empty one");
  const std::filesystem::path p(value);
  const std::string resolved =
      p.is_absolute() ? value : (std::filesystem::path(file_).parent_path() / p).lexically_normal().string();
  if (paths_ != nullptr) paths_->push_back(resolved);
  return resolved;
}

YamlMap YamlMap::map(const std::string& key) const {
  const YAML::Node n = node(key);
  if (!n.IsMap()) fail(key, "expected a map of keys, got " + shown(n));
  YamlMap child(n, file_, keyPath(key));
  child.paths_ = paths_;
  return child;
}

std::vector<YamlMap> YamlMap::maps(const std::string& key) const {
  const YAML::Node n = node(key);
  if (!n.IsSequence()) fail(key, "expected a list, got " + shown(n));
  std::vector<YamlMap> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    out.emplace_back(n[i], file_, keyPath(key) + "[" + std::to_string(i) + "]");
    out.back().paths_ = paths_;
  }
  return out;
}

std::vector<std::string> YamlMap::keys() const {
  std::vector<std::string> out;
  for (const auto& entry : node_) out.push_back(entry.first.Scalar());
  return out;
}

void YamlMap::rejectUnknown() const {
  for (const auto& entry : node_) {  // every key is a name (checked by the constructor)
    const std::string key = entry.first.Scalar();
    if (!read_.count(key)) {
      throw InputError(file_ + ": " + keyPath(key) + lineOf(entry.first) + ": unknown key");
    }
  }
}

}  // namespace irk
