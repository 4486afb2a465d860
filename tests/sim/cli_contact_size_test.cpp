// `softfinger contact-size`: a = c N^gamma from a fit or from Hertz, text (metres) and JSON.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>

#include "sim/cli_runner.hpp"
#include "softfinger/models/contact_size.hpp"

namespace {

using nlohmann::json;
using softfinger::test::run_softfinger;
namespace models = softfinger::models;

// 17 significant digits printed: relative 1e-12 allows only the text round trip.
constexpr double kSameRelative = 1e-12;

double text_metres(const std::vector<std::string>& args) {
  const auto result = run_softfinger(args);
  EXPECT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(result.err, "");
  std::size_t used = 0;
  const double value = std::stod(result.out, &used);
  EXPECT_EQ(result.out.substr(used), "\n") << "text output is the number alone";
  return value;
}

TEST(CliContactSize, FitTextIsTheHalfWidthInMetres) {
  // The published silicone hemisphere fit of docs/model.md section 3: gamma 0.2569, c 3.49 mm/N^g.
  const double a = text_metres({"contact-size", "--shape", "hemisphere", "--force", "5", "--c",
                                "0.00349", "--gamma", "0.2569"});
  const double expected = 0.00349 * std::pow(5.0, 0.2569);
  EXPECT_NEAR(a, expected, kSameRelative * expected);
}

TEST(CliContactSize, HertzHemisphereMatchesTheLibraryAndTheClosedForm) {
  // The project's default tip: R = 10 mm, E = 1 MPa, nu = 0.5, N = 2 N.
  const double a = text_metres({"contact-size", "--shape", "hemisphere", "--force", "2", "--radius",
                                "0.01", "--modulus", "1e6", "--poisson", "0.5"});
  const auto law = models::ContactSizeLaw::hertz_hemisphere(0.01, 1e6, 0.5);
  EXPECT_NEAR(a, law.half_width(2.0), kSameRelative * a);
  const double e_star = 1e6 / (1.0 - 0.25);
  // a = (3 N R / (4 E*))^(1/3): an oracle independent of the library's c and gamma; the
  // library's pow of a pow may differ from cbrt by a few ulps, hence 1e-12 relative.
  EXPECT_NEAR(a, std::cbrt(3.0 * 2.0 * 0.01 / (4.0 * e_star)), 1e-12 * a);
}

TEST(CliContactSize, HertzHemicylinderNeedsTheLengthAndMatchesLineContact) {
  const double a =
      text_metres({"contact-size", "--shape", "hemicylinder", "--force", "2", "--radius", "0.01",
                   "--modulus", "1e6", "--poisson", "0.5", "--length", "0.02"});
  const double e_star = 1e6 / (1.0 - 0.25);
  const double expected = std::sqrt(4.0 * 2.0 * 0.01 / (std::numbers::pi * 0.02 * e_star));
  EXPECT_NEAR(a, expected, 1e-12 * expected);
}

TEST(CliContactSize, ZeroForceGivesZeroSize) {
  EXPECT_EQ(text_metres({"contact-size", "--shape", "hemicylinder", "--force", "0", "--c", "0.004",
                         "--gamma", "0.5"}),
            0.0);
}

TEST(CliContactSize, JsonHasShapeForceCGammaAndA) {
  const auto result =
      run_softfinger({"contact-size", "--shape", "hemisphere", "--force", "3", "--radius", "0.01",
                      "--modulus", "1e6", "--poisson", "0.5", "--format", "json"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const json j = json::parse(result.out);
  EXPECT_EQ(j.size(), 5u) << j.dump();
  EXPECT_EQ(j.at("shape"), "hemisphere");
  for (const char* key : {"force", "c", "gamma", "a"}) EXPECT_TRUE(j.at(key).is_number()) << key;
  EXPECT_EQ(j.at("force").get<double>(), 3.0);
  const auto law = models::ContactSizeLaw::hertz_hemisphere(0.01, 1e6, 0.5);
  EXPECT_NEAR(j.at("c").get<double>(), law.c, kSameRelative * law.c);
  EXPECT_NEAR(j.at("gamma").get<double>(), 1.0 / 3.0, 1e-15);
  // a = c N^gamma: the JSON is self-consistent.
  const double a = j.at("a").get<double>();
  EXPECT_NEAR(a, j.at("c").get<double>() * std::pow(3.0, j.at("gamma").get<double>()), 1e-12 * a);
}

}  // namespace
