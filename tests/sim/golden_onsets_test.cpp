// Golden measured onsets (tests/data/golden_onsets.json), checked to 0.1 %, so that a change in
// the simulation's behaviour (plugin, loader, URDFs, scenarios) shows up as a failing test that
// says which scenario moved and by how much. The model-accuracy tests (scenario_*_test.cpp) say
// whether a result is right; this one says whether it changed.
//
// Refreshing on purpose (after a change whose effect is understood):
//   SOFTFINGER_UPDATE_GOLDEN=1 ./tests/sim_golden_onsets_test
// rewrites the file from this run (the test then passes); commit the diff with the change.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>

#include "scenario_test_support.hpp"

namespace softfinger::test {
namespace {

const std::string kGoldenFile = std::string(SOFTFINGER_TEST_DATA_DIR) + "/golden_onsets.json";
// 0.1 %. The runs are deterministic (same binary: bit-identical, tested in
// scenario_release_test), so anything above rounding is a change of behaviour.
constexpr double kTolerance = 1e-3;

struct GoldenCase {
  const char* name;
  sim::Scenario scenario;
  models::FingertipShape shape;
  double grip_force;     // 0: the scenario's default
  const char* quantity;  // the entry of `measured` that is kept
};

constexpr auto kCyl = models::FingertipShape::hemicylinder;
constexpr auto kSph = models::FingertipShape::hemisphere;
const GoldenCase kCases[] = {
    {"release/hemicylinder", sim::Scenario::release, kCyl, 0, "onset_grip_force"},
    {"release/hemisphere", sim::Scenario::release, kSph, 0, "onset_grip_force"},
    {"pivot/hemicylinder", sim::Scenario::pivot, kCyl, 0, "onset_grip_force"},
    {"pivot/hemisphere", sim::Scenario::pivot, kSph, 0, "onset_grip_force"},
    {"wrist-rotate/hemicylinder", sim::Scenario::wrist_rotate, kCyl, 4.0, "onset_angle_rad"},
    {"wrist-rotate/hemisphere", sim::Scenario::wrist_rotate, kSph, 8.0, "onset_angle_rad"},
    {"hold/hemicylinder", sim::Scenario::hold, kCyl, 5.0, "utilisation"},
    {"hold/hemisphere", sim::Scenario::hold, kSph, 5.0, "utilisation"},
    {"lift/hemicylinder", sim::Scenario::lift, kCyl, 5.0, "utilisation"},
    {"lift/hemisphere", sim::Scenario::lift, kSph, 5.0, "utilisation"},
};

double measure(const GoldenCase& c) {
  sim::ScenarioOptions o = scenario(c.scenario, c.shape);
  if (c.grip_force > 0) o.grip_force = c.grip_force;
  const sim::ScenarioResult r = sim::run_scenario(o);
  const sim::MainQuantity q = sim::main_quantity(r.outcome);
  if (q.key != c.quantity) throw std::logic_error("the scenario's main quantity is " + std::string(q.key));
  if (!q.measured) throw std::out_of_range(std::string(q.key) + " not measured");
  return *q.measured;
}

TEST(GoldenOnsets, MeasuredOnsetsUnchanged) {
  nlohmann::json measured = nlohmann::json::object();
  for (const GoldenCase& c : kCases)
    measured[c.name] = {{"quantity", c.quantity}, {"value", measure(c)}};

  const char* update = std::getenv("SOFTFINGER_UPDATE_GOLDEN");
  if (update != nullptr && std::string(update) == "1") {
    nlohmann::json file;
    file["comment"] =
        "Measured onsets of the grasp scenarios (tests/sim/golden_onsets_test.cpp), checked to "
        "0.1 %. Refresh on purpose with SOFTFINGER_UPDATE_GOLDEN=1 ./tests/sim_golden_onsets_test";
    file["onsets"] = measured;
    std::ofstream out(kGoldenFile);
    out << file.dump(2) << '\n';
    ASSERT_TRUE(out.good()) << "cannot write " << kGoldenFile;
    GTEST_SKIP() << "rewrote " << kGoldenFile;
  }

  std::ifstream in(kGoldenFile);
  ASSERT_TRUE(in.good()) << "missing " << kGoldenFile
                         << " (create it with SOFTFINGER_UPDATE_GOLDEN=1)";
  const nlohmann::json golden = nlohmann::json::parse(in).at("onsets");
  for (const GoldenCase& c : kCases) {
    SCOPED_TRACE(c.name);
    ASSERT_TRUE(golden.contains(c.name)) << c.name << " is not in " << kGoldenFile;
    const double expected = golden.at(c.name).at("value").get<double>();
    const double now = measured.at(c.name).at("value").get<double>();
    const double change = now / expected - 1.0;
    EXPECT_LE(std::abs(change), kTolerance)
        << c.name << ": " << c.quantity << " moved from " << expected << " to " << now << " ("
        << (change >= 0 ? "+" : "") << 100.0 * change
        << " %); if intended, refresh with SOFTFINGER_UPDATE_GOLDEN=1";
  }
}

}  // namespace
}  // namespace softfinger::test
