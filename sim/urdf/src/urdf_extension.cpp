#include "urdf_extension.hpp"

#include <charconv>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include <tinyxml2.h>

#include "softfinger/models/fingertip_shape.hpp"

namespace softfinger::sim::detail {
namespace {

constexpr std::string_view kPrefix = "softfinger:";

// Reads the attributes of one extension element and remembers which ones were asked for, so
// that a misspelt attribute ("radus") is an error instead of a silently missing parameter.
class AttributeReader {
 public:
  AttributeReader(const tinyxml2::XMLElement& element, std::string context)
      : element_(element), context_(std::move(context)) {}

  [[noreturn]] void fail(const std::string& problem) const {
    throw std::invalid_argument(context_ + ": " + problem);
  }

  bool has(const char* name) const { return element_.Attribute(name) != nullptr; }

  std::string text(const char* name) {
    used_.insert(name);
    const char* value = element_.Attribute(name);
    if (value == nullptr) fail(std::string("missing attribute '") + name + "'");
    return value;
  }

  double number(const char* name) {
    const std::string value = text(name);
    return parse_number(name, value, value);
  }

  std::array<double, 3> vector3(const char* name) {
    const std::string value = text(name);
    std::istringstream words(value);
    std::array<double, 3> result{};
    std::string word;
    std::size_t count = 0;
    while (words >> word) {
      if (count == 3)
        fail(std::string("attribute '") + name + "': needs 3 numbers (got '" + value + "')");
      result[count++] = parse_number(name, word, value);
    }
    if (count != 3)
      fail(std::string("attribute '") + name + "': needs 3 numbers (got '" + value + "')");
    return result;
  }

  void reject_unknown_attributes() const {
    for (const tinyxml2::XMLAttribute* a = element_.FirstAttribute(); a != nullptr; a = a->Next())
      if (used_.count(a->Name()) == 0) fail(std::string("unknown attribute '") + a->Name() + "'");
  }

 private:
  // std::from_chars: locale-independent and strict (the whole word must be a number; "inf" is
  // accepted, which k needs).
  double parse_number(const char* name, const std::string& word, const std::string& whole) const {
    double value = 0.0;
    const char* end = word.data() + word.size();
    const auto [ptr, error] = std::from_chars(word.data(), end, value);
    if (error != std::errc() || ptr != end)
      fail(std::string("attribute '") + name + "': not a number (got '" + whole + "')");
    return value;
  }

  const tinyxml2::XMLElement& element_;
  std::string context_;
  std::set<std::string, std::less<>> used_;
};

std::string element_context(const std::string& source, std::string_view kind, const char* name,
                            int line) {
  std::ostringstream context;
  context << source << ": " << kind;
  if (name != nullptr) context << " '" << name << "'";
  context << " (line " << line << ")";
  return context.str();
}

plugin::ContactSizeSpec read_contact_size(AttributeReader& reader) {
  const bool hertz = reader.has("modulus") || reader.has("poisson");
  const bool fit = reader.has("c") || reader.has("gamma");
  if (hertz && fit)
    reader.fail("give either modulus and poisson (Hertz) or c and gamma (a fit), not both");
  if (!hertz && !fit)
    reader.fail(
        "missing contact size: attributes modulus and poisson (Hertz) or c and gamma (a fit)");
  if (hertz) {
    const double modulus = reader.number("modulus");
    return plugin::ContactSizeSpec::hertz(modulus, reader.number("poisson"));
  }
  const double c = reader.number("c");
  return plugin::ContactSizeSpec::fit(c, reader.number("gamma"));
}

FingertipElement read_fingertip(const tinyxml2::XMLElement& element, const std::string& source) {
  FingertipElement fingertip;
  fingertip.line = element.GetLineNum();
  AttributeReader reader(
      element, element_context(source, "fingertip", element.Attribute("link"), fingertip.line));
  fingertip.link = reader.text("link");
  if (fingertip.link.empty()) reader.fail("attribute 'link' is empty");

  plugin::FingertipDescription& d = fingertip.description;
  d.name = fingertip.link;
  try {
    d.shape = models::parse_fingertip_shape(reader.text("shape"));
  } catch (const std::invalid_argument& e) {
    reader.fail(std::string("attribute 'shape': ") + e.what());
  }
  d.radius = reader.number("radius");
  if (d.shape == models::FingertipShape::hemicylinder) {
    d.length = reader.number("length");
    d.axis = reader.vector3("axis");
  } else {
    if (reader.has("length") || reader.has("axis"))
      reader.fail("attributes 'length' and 'axis' are for a hemicylinder only");
  }
  d.mu = reader.number("mu");
  d.k = reader.number("k");
  d.contact_size = read_contact_size(reader);
  if (reader.has("limit_surface")) {  // optional: the ellipse unless it says integrated
    try {
      d.limit_surface = models::parse_limit_surface(reader.text("limit_surface"));
    } catch (const std::invalid_argument& e) {
      reader.fail(std::string("attribute 'limit_surface': ") + e.what());
    }
  }
  reader.reject_unknown_attributes();
  try {
    plugin::validate(d);
  } catch (const std::invalid_argument& e) {
    reader.fail(e.what());
  }
  return fingertip;
}

JointDrive parse_drive_mode(AttributeReader& reader) {
  const std::string mode = reader.text("mode");
  if (mode == "kinematic") return JointDrive::kinematic;
  if (mode == "effort") return JointDrive::effort;
  if (mode == "passive") return JointDrive::passive;
  reader.fail("attribute 'mode': must be kinematic, effort or passive (got '" + mode + "')");
}

DriveElement read_drive(const tinyxml2::XMLElement& element, const std::string& source) {
  DriveElement drive;
  drive.line = element.GetLineNum();
  AttributeReader reader(element,
                         element_context(source, "drive", element.Attribute("joint"), drive.line));
  drive.joint = reader.text("joint");
  if (drive.joint.empty()) reader.fail("attribute 'joint' is empty");
  drive.mode = parse_drive_mode(reader);
  reader.reject_unknown_attributes();
  return drive;
}

const tinyxml2::XMLElement& parse_robot(tinyxml2::XMLDocument& document,
                                        const std::string& xml_text, const std::string& source) {
  if (document.Parse(xml_text.c_str(), xml_text.size()) != tinyxml2::XML_SUCCESS) {
    std::ostringstream message;
    message << source << ": malformed XML at line " << document.ErrorLineNum() << ": "
            << document.ErrorStr();
    throw std::invalid_argument(message.str());
  }
  const tinyxml2::XMLElement* robot = document.FirstChildElement("robot");
  if (robot == nullptr) throw std::invalid_argument(source + ": not a URDF: no <robot> element");
  return *robot;
}

}  // namespace

UrdfExtension read_urdf_extension(const std::string& xml_text, const std::string& source) {
  tinyxml2::XMLDocument document;
  const tinyxml2::XMLElement& robot = parse_robot(document, xml_text, source);

  UrdfExtension extension;
  std::set<std::string, std::less<>> fingertip_links;
  std::set<std::string, std::less<>> driven_joints;
  for (const tinyxml2::XMLElement* e = robot.FirstChildElement(); e != nullptr;
       e = e->NextSiblingElement()) {
    const std::string_view name = e->Name();
    if (name.substr(0, kPrefix.size()) != kPrefix) continue;  // plain URDF: urdfdom's business
    const std::string_view kind = name.substr(kPrefix.size());
    if (kind == "fingertip") {
      FingertipElement fingertip = read_fingertip(*e, source);
      if (!fingertip_links.insert(fingertip.link).second)
        throw std::invalid_argument(
            element_context(source, "fingertip", fingertip.link.c_str(), fingertip.line) +
            ": a second fingertip element for the same link");
      extension.fingertips.push_back(std::move(fingertip));
    } else if (kind == "drive") {
      DriveElement drive = read_drive(*e, source);
      if (!driven_joints.insert(drive.joint).second)
        throw std::invalid_argument(
            element_context(source, "drive", drive.joint.c_str(), drive.line) +
            ": a second drive element for the same joint");
      extension.drives.push_back(std::move(drive));
    } else {
      throw std::invalid_argument(element_context(source, "element", e->Name(), e->GetLineNum()) +
                                  ": unknown softfinger element (fingertip, drive)");
    }
  }
  return extension;
}

}  // namespace softfinger::sim::detail
