// SRDF files: the disable_collisions pairs (tinyxml2 stays in this file).

#include <tinyxml2.h>

#include "irk/errors.hpp"
#include "irk/files.hpp"
#include "irk/geometry/proximity.hpp"

namespace irk::geometry {

std::vector<std::pair<std::string, std::string>> readSrdfDisabledPairs(const std::string& path) {
  const std::string text = readFileText(path, FileLimits::kUrdf, "an SRDF");
  tinyxml2::XMLDocument doc;
  if (doc.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS) {
    throw InputError(path + ": malformed XML: " + std::string(doc.ErrorStr() ? doc.ErrorStr() : "unknown error"));
  }
  const tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
  if (!robot) throw InputError(path + ": expected a <robot> root element (SRDF)");
  std::vector<std::pair<std::string, std::string>> pairs;
  int index = 0;
  for (const tinyxml2::XMLElement* e = robot->FirstChildElement("disable_collisions"); e;
       e = e->NextSiblingElement("disable_collisions")) {
    ++index;
    const char* a = e->Attribute("link1");
    const char* b = e->Attribute("link2");
    if (!a || !b) {
      throw InputError(path + ": <disable_collisions> #" + std::to_string(index) + " (line " +
                       std::to_string(e->GetLineNum()) + "): expected attributes link1 and link2");
    }
    pairs.emplace_back(a, b);
  }
  return pairs;
}

}  // namespace irk::geometry
