#pragma once
// A check of a URDF's standard elements, made with TinyXML2 before urdfdom sees the text
// (internal to sim/). urdfdom drops what it cannot read with an "Error:" line and goes on (a
// collision with a box of size "nan 0.01 0.01" simply disappears, a NaN mass reads as 0), and it
// leaks on a joint cycle; so everything it would drop or misread is refused here first.
//
// Refused, each with one message "<source>:<line>: <link or joint '<name>'>: <problem>":
//   - text that is not UTF-8, an '&' that starts no entity reference, a '<' followed by white
//     space (urdfdom's TinyXML 1 would read another document than this check: xml_entities.hpp);
//   - no <robot> root; a link or joint without a name, or a name used twice;
//   - any number (origin xyz / rpy, inertial mass and inertia, box size, cylinder radius and
//     length, sphere radius, mesh scale, joint axis, limit, mimic, dynamics, safety_controller,
//     calibration) that is missing where required, not a number, NaN or infinite, or the wrong
//     count; a geometry that is not exactly one of box, cylinder, sphere, mesh, or has a size
//     <= 0 (a mesh scale too); a mesh without a filename (or an empty one); a zero joint axis;
//   - an unknown joint type; a revolute or prismatic joint without <limit effort velocity>;
//   - a joint whose parent or child is not a link, a link that is the child of two joints, and
//     a tree without exactly one root or with links not reachable from it (a cycle).
#include <string>

namespace softfinger::sim::detail {

// Throws std::invalid_argument as above. `xml_text` must already be well-formed XML (the
// extension reader refuses text that is not).
void check_urdf_structure(const std::string& xml_text, const std::string& source);

}  // namespace softfinger::sim::detail
