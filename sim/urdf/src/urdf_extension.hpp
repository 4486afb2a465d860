#pragma once
// The softfinger:* extension elements of a URDF file (documented in
// softfinger/sim/urdf_loader.hpp), read with TinyXML2 from the same text urdfdom parses.
// Internal to sim/: the loader checks them against urdfdom's model (links, joints, geometry).
#include <string>
#include <vector>

#include "softfinger/plugin/fingertip.hpp"
#include "softfinger/sim/urdf_loader.hpp"

namespace softfinger::sim::detail {

struct FingertipElement {
  int line = 0;  // in the file, for messages
  std::string link;
  // Validated with plugin::validate(); the axis is still in the link frame.
  plugin::FingertipDescription description;
};

struct DriveElement {
  int line = 0;
  std::string joint;
  JointDrive mode = JointDrive::passive;
};

struct UrdfExtension {
  std::vector<FingertipElement> fingertips;  // in file order, one per link at most
  std::vector<DriveElement> drives;          // in file order, one per joint at most
};

// Parses `xml_text` (the whole file; `source` names it in messages). Throws std::invalid_argument
//   "<source>: malformed XML at line <n>: <parser message>" for text that is not XML, and
//   "<source>: fingertip '<link>' (line <n>): <problem>" / "<source>: drive '<joint>' ..." for a
//   missing, unknown, unparsable or invalid attribute or a duplicate element.
UrdfExtension read_urdf_extension(const std::string& xml_text, const std::string& source);

}  // namespace softfinger::sim::detail
