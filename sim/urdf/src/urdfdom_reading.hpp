#pragma once
// Whether urdfdom reads a URDF's text as the loader's checks do (internal to sim/).
//
// The checks (urdf_check.hpp, urdf_extension.hpp) read the text with TinyXML2; urdfdom reads it
// with TinyXML 1. The two parsers disagree on some malformed or unusual text: an element name that
// starts with ':' is an element for TinyXML2 and an unknown node for TinyXML 1, a '<' followed by a
// space, an '&' that starts no entity, a byte that is not UTF-8. Where they disagree, urdfdom
// builds the model from elements and attributes that were never checked, or without ones that
// were, and says nothing. The specific cases above are refused earlier with their own messages
// (xml_entities.hpp, urdf_check.cpp); this comparison of the two readings is the net under them,
// so that a disagreement nobody has listed yet is refused too.
#include <string>

namespace softfinger::sim::detail {

// Throws std::invalid_argument "<source>:<line>: urdfdom's XML parser (TinyXML 1) reads this
// differently from the loader's checks: <what differs>" at the first element whose name,
// attributes (names and values, in order) or child elements differ between the two readings of
// `xml_text`; the line is TinyXML2's, of that element. Text and comments are not compared
// (neither urdfdom nor the checks read them). Text that TinyXML 1 cannot parse at all is left to
// urdfdom, which refuses it with its own message.
void require_urdfdom_reads_what_was_checked(const std::string& xml_text, const std::string& source);

}  // namespace softfinger::sim::detail
