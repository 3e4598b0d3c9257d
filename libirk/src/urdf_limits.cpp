// The URDF loader's joint limits: the file's, Drake's acceleration extension, and ModelOptions'.

#include "urdf_loader.hpp"

namespace irk {

using namespace urdf_detail;

JointLimits UrdfLoader::readLimits(const urdf::Joint& uj, JointType type) const {
  const std::string where = "joint '" + uj.name + "': <limit ";
  JointLimits limits;
  if (uj.limits) {
    const urdf::JointLimits& ul = *uj.limits;
    for (const auto& [name, value] :
         {std::pair<const char*, double>{"lower", ul.lower}, {"upper", ul.upper},
          {"velocity", ul.velocity}, {"effort", ul.effort}}) {
      if (!std::isfinite(value)) fail(where + name + ">: expected a finite number, got " + formatNumber(value));
    }
    if (type != JointType::kContinuous) {
      if (ul.lower > ul.upper) {
        fail(where + "lower upper>: lower " + formatNumber(ul.lower) + " is above upper " +
             formatNumber(ul.upper));
      }
      limits.lower = ul.lower;
      limits.upper = ul.upper;
    }
    if (ul.velocity <= 0.0) {
      fail(where + "velocity>: expected a velocity limit > 0, got " + formatNumber(ul.velocity));
    }
    limits.velocity = ul.velocity;
    if (ul.effort > 0.0) limits.effort = ul.effort;
  } else if (type != JointType::kContinuous) {
    fail("joint '" + uj.name + "': expected a <limit> element, got none");
  }
  return limits;
}

// Drake's URDF extension /robot/joint/limit/@drake:acceleration (urdfdom skips it): the joint's
// acceleration limit, unless ModelOptions gives one (applied after).
void UrdfLoader::applyDrakeAccelerations(RobotModel& model, const std::string& xml) const {
  if (xml.find("drake:acceleration") == std::string::npos) return;
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS || !doc.RootElement()) return;  // urdfdom read it
  for (const tinyxml2::XMLElement* joint = doc.RootElement()->FirstChildElement("joint"); joint;
       joint = joint->NextSiblingElement("joint")) {
    const tinyxml2::XMLElement* limit = joint->FirstChildElement("limit");
    const char* text = limit ? limit->Attribute("drake:acceleration") : nullptr;
    if (!text) continue;
    const std::string name = joint->Attribute("name") ? joint->Attribute("name") : "";
    const std::string where = "line " + std::to_string(limit->GetLineNum()) + ": joint '" + name +
                              "' <limit drake:acceleration=\"" + text + "\">";
    char* end = nullptr;
    const double value = std::strtod(text, &end);
    if (end == text || *end != '\0' || !(std::isfinite(value) && value > 0.0)) {
      fail(where + ": " + (end == text || *end != '\0' ? std::string("expected a number") : expectedPositive(value)));
    }
    const int index = model.jointIndex(name);
    if (index >= 0) model.joints_[index].limits.acceleration = value;
  }
}

void UrdfLoader::applyLimitOptions(RobotModel& model, const urdf::ModelInterface& urdf) const {
  detail::applyLimitOptions(
      model.joints_, options_, [&](const std::string& name) { return urdf.getJoint(name) != nullptr; }, source_);
}

}  // namespace irk
