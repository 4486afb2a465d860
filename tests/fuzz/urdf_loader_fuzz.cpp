// libFuzzer target: a URDF file as `softfinger simulate --urdf` reads it, through the public
// loader (UrdfModel::load: the TinyXML2 check of the standard elements, urdfdom, then the
// softfinger:fingertip and softfinger:drive elements and the Bullet model).
//
// The input is the whole file. The loader takes a path, so each input is written to one file in
// a temporary directory of this process (removed at exit). It is loaded twice, as a gripper
// (fixed base, so kinematic drives are accepted) and as a free object; the gripper's fingertips
// are then registered with the soft-finger solver and the world is stepped once, so that what the
// loader accepted is also used. A std::invalid_argument or std::runtime_error is the loader
// refusing the file, as documented; anything else thrown, a crash, a leak or undefined behaviour
// is a finding.
//
// One more finding, checked on every file the loader accepts: urdfdom must have read the same
// document as the loader's own checks. The checks (urdf_check.hpp, beside the loader) read the
// text with TinyXML2 so that urdfdom never sees a number it would drop or misread; urdfdom reads
// it with TinyXML 1. Where the two parsers see different elements or attributes, urdfdom uses
// what was never checked, or drops what was, silently. Both trees are written out in one
// canonical form (elements and attributes, in order; neither reads text or comments) and compared.
#include <btBulletDynamicsCommon.h>
#include <console_bridge/console.h>
#include <tinyxml.h>
#include <tinyxml2.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>

#include "softfinger/plugin/soft_finger_solver.hpp"
#include "softfinger/sim/urdf_loader.hpp"

namespace {

// A directory of this process's own under $TMPDIR (or /tmp), holding the one input file.
class ScratchFile {
 public:
  ScratchFile() {
    const char* tmp = std::getenv("TMPDIR");
    std::string pattern = std::string(tmp != nullptr && *tmp != '\0' ? tmp : "/tmp") + "/softfinger-fuzz-XXXXXX";
    if (mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("cannot create a temporary directory");
    directory_ = pattern;
    path_ = directory_ + "/input.urdf";
  }
  ~ScratchFile() {
    std::remove(path_.c_str());
    std::remove(directory_.c_str());
  }
  ScratchFile(const ScratchFile&) = delete;
  ScratchFile& operator=(const ScratchFile&) = delete;

  const std::string& write(const std::uint8_t* data, std::size_t size) const {
    std::ofstream file(path_, std::ios::binary | std::ios::trunc);
    file.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    if (!file) throw std::runtime_error("cannot write " + path_);
    return path_;
  }

 private:
  std::string directory_;
  std::string path_;
};

// <name a="v" ...>children</name> for every element, from TinyXML 1 and from TinyXML2.
void write_canonical(const TiXmlElement& element, std::string& out) {
  out += "<" + std::string(element.Value());
  for (const TiXmlAttribute* a = element.FirstAttribute(); a != nullptr; a = a->Next())
    out += " " + std::string(a->Name()) + "=\"" + a->Value() + "\"";
  out += ">";
  for (const TiXmlElement* child = element.FirstChildElement(); child != nullptr; child = child->NextSiblingElement())
    write_canonical(*child, out);
  out += "</" + std::string(element.Value()) + ">";
}

void write_canonical(const tinyxml2::XMLElement& element, std::string& out) {
  out += "<" + std::string(element.Name());
  for (const tinyxml2::XMLAttribute* a = element.FirstAttribute(); a != nullptr; a = a->Next())
    out += " " + std::string(a->Name()) + "=\"" + a->Value() + "\"";
  out += ">";
  for (const tinyxml2::XMLElement* child = element.FirstChildElement(); child != nullptr;
       child = child->NextSiblingElement())
    write_canonical(*child, out);
  out += "</" + std::string(element.Name()) + ">";
}

// The <robot> element as urdfdom reads it (urdf::parseURDF: TiXmlDocument::Parse of the C string).
std::string robot_as_urdfdom_reads_it(const std::string& text) {
  TiXmlDocument document;
  document.Parse(text.c_str());
  const TiXmlElement* robot = document.FirstChildElement("robot");
  std::string out;
  if (!document.Error() && robot != nullptr) write_canonical(*robot, out);
  return out;
}

// The <robot> element as the loader's checks read it (XMLDocument::Parse of the whole text).
std::string robot_as_the_checks_read_it(const std::string& text) {
  tinyxml2::XMLDocument document;
  document.Parse(text.c_str(), text.size());
  const tinyxml2::XMLElement* robot = document.FirstChildElement("robot");
  std::string out;
  if (!document.Error() && robot != nullptr) write_canonical(*robot, out);
  return out;
}

// Aborts (a finding) when urdfdom's reading of an accepted file differs from the checks', and
// prints both around the first difference.
void require_urdfdom_read_what_was_checked(const std::string& text) {
  const std::string urdfdom = robot_as_urdfdom_reads_it(text);
  const std::string checked = robot_as_the_checks_read_it(text);
  if (urdfdom == checked) return;
  const std::size_t at =
      static_cast<std::size_t>(std::mismatch(urdfdom.begin(), urdfdom.end(), checked.begin(), checked.end()).first -
                               urdfdom.begin());
  const std::size_t from = at > 80 ? at - 80 : 0;
  std::fprintf(stderr,
               "urdf_loader_fuzz: the loader accepted a file that urdfdom (TinyXML 1) reads differently from "
               "its checks (TinyXML2), from character %zu of the canonical <robot>:\n  urdfdom: %s\n  checks:  %s\n",
               at, urdfdom.substr(from, 240).c_str(), checked.substr(from, 240).c_str());
  std::abort();
}

// One Bullet world with the soft-finger solver for the whole run: every model loaded into it is
// removed again when its UrdfModel goes out of scope.
struct World {
  btDefaultCollisionConfiguration configuration;
  btCollisionDispatcher dispatcher{&configuration};
  btDbvtBroadphase broadphase;
  softfinger::plugin::SoftFingerSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &configuration};

  World() { solver.attach(world); }
};

// The loader's documented ways of refusing a file are std::invalid_argument and
// std::runtime_error; only loading may throw them.
std::optional<softfinger::sim::UrdfModel> load_or_refuse(const std::string& path, btDiscreteDynamicsWorld& world,
                                                         const softfinger::sim::UrdfLoadOptions& options) {
  try {
    return softfinger::sim::UrdfModel::load(path, world, options);
  } catch (const std::invalid_argument&) {
  } catch (const std::runtime_error&) {
  }
  return std::nullopt;
}

softfinger::sim::UrdfLoadOptions gripper_options() {
  softfinger::sim::UrdfLoadOptions options;
  options.fixed_base = true;
  return options;
}

// What the scenarios do with a loaded gripper: its fingertips registered, the world stepped.
void use_gripper(const softfinger::sim::UrdfModel& gripper, World& w) {
  gripper.register_fingertips(w.solver);
  constexpr btScalar kStep = btScalar(1.0 / 1000);
  w.world.stepSimulation(kStep, 0, kStep);
}

// urdfdom's messages about what it dropped would fill the log; the comparison above sees the
// same thing. (The loader captures them with its own handler while it parses, then restores
// this one.)
bool silence_console_bridge() {
  console_bridge::noOutputHandler();
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool silenced = silence_console_bridge();
  static const ScratchFile scratch;
  static World world;
  (void)silenced;
  const std::string& path = scratch.write(data, size);
  bool accepted = false;
  if (const auto gripper = load_or_refuse(path, world.world, gripper_options())) {
    accepted = true;
    use_gripper(*gripper, world);
  }
  accepted = load_or_refuse(path, world.world, {}).has_value() || accepted;
  if (accepted) require_urdfdom_read_what_was_checked(std::string(reinterpret_cast<const char*>(data), size));
  return 0;
}
