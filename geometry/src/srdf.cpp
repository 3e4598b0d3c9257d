// SRDF files: the disable_collisions pairs, read and written (tinyxml2 stays in this file).

#include <tinyxml2.h>

#include <algorithm>

#include "irk/errors.hpp"
#include "irk/files.hpp"
#include "irk/geometry/proximity.hpp"
#include "irk/geometry/self_pairs.hpp"

namespace irk::geometry {

namespace {

// Each <disable_collisions> element of the file with its link names; `visit` sees the element too.
template <typename Visit>
std::vector<std::pair<std::string, std::string>> readPairs(const std::string& path, const Visit& visit) {
  const std::string text = readFileText(path, FileLimits::kUrdf, "an SRDF");
  tinyxml2::XMLDocument doc;
  if (doc.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS) {
    throw InputError(path + ": malformed XML: " + std::string(doc.ErrorStr() ? doc.ErrorStr() : "unknown error"));
  }
  const tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
  if (!robot) throw InputError(path + ": expected a <robot> root element (SRDF)");
  // A URDF has the same root: read as an SRDF it would disable nothing, without a word.
  if (const tinyxml2::XMLElement* link = robot->FirstChildElement("link")) {
    throw InputError(path + ": <link> (line " + std::to_string(link->GetLineNum()) +
                     "): this is a URDF, expected an SRDF (its <disable_collisions>)");
  }
  std::vector<std::pair<std::string, std::string>> pairs;
  int index = 0;
  for (const tinyxml2::XMLElement* e = robot->FirstChildElement("disable_collisions"); e;
       e = e->NextSiblingElement("disable_collisions")) {
    ++index;
    const char* a = e->Attribute("link1");
    const char* b = e->Attribute("link2");
    const std::string where =
        path + ": <disable_collisions> #" + std::to_string(index) + " (line " + std::to_string(e->GetLineNum()) + ")";
    if (!a || !b) throw InputError(where + ": expected attributes link1 and link2");
    visit(where, a);
    visit(where, b);
    pairs.emplace_back(a, b);
  }
  return pairs;
}

// The text with &, <, > and " as XML entities (an attribute's value).
std::string xmlEscaped(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

}  // namespace

std::vector<std::pair<std::string, std::string>> readSrdfDisabledPairs(const std::string& path) {
  return readPairs(path, [](const std::string&, const char*) {});
}

std::vector<std::pair<std::string, std::string>> readSrdfDisabledPairs(const std::string& path,
                                                                       const RobotModel& model) {
  const auto& unmodelled = model.unmodelledLinks();
  return readPairs(path, [&](const std::string& where, const char* name) {
    if (model.linkIndex(name) < 0 && std::find(unmodelled.begin(), unmodelled.end(), name) == unmodelled.end()) {
      throw InputError(where + ": no link '" + std::string(name) + "' in " + model.source());
    }
  });
}

std::string srdfText(const std::string& robot, const std::vector<DisabledPair>& pairs) {
  std::string s = std::string(kSrdfMarker) + "\n<!-- The self-collision pairs irk skips, with MoveIt's reasons. -->\n";
  s += "<robot name=\"" + xmlEscaped(robot) + "\">\n";
  for (const DisabledPair& p : pairs) {
    s += "  <disable_collisions link1=\"" + xmlEscaped(p.link1) + "\" link2=\"" + xmlEscaped(p.link2) + "\" reason=\"" +
         to_string(p.reason) + "\"/>\n";
  }
  return s + "</robot>\n";
}

}  // namespace irk::geometry
