#include "urdf_check.hpp"

#include <tinyxml2.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "xml_entities.hpp"

namespace softfinger::sim::detail {
namespace {

using tinyxml2::XMLElement;

// Messages name the file, the line and the link or joint the element belongs to.
class Checker {
 public:
  explicit Checker(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const XMLElement& at, const std::string& owner, const std::string& problem) const {
    throw std::invalid_argument(source_ + ":" + std::to_string(at.GetLineNum()) + ": " + owner + ": " + problem);
  }

  // The numbers of attribute `name` of `element`: exactly `count` finite numbers (any count if 0).
  std::vector<double> numbers(const XMLElement& element, const char* name, std::size_t count, const std::string& owner,
                              bool required) const {
    const char* text = element.Attribute(name);
    if (text == nullptr) {
      if (required)
        fail(element, owner, std::string("<") + element.Name() + "> needs attribute '" + name + "'");
      return {};
    }
    std::vector<double> values;
    std::istringstream words(text);
    for (std::string word; words >> word;) {
      double value = 0.0;
      const char* begin = word.data() + (word.size() > 1 && word[0] == '+' ? 1 : 0);  // "+0.5", as urdfdom reads it
      const char* end = word.data() + word.size();
      const auto [ptr, error] = std::from_chars(begin, end, value);
      if (error != std::errc() || ptr != end || !std::isfinite(value))
        fail(element, owner,
             std::string("<") + element.Name() + " " + name + "=\"" + text + "\">: not a finite number ('" + word + "')");
      values.push_back(value);
    }
    if (count != 0 && values.size() != count)
      fail(element, owner,
           std::string("<") + element.Name() + " " + name + "=\"" + text + "\">: needs " + std::to_string(count) +
               " numbers (got " + std::to_string(values.size()) + ")");
    return values;
  }

  double number(const XMLElement& element, const char* name, const std::string& owner, bool required) const {
    const std::vector<double> v = numbers(element, name, 1, owner, required);
    return v.empty() ? 0.0 : v[0];
  }

  void positive(const XMLElement& element, const char* name, const std::string& owner) const {
    for (const double v : numbers(element, name, 0, owner, true))
      if (!(v > 0.0)) fail(element, owner, std::string("<") + element.Name() + " " + name + ">: must be > 0");
  }

  void origin(const XMLElement& parent, const std::string& owner) const {
    for (const XMLElement* o = parent.FirstChildElement("origin"); o != nullptr; o = o->NextSiblingElement("origin")) {
      numbers(*o, "xyz", 3, owner, false);
      numbers(*o, "rpy", 3, owner, false);
    }
  }

  void geometry(const XMLElement& parent, const std::string& owner) const {
    const XMLElement* g = parent.FirstChildElement("geometry");
    if (g == nullptr) fail(parent, owner, std::string("<") + parent.Name() + "> needs a <geometry>");
    int shapes = 0;
    for (const XMLElement* s = g->FirstChildElement(); s != nullptr; s = s->NextSiblingElement()) {
      const std::string_view kind = s->Name();
      ++shapes;
      if (kind == "box") {
        numbers(*s, "size", 3, owner, true);
        positive(*s, "size", owner);
      } else if (kind == "cylinder") {
        positive(*s, "radius", owner);
        positive(*s, "length", owner);
      } else if (kind == "sphere") {
        positive(*s, "radius", owner);
      } else if (kind == "mesh") {
        const char* file = s->Attribute("filename");
        if (file == nullptr || std::string_view(file).find_first_not_of(" \t\r\n") == std::string_view::npos)
          fail(*s, owner, "<mesh> needs a filename");
        // Named like the loader's mesh errors; a negative scale would mirror the mesh (and turn
        // its triangles inside out), a zero one flatten it.
        const std::string mesh_owner = owner + ": mesh '" + file + "'";
        numbers(*s, "scale", 3, mesh_owner, false);
        if (s->Attribute("scale") != nullptr) positive(*s, "scale", mesh_owner);
      } else {
        fail(*s, owner, "unknown geometry <" + std::string(kind) + "> (expected box, cylinder, sphere or mesh)");
      }
    }
    if (shapes != 1) fail(*g, owner, "<geometry> needs exactly one shape (got " + std::to_string(shapes) + ")");
  }

  void link(const XMLElement& l, const std::string& owner) const {
    for (const XMLElement* i = l.FirstChildElement("inertial"); i != nullptr; i = i->NextSiblingElement("inertial")) {
      origin(*i, owner);
      const XMLElement* mass = i->FirstChildElement("mass");
      if (mass == nullptr) fail(*i, owner, "<inertial> needs a <mass>");
      if (number(*mass, "value", owner, true) < 0.0) fail(*mass, owner, "<mass value>: must be >= 0");
      const XMLElement* inertia = i->FirstChildElement("inertia");
      if (inertia == nullptr) fail(*i, owner, "<inertial> needs an <inertia>");
      for (const char* name : {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"}) number(*inertia, name, owner, true);
    }
    for (const char* part : {"visual", "collision"})
      for (const XMLElement* p = l.FirstChildElement(part); p != nullptr; p = p->NextSiblingElement(part)) {
        origin(*p, owner);
        geometry(*p, owner);
      }
  }

  void joint(const XMLElement& j, const std::string& owner) const {
    const char* type_text = j.Attribute("type");
    const std::string type = type_text ? type_text : "";
    static const std::set<std::string, std::less<>> kTypes = {"revolute", "continuous", "prismatic",
                                                               "fixed",    "floating",   "planar"};
    if (kTypes.count(type) == 0)
      fail(j, owner, "unknown type '" + type + "' (expected revolute, continuous, prismatic, fixed, floating or planar)");
    origin(j, owner);
    if (const XMLElement* axis = j.FirstChildElement("axis")) {
      const std::vector<double> a = numbers(*axis, "xyz", 3, owner, false);
      if (!a.empty() && a[0] == 0.0 && a[1] == 0.0 && a[2] == 0.0) fail(*axis, owner, "<axis xyz>: must not be zero");
    }
    const XMLElement* limit = j.FirstChildElement("limit");
    if (limit != nullptr) {
      number(*limit, "lower", owner, false);
      number(*limit, "upper", owner, false);
    }
    if (type == "revolute" || type == "prismatic") {
      if (limit == nullptr) fail(j, owner, "a " + type + " joint needs <limit effort velocity>");
      number(*limit, "effort", owner, true);
      number(*limit, "velocity", owner, true);
    } else if (limit != nullptr) {
      number(*limit, "effort", owner, false);
      number(*limit, "velocity", owner, false);
    }
    if (const XMLElement* mimic = j.FirstChildElement("mimic")) {
      number(*mimic, "multiplier", owner, false);
      number(*mimic, "offset", owner, false);
    }
    if (const XMLElement* dynamics = j.FirstChildElement("dynamics")) {
      number(*dynamics, "damping", owner, false);
      number(*dynamics, "friction", owner, false);
    }
    if (const XMLElement* safety = j.FirstChildElement("safety_controller"))
      for (const char* name : {"soft_lower_limit", "soft_upper_limit", "k_position", "k_velocity"})
        number(*safety, name, owner, false);
    if (const XMLElement* calibration = j.FirstChildElement("calibration"))
      for (const char* name : {"rising", "falling"}) number(*calibration, name, owner, false);
  }

 private:
  std::string source_;
};

std::string quoted(const char* kind, const std::string& name) { return std::string(kind) + " '" + name + "'"; }

// Length of the UTF-8 sequence that starts at text[i] (RFC 3629: no overlong forms, no
// surrogates, nothing above U+10FFFF), or 0 if it is not one.
std::size_t utf8_sequence_length(const std::string& text, std::size_t i) {
  const auto byte = [&](std::size_t k) { return k < text.size() ? static_cast<unsigned char>(text[k]) : 0u; };
  const auto continuation = [&](std::size_t k) { return (byte(k) & 0xC0u) == 0x80u; };
  const unsigned lead = byte(i);
  if (lead < 0x80u) return 1;
  if (lead >= 0xC2u && lead <= 0xDFu) return continuation(i + 1) ? 2 : 0;
  if (lead >= 0xE0u && lead <= 0xEFu) {
    const unsigned second = byte(i + 1);
    const bool allowed = lead == 0xE0u ? second >= 0xA0u : lead == 0xEDu ? second < 0xA0u : true;
    return allowed && continuation(i + 1) && continuation(i + 2) ? 3 : 0;
  }
  if (lead >= 0xF0u && lead <= 0xF4u) {
    const unsigned second = byte(i + 1);
    const bool allowed = lead == 0xF0u ? second >= 0x90u : lead == 0xF4u ? second < 0x90u : true;
    return allowed && continuation(i + 1) && continuation(i + 2) && continuation(i + 3) ? 4 : 0;
  }
  return 0;
}

// urdfdom reads with TinyXML 1, which takes a byte that is not UTF-8 together with the bytes
// after it (an element's '<' among them) as one character, while TinyXML2 here sees the element:
// the two would read different documents, and the model would be built from the one not checked.
void require_utf8(const std::string& text, const std::string& source) {
  int line = 1;
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t length = utf8_sequence_length(text, i);
    if (length == 0) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02X", static_cast<unsigned char>(text[i]));
      throw std::invalid_argument(source + ":" + std::to_string(line) + ": not UTF-8 text (byte " + hex + ")");
    }
    if (text[i] == '\n') ++line;
    i += length;
  }
}

}  // namespace

void check_urdf_structure(const std::string& xml_text, const std::string& source) {
  require_utf8(xml_text, source);
  require_known_entities(xml_text, source);
  tinyxml2::XMLDocument document;
  if (document.Parse(xml_text.c_str(), xml_text.size()) != tinyxml2::XML_SUCCESS)
    throw std::invalid_argument(source + ": malformed XML at line " + std::to_string(document.ErrorLineNum()) + ": " +
                                document.ErrorStr());
  const XMLElement* robot = document.RootElement();
  if (robot == nullptr || std::strcmp(robot->Name(), "robot") != 0)
    throw std::invalid_argument(source + ": not a URDF (the root element must be <robot>)");
  const Checker check(source);

  std::map<std::string, const XMLElement*, std::less<>> links;
  for (const XMLElement* l = robot->FirstChildElement("link"); l != nullptr; l = l->NextSiblingElement("link")) {
    const char* name = l->Attribute("name");
    if (name == nullptr || *name == '\0') check.fail(*l, "link", "needs a name");
    if (!links.emplace(name, l).second) check.fail(*l, quoted("link", name), "a second link of that name");
    check.link(*l, quoted("link", name));
  }
  if (links.empty()) throw std::invalid_argument(source + ": a URDF needs at least one <link>");

  // The tree: each link the child of at most one joint, one root, everything reachable from it.
  std::set<std::string, std::less<>> joints;
  std::map<std::string, std::string, std::less<>> parent_of;        // child link -> parent link
  std::multimap<std::string, std::string, std::less<>> children_of;  // parent link -> child links
  for (const XMLElement* j = robot->FirstChildElement("joint"); j != nullptr; j = j->NextSiblingElement("joint")) {
    const char* name = j->Attribute("name");
    if (name == nullptr || *name == '\0') check.fail(*j, "joint", "needs a name");
    const std::string owner = quoted("joint", name);
    if (!joints.insert(name).second) check.fail(*j, owner, "a second joint of that name");
    check.joint(*j, owner);
    std::string ends[2];
    const char* tags[2] = {"parent", "child"};
    for (int e = 0; e < 2; ++e) {
      const XMLElement* end = j->FirstChildElement(tags[e]);
      const char* link = end != nullptr ? end->Attribute("link") : nullptr;
      if (link == nullptr) check.fail(*j, owner, std::string("needs <") + tags[e] + " link=\"...\">");
      if (links.count(link) == 0) check.fail(*end, owner, std::string(tags[e]) + " '" + link + "' is not a link");
      ends[e] = link;
    }
    if (!parent_of.emplace(ends[1], ends[0]).second)
      check.fail(*j, owner, "link '" + ends[1] + "' is already the child of another joint");
    children_of.emplace(ends[0], ends[1]);
  }
  std::vector<std::string> roots;
  for (const auto& [name, element] : links)
    if (parent_of.count(name) == 0) roots.push_back(name);
  if (roots.size() != 1) {
    std::string names;
    for (const std::string& r : roots) names += (names.empty() ? "'" : ", '") + r + "'";
    throw std::invalid_argument(source + ": the links form " +
                                (roots.empty() ? std::string("a cycle with no root link")
                                               : std::to_string(roots.size()) + " trees (roots " + names +
                                                     "); a URDF is one tree"));
  }
  std::set<std::string, std::less<>> reached{roots[0]};
  std::vector<std::string> frontier{roots[0]};
  while (!frontier.empty()) {
    const std::string link = frontier.back();
    frontier.pop_back();
    const auto [first, last] = children_of.equal_range(link);
    for (auto it = first; it != last; ++it)
      if (reached.insert(it->second).second) frontier.push_back(it->second);
  }
  for (const auto& [name, element] : links)
    if (reached.count(name) == 0)
      check.fail(*element, quoted("link", name), "not reachable from the root link '" + roots[0] + "' (a joint cycle)");
}

}  // namespace softfinger::sim::detail
