// The bad-input contract of every `softfinger` subcommand (common.md): exit code 2, nothing on
// stdout, and exactly ONE line on stderr that names the offending argument.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "sim/cli_runner.hpp"

namespace {

using softfinger::test::run_softfinger;

struct BadInput {
  std::string label;              // test name suffix
  std::vector<std::string> args;  // the command line after `softfinger`
  std::string names;              // what the stderr line must mention
};

void PrintTo(const BadInput& input, std::ostream* os) { *os << input.label; }

class BadInputTest : public ::testing::TestWithParam<BadInput> {};

TEST_P(BadInputTest, ExitsTwoWithOneLineNamingTheArgument) {
  const BadInput& input = GetParam();
  const auto result = run_softfinger(input.args);
  EXPECT_EQ(result.exit_code, 2) << result.err;
  EXPECT_EQ(result.out, "");
  const auto lines = result.error_lines();
  ASSERT_EQ(lines.size(), 1u) << result.err;
  EXPECT_NE(lines[0].find(input.names), std::string::npos)
      << "stderr line '" << lines[0] << "' does not name " << input.names;
}

const std::vector<BadInput> kBadInputs{
    // shape factor k
    {"pitch_k_zero", {"pitch", "--shape", "hemicylinder", "--k", "0"}, "--k"},
    {"pitch_k_negative", {"pitch", "--shape", "hemicylinder", "--k=-1"}, "--k"},
    {"pitch_k_nan", {"pitch", "--shape", "hemisphere", "--k", "nan"}, "--k"},
    {"pitch_k_not_a_number", {"pitch", "--shape", "hemisphere", "--k", "two"}, "--k"},
    {"limit_surface_k_zero", {"limit-surface", "--shape", "hemisphere", "--k", "0"}, "--k"},
    {"limit_surface_k_nan", {"limit-surface", "--shape", "hemicylinder", "--k", "NaN"}, "--k"},
    // numbers a double cannot hold, and empty values (they would arrive as inf or 0)
    {"pitch_k_overflows", {"pitch", "--shape", "hemicylinder", "--k", "1e400"}, "--k"},
    {"pitch_k_5000_digits", {"pitch", "--shape", "hemicylinder", "--k", std::string(5000, '7')}, "--k"},
    {"pinch_grip_force_underflows", {"pinch", "--fingertip", "hemisphere", "--grip-force=1e-400"}, "--grip-force"},
    {"limit_surface_cor_empty", {"limit-surface", "--shape", "hemisphere", "--k", "2", "--cor", ""}, "--cor"},
    // aspect ratio beta
    {"pitch_k_too_small_for_a_double", {"pitch", "--shape", "hemicylinder", "--k", "0.001"}, "--k"},
    {"limit_surface_k_too_small_for_a_double",
     {"limit-surface", "--shape", "hemisphere", "--k", "1e-4"},
     "--k"},
    {"pitch_beta_zero", {"pitch", "--shape", "hemicylinder", "--k", "2", "--beta", "0"}, "--beta"},
    {"pitch_beta_negative",
     {"pitch", "--shape", "hemicylinder", "--k", "2", "--beta=-2"},
     "--beta"},
    {"pitch_beta_nan", {"pitch", "--shape", "hemicylinder", "--k", "2", "--beta", "nan"}, "--beta"},
    {"pitch_beta_for_disc",
     {"pitch", "--shape", "hemisphere", "--k", "2", "--beta", "2"},
     "--beta"},
    {"limit_surface_beta_zero",
     {"limit-surface", "--shape", "hemicylinder", "--k", "2", "--beta", "0"},
     "--beta"},
    // shape
    {"pitch_unknown_shape", {"pitch", "--shape", "cube", "--k", "2"}, "--shape"},
    {"limit_surface_unknown_shape", {"limit-surface", "--shape", "sphere", "--k", "2"}, "--shape"},
    {"contact_size_unknown_shape",
     {"contact-size", "--shape", "cone", "--force", "1", "--c", "0.004", "--gamma", "0.25"},
     "--shape"},
    // missing values and options
    {"pitch_k_value_missing", {"pitch", "--shape", "hemicylinder", "--k"}, "--k"},
    {"pitch_shape_missing", {"pitch", "--k", "2"}, "--shape"},
    {"limit_surface_cor_value_missing",
     {"limit-surface", "--shape", "hemicylinder", "--k", "2", "--cor"},
     "--cor"},
    {"contact_size_force_missing",
     {"contact-size", "--shape", "hemisphere", "--c", "0.004", "--gamma", "0.25"},
     "--force"},
    {"contact_size_gamma_missing",
     {"contact-size", "--shape", "hemisphere", "--force", "1", "--c", "0.004"},
     "--gamma"},
    {"contact_size_no_law", {"contact-size", "--shape", "hemisphere", "--force", "1"}, "--radius"},
    {"contact_size_cylinder_length_missing",
     {"contact-size", "--shape", "hemicylinder", "--force", "1", "--radius", "0.01", "--modulus",
      "1e6", "--poisson", "0.5"},
     "--length"},
    // contact size values
    {"contact_size_negative_force",
     {"contact-size", "--shape", "hemisphere", "--force=-1", "--c", "0.004", "--gamma", "0.25"},
     "--force"},
    {"contact_size_nan_force",
     {"contact-size", "--shape", "hemisphere", "--force", "nan", "--c", "0.004", "--gamma", "0.25"},
     "--force"},
    {"contact_size_gamma_out_of_range",
     {"contact-size", "--shape", "hemisphere", "--force", "1", "--c", "0.004", "--gamma", "0.5"},
     "gamma"},
    {"contact_size_poisson_out_of_range",
     {"contact-size", "--shape", "hemisphere", "--force", "1", "--radius", "0.01", "--modulus",
      "1e6", "--poisson", "0.7"},
     "--poisson"},
    {"contact_size_fit_and_hertz",
     {"contact-size", "--shape", "hemisphere", "--force", "1", "--c", "0.004", "--gamma", "0.25",
      "--radius", "0.01"},
     "--radius"},
    // limit-surface specifics
    {"limit_surface_negative_cor",
     {"limit-surface", "--shape", "hemicylinder", "--k", "2", "--cor", "0.5", "-1"},
     "--cor"},
    {"limit_surface_one_point",
     {"limit-surface", "--shape", "hemicylinder", "--k", "2", "--points", "1"},
     "--points"},
    {"limit_surface_points_with_cor",
     {"limit-surface", "--shape", "hemicylinder", "--k", "2", "--cor", "1", "--points", "5"},
     "--points"},
    {"limit_surface_too_many_points",
     {"limit-surface", "--shape", "hemicylinder", "--k", "2", "--points", "100000000"},
     "--points"},
    {"contact_size_length_for_disc",
     {"contact-size", "--shape", "hemisphere", "--force", "1", "--radius", "0.01", "--modulus",
      "1e6", "--poisson", "0.5", "--length", "0.02"},
     "--length"},
    {"limit_surface_unknown_axis",
     {"limit-surface", "--shape", "hemicylinder", "--k", "2", "--axis", "z"},
     "--axis"},
    {"limit_surface_unknown_format",
     {"limit-surface", "--shape", "hemicylinder", "--k", "2", "--format", "xml"},
     "--format"},
    // an aspect ratio outside the integrated range, named as the option
    {"pitch_huge_beta", {"pitch", "--shape", "hemicylinder", "--k", "2", "--beta", "1e4"}, "--beta"},
    {"limit_surface_tiny_beta", {"limit-surface", "--shape", "hemicylinder", "--k", "2", "--beta", "1e-4"}, "--beta"},
    // the elliptical patch's aspect b/a: required, in (0, 1], and for the ellipse only
    {"pitch_ellipse_aspect_missing", {"pitch", "--shape", "ellipse", "--k", "2"}, "--aspect"},
    {"pitch_ellipse_aspect_zero", {"pitch", "--shape", "ellipse", "--k", "2", "--aspect", "0"}, "--aspect"},
    {"pitch_ellipse_aspect_negative", {"pitch", "--shape", "ellipse", "--k", "2", "--aspect=-0.5"}, "--aspect"},
    {"pitch_ellipse_aspect_above_one", {"pitch", "--shape", "ellipse", "--k", "2", "--aspect", "1.5"}, "--aspect"},
    {"pitch_ellipse_aspect_nan", {"pitch", "--shape", "ellipse", "--k", "2", "--aspect", "nan"}, "--aspect"},
    {"pitch_ellipse_aspect_not_a_number", {"pitch", "--shape", "ellipse", "--k", "2", "--aspect", "half"}, "--aspect"},
    {"pitch_ellipse_aspect_value_missing", {"pitch", "--shape", "ellipse", "--k", "2", "--aspect"}, "--aspect"},
    {"pitch_ellipse_k_zero", {"pitch", "--shape", "ellipse", "--k", "0", "--aspect", "0.5"}, "--k"},
    {"pitch_ellipse_with_beta", {"pitch", "--shape", "ellipse", "--k", "2", "--aspect", "0.5", "--beta", "2"}, "--beta"},
    {"pitch_aspect_for_hemicylinder", {"pitch", "--shape", "hemicylinder", "--k", "2", "--aspect", "0.5"}, "--aspect"},
    {"pitch_aspect_for_hemisphere", {"pitch", "--shape", "hemisphere", "--k", "2", "--aspect", "0.5"}, "--aspect"},
    {"limit_surface_ellipse_aspect_missing", {"limit-surface", "--shape", "ellipse", "--k", "2"}, "--aspect"},
    {"limit_surface_ellipse_aspect_above_one",
     {"limit-surface", "--shape", "ellipse", "--k", "2", "--aspect", "2"},
     "--aspect"},
    {"limit_surface_aspect_for_hemisphere",
     {"limit-surface", "--shape", "hemisphere", "--k", "2", "--aspect", "0.5"},
     "--aspect"},
    // a friction coefficient beyond any material (0 <= mu <= 10)
    {"pinch_huge_mu", {"pinch", "--fingertip", "hemisphere", "--mu", "1e9"}, "--mu"},
    {"simulate_huge_mu", {"simulate", "--scenario", "hold", "--fingertip", "hemisphere", "--mu", "11"}, "--mu"},
    // output format, figures
    {"tables_unknown_format", {"tables", "--format", "csv"}, "--format"},
    {"figure_unknown_name", {"figure", "fig9", "--out", "unused.png"}, "NAME"},
    {"figure_wrong_extension", {"figure", "pressure", "--out", "figure.jpg"}, "--out"},
    {"figure_no_extension", {"figure", "pressure", "--out", "figure"}, "--out"},
    {"figure_out_missing", {"figure", "pressure"}, "--out"},
    // the command line itself
    {"unknown_option", {"pitch", "--shape", "hemisphere", "--k", "2", "--kk", "3"}, "--kk"},
    {"unknown_subcommand", {"pinchh"}, "pinchh"},
    {"no_subcommand", {}, "subcommand"},
};

INSTANTIATE_TEST_SUITE_P(EveryCommand, BadInputTest, ::testing::ValuesIn(kBadInputs),
                         [](const auto& info) { return info.param.label; });

TEST(Help, PrintsUsageOnStdoutAndExitsZero) {
  const auto result = run_softfinger({"--help"});
  EXPECT_EQ(result.exit_code, 0);
  EXPECT_EQ(result.err, "");
  for (const char* command : {"tables", "pitch", "limit-surface", "contact-size", "figure"}) {
    EXPECT_NE(result.out.find(command), std::string::npos) << command << " missing from help";
  }
}

TEST(Help, ListsCommandsSortedByName) {
  // The registry sorts by name, so the help (and setup order) does not depend on link order.
  const auto result = run_softfinger({"--help"});
  std::size_t previous = 0;
  for (const char* command : {"contact-size", "figure", "limit-surface", "pitch", "tables"}) {
    const std::size_t at = result.out.find(std::string("  ") + command + " ");
    ASSERT_NE(at, std::string::npos) << command;
    EXPECT_GT(at, previous) << command;
    previous = at;
  }
}

TEST(Help, SubcommandHelpListsItsOptions) {
  const auto result = run_softfinger({"limit-surface", "--help"});
  EXPECT_EQ(result.exit_code, 0);
  for (const char* option :
       {"--shape", "--k", "--beta", "--aspect", "--axis", "--cor", "--points", "--format"}) {
    EXPECT_NE(result.out.find(option), std::string::npos) << option << " missing from help";
  }
}

}  // namespace
