// `softfinger pitch`: the JSON contract {shape, k, beta, Ck, lambda} and its values against
// the library the command is built on.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>

#include "sim/cli_runner.hpp"
#include "softfinger/models/elliptical_patch.hpp"
#include "softfinger/models/limit_surface.hpp"
#include "softfinger/models/pressure_profile.hpp"
#include "softfinger/sim/cli_format.hpp"

namespace {

using nlohmann::json;
using softfinger::test::run_softfinger;
namespace models = softfinger::models;

// The JSON carries 17 significant digits (a round trip of the double), so the command's value
// and the library's agree to the last bit; 1e-12 leaves room only for text-conversion rounding
// and is far below any modelling difference (the paper's digits differ at 1e-5).
constexpr double kSameValue = 1e-12;

json pitch_json(const std::vector<std::string>& args) {
  std::vector<std::string> full{"pitch"};
  full.insert(full.end(), args.begin(), args.end());
  full.insert(full.end(), {"--format", "json"});
  const auto result = run_softfinger(full);
  EXPECT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(result.err, "");
  return json::parse(result.out);
}

TEST(CliPitch, HemicylinderJsonHasEveryKeyWithItsType) {
  const json j = pitch_json({"--shape", "hemicylinder", "--k", "4", "--beta", "2"});
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(j.size(), 5u) << j.dump();
  EXPECT_EQ(j.at("shape"), "hemicylinder");
  EXPECT_TRUE(j.at("k").is_number());
  EXPECT_TRUE(j.at("beta").is_number());
  EXPECT_TRUE(j.at("Ck").is_number());
  EXPECT_TRUE(j.at("lambda").is_number());
  EXPECT_EQ(j.at("k").get<double>(), 4.0);
  EXPECT_EQ(j.at("beta").get<double>(), 2.0);
}

TEST(CliPitch, HemicylinderLambdaEqualsRectanglePitch) {
  for (const auto& [k, beta] : {std::pair{"2", "1"}, {"4", "0.5"}, {"50", "3"}, {"1.5", "1"}}) {
    const json j = pitch_json({"--shape", "hemicylinder", "--k", k, "--beta", beta});
    EXPECT_NEAR(j.at("lambda").get<double>(),
                models::rectangle_pitch(std::stod(k), std::stod(beta)), kSameValue)
        << "k " << k << " beta " << beta;
    EXPECT_NEAR(j.at("Ck").get<double>(), models::rectangle_pressure_coefficient(std::stod(k)),
                kSameValue);
  }
}

TEST(CliPitch, HemicylinderBetaDefaultsToOne) {
  const json j = pitch_json({"--shape", "hemicylinder", "--k", "2"});
  EXPECT_EQ(j.at("beta").get<double>(), 1.0);
  EXPECT_NEAR(j.at("lambda").get<double>(), models::rectangle_pitch(2.0, 1.0), kSameValue);
}

TEST(CliPitch, HemisphereReportsBetaNullAndTheDiscPitch) {
  const json j = pitch_json({"--shape", "hemisphere", "--k", "2"});
  EXPECT_TRUE(j.at("beta").is_null());
  EXPECT_EQ(j.at("shape"), "hemisphere");
  EXPECT_NEAR(j.at("lambda").get<double>(), models::disc_pitch(2.0), kSameValue);
  EXPECT_NEAR(j.at("Ck").get<double>(), models::disc_pressure_coefficient(2.0), kSameValue);
  // An independent oracle: the Hertz disc's pitch is 3 pi / 16. The library integrates to
  // 1e-10 relative (QuadratureOptions), so 1e-9 is a real check of the number printed.
  EXPECT_NEAR(j.at("lambda").get<double>(), 3.0 * std::numbers::pi / 16.0, 1e-9);
}

TEST(CliPitch, UniformProfileKIsInfinityWrittenAsInf) {
  const json j = pitch_json({"--shape", "hemisphere", "--k", "inf"});
  EXPECT_EQ(j.at("k"), "inf");
  EXPECT_TRUE(std::isinf(softfinger::sim::number_from_json(j.at("k"))));
  // The uniform disc's pitch is 2/3 (closed form), same 1e-9 reasoning as above.
  EXPECT_NEAR(j.at("lambda").get<double>(), 2.0 / 3.0, 1e-9);
  EXPECT_NEAR(j.at("Ck").get<double>(), 1.0, 1e-12);
}

TEST(CliPitch, TextOutputNamesLambda) {
  const auto result = run_softfinger({"pitch", "--shape", "hemicylinder", "--k", "2"});
  EXPECT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.out.find("lambda"), std::string::npos) << result.out;
  EXPECT_NE(result.out.find(softfinger::sim::exact_number(models::rectangle_pitch(2.0, 1.0))),
            std::string::npos)
      << result.out;
}

TEST(CliPitch, EllipseJsonAddsTheAspectAndHasBetaNull) {
  const json j = pitch_json({"--shape", "ellipse", "--k", "2", "--aspect", "0.63"});
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(j.size(), 6u) << j.dump();
  EXPECT_EQ(j.at("shape"), "ellipse");
  EXPECT_TRUE(j.at("beta").is_null());
  EXPECT_EQ(j.at("aspect").get<double>(), 0.63);
  EXPECT_NEAR(j.at("lambda").get<double>(), models::ellipse_pitch(2.0, 0.63), kSameValue);
  EXPECT_NEAR(j.at("Ck").get<double>(), models::ellipse_pressure_coefficient(2.0), kSameValue);
  // The closed form of docs/model.md section 8, (3 pi / 16) (2/pi) E(m = 1 - 0.63^2); the
  // library converges to 1e-10 relative.
  const double closed = 3.0 * std::numbers::pi / 16.0 * 2.0 / std::numbers::pi *
                        std::comp_ellint_2(std::sqrt(1.0 - 0.63 * 0.63));
  EXPECT_NEAR(j.at("lambda").get<double>(), closed, 1e-9);
}

TEST(CliPitch, EllipseOfAspectOneIsTheDisc) {
  const json ellipse = pitch_json({"--shape", "ellipse", "--k", "4", "--aspect", "1"});
  const json disc = pitch_json({"--shape", "hemisphere", "--k", "4"});
  EXPECT_NEAR(ellipse.at("lambda").get<double>(), disc.at("lambda").get<double>(), 1e-14);
  EXPECT_FALSE(disc.contains("aspect")) << "the disc's JSON is unchanged";
}

TEST(CliPitch, EllipseTextNamesTheAspect) {
  const auto result = run_softfinger({"pitch", "--shape", "ellipse", "--k", "2", "--aspect", "0.5"});
  EXPECT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.out.find("shape   ellipse"), std::string::npos) << result.out;
  EXPECT_NE(result.out.find("aspect  0.5"), std::string::npos) << result.out;
  EXPECT_NE(result.out.find(softfinger::sim::exact_number(models::ellipse_pitch(2.0, 0.5))),
            std::string::npos)
      << result.out;
}

TEST(CliPitch, JsonIsDeterministic) {
  const std::vector<std::string> args{"pitch",  "--shape", "hemicylinder", "--k", "3",
                                      "--beta", "1.7",     "--format",     "json"};
  const auto first = run_softfinger(args);
  const auto second = run_softfinger(args);
  EXPECT_EQ(first.exit_code, 0);
  EXPECT_EQ(first.out, second.out);
}

}  // namespace
