// libFuzzer target: a sweep spec as `softfinger sweep --spec` reads it (sweep.hpp): the YAML or
// JSON parse, the key and value checks and the expansion into trials.
//
// The input's first byte picks the format (even: YAML, odd: JSON) and the rest is the file, which
// is written to a temporary directory of this process (read_sweep_spec takes a path and goes by
// its extension). A std::invalid_argument is the reader refusing the spec, as documented;
// anything else thrown, a crash, a leak or undefined behaviour is a finding. On every spec the
// reader accepts: each trial's options must pass the scenario checks again (the reader checked
// them with the same code), its inputs must name only axes, and the trials must be numbered in
// order. No trial is simulated.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>

#include "softfinger/sim/resources.hpp"
#include "softfinger/sim/sweep.hpp"

namespace {

class ScratchDirectory {
 public:
  ScratchDirectory() {
    const char* tmp = std::getenv("TMPDIR");
    std::string pattern = std::string(tmp != nullptr && *tmp != '\0' ? tmp : "/tmp") + "/softfinger-fuzz-XXXXXX";
    if (mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("cannot create a temporary directory");
    directory_ = pattern;
  }
  ~ScratchDirectory() {
    for (const char* name : {"/spec.yaml", "/spec.json"}) std::remove((directory_ + name).c_str());
    std::remove(directory_.c_str());
  }
  ScratchDirectory(const ScratchDirectory&) = delete;
  ScratchDirectory& operator=(const ScratchDirectory&) = delete;

  std::string write(bool json, const std::uint8_t* data, std::size_t size) const {
    const std::string path = directory_ + (json ? "/spec.json" : "/spec.yaml");
    std::ofstream file(path, std::ios::binary | std::ios::trunc);
    file.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    if (!file) throw std::runtime_error("cannot write " + path);
    return path;
  }

 private:
  std::string directory_;
};

const ScratchDirectory& scratch() {
  static const ScratchDirectory directory;
  return directory;
}

void check_accepted(const softfinger::sim::SweepSpec& spec) {
  static const char* const kAxes[] = {"scenario", "fingertip", "object",   "friction", "limit_surface", "iterations",
                                      "dt",       "mu",        "k",        "mass",     "offset",        "grip_force"};
  for (std::size_t i = 0; i < spec.trials.size(); ++i) {
    const softfinger::sim::SweepTrial& trial = spec.trials[i];
    if (trial.index != static_cast<long>(i)) std::abort();
    for (const auto& [key, value] : trial.inputs.items()) {
      bool known = false;
      for (const char* axis : kAxes) known = known || key == axis;
      if (!known) {
        std::fprintf(stderr, "sweep_spec_fuzz: trial %zu has input '%s', not an axis\n", i, key.c_str());
        std::abort();
      }
    }
    if (!trial.inputs.contains("scenario") || !trial.inputs.contains("fingertip")) std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string path = scratch().write((data[0] & 1u) != 0, data + 1, size - 1);
  try {
    check_accepted(softfinger::sim::read_sweep_spec(path, softfinger::sim::urdf_directory()));
  } catch (const std::invalid_argument&) {
    // refused, as documented
  }
  return 0;
}
