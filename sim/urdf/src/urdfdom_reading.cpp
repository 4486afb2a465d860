#include "urdfdom_reading.hpp"

#include <tinyxml.h>
#include <tinyxml2.h>

#include <cstring>
#include <stdexcept>
#include <string>

namespace softfinger::sim::detail {
namespace {

// One element as read by both parsers, walked in step.
class ReadingComparison {
 public:
  explicit ReadingComparison(const std::string& source) : source_(source) {}

  // Both elements have the same name (the caller compared it).
  void compare(const TiXmlElement& urdfdom, const tinyxml2::XMLElement& checked) const {
    compare_attributes(urdfdom, checked);
    const TiXmlElement* u = urdfdom.FirstChildElement();
    const tinyxml2::XMLElement* c = checked.FirstChildElement();
    for (; u != nullptr && c != nullptr; u = u->NextSiblingElement(), c = c->NextSiblingElement()) {
      if (std::strcmp(u->Value(), c->Name()) != 0)
        differ(*c, std::string("where the checks read an element <") + c->Name() + ">, it reads <" + u->Value() + ">");
      compare(*u, *c);
    }
    if (c != nullptr) differ(*c, std::string("where the checks read an element <") + c->Name() + ">, it reads none");
    if (u != nullptr)
      differ(checked, std::string("inside <") + checked.Name() + "> it reads an element <" + u->Value() +
                          "> that the checks do not");
  }

 private:
  void compare_attributes(const TiXmlElement& urdfdom, const tinyxml2::XMLElement& checked) const {
    const TiXmlAttribute* u = urdfdom.FirstAttribute();
    const tinyxml2::XMLAttribute* c = checked.FirstAttribute();
    for (; u != nullptr && c != nullptr; u = u->Next(), c = c->Next()) {
      if (std::strcmp(u->Name(), c->Name()) != 0 || std::strcmp(u->Value(), c->Value()) != 0)
        differ(checked, std::string("attribute ") + c->Name() + "=\"" + c->Value() + "\" of <" + checked.Name() +
                            "> read as " + u->Name() + "=\"" + u->Value() + "\"");
    }
    if (c != nullptr)
      differ(checked, std::string("attribute '") + c->Name() + "' of <" + checked.Name() + "> that it does not see");
    if (u != nullptr)
      differ(checked, std::string("attribute '") + u->Name() + "' of <" + checked.Name() +
                          "> that the checks do not see");
  }

  [[noreturn]] void differ(const tinyxml2::XMLElement& at, const std::string& what) const {
    throw std::invalid_argument(source_ + ":" + std::to_string(at.GetLineNum()) +
                                ": urdfdom's XML parser (TinyXML 1) reads this differently from the loader's "
                                "checks (TinyXML2): " + what);
  }

  const std::string& source_;
};

}  // namespace

void require_urdfdom_reads_what_was_checked(const std::string& xml_text, const std::string& source) {
  // As urdf::parseURDF reads it: TiXmlDocument::Parse of the C string, default encoding.
  TiXmlDocument urdfdom_document;
  urdfdom_document.Parse(xml_text.c_str());
  const TiXmlElement* urdfdom_robot = urdfdom_document.FirstChildElement("robot");
  if (urdfdom_document.Error() || urdfdom_robot == nullptr) return;  // urdfdom refuses it itself

  tinyxml2::XMLDocument checked_document;
  checked_document.Parse(xml_text.c_str(), xml_text.size());
  const tinyxml2::XMLElement* checked_robot = checked_document.FirstChildElement("robot");
  if (checked_document.Error() || checked_robot == nullptr)
    throw std::invalid_argument(source + ": urdfdom's XML parser (TinyXML 1) reads a <robot> that the loader's "
                                "checks (TinyXML2) do not");
  ReadingComparison(source).compare(*urdfdom_robot, *checked_robot);
}

}  // namespace softfinger::sim::detail
