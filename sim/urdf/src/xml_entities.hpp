#pragma once
// The entity references and tags of a URDF's text, checked before urdfdom reads it (internal to
// sim/): where urdfdom's TinyXML 1 and the check's TinyXML2 would read different documents.
#include <string>

namespace softfinger::sim::detail {

// Throws std::invalid_argument "<source>:<line>: '&' that starts no XML entity reference ..."
// for an '&' in an attribute value or element text that does not start one of XML's five named
// entities (&amp; &lt; &gt; &quot; &apos;) or a numeric character reference (&#65; or &#x41;).
// urdfdom's TinyXML 1 drops such an '&' (name="o&e" reads as "oe"; "&AMP;" as "AMP;") where the
// TinyXML2 check keeps it, so the model would be built from names that were not checked.
// Also refused: a '<' followed by white space, which TinyXML2 reads as an element ("< axis/>" as
// <axis/>) and TinyXML 1 as text (the element dropped).
// Comments, CDATA sections, processing instructions and declarations are not entity-processed
// by either parser and are skipped.
void require_known_entities(const std::string& xml_text, const std::string& source);

}  // namespace softfinger::sim::detail
