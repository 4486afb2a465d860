// `softfinger figure NAME --out FILE`: every figure renders to PNG and SVG through gnuplot,
// and a missing gnuplot is an environment error (exit 1), not bad input (exit 2).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "sim/cli_runner.hpp"
#include "softfinger/sim/figures.hpp"

namespace {

using softfinger::test::read_whole_file;
using softfinger::test::run_softfinger;
using softfinger::test::TemporaryDirectory;
namespace fs = std::filesystem;

class CliFigure : public ::testing::TestWithParam<std::string> {};

TEST_P(CliFigure, RendersAPngImage) {
  TemporaryDirectory dir;
  const fs::path out = dir.path() / (GetParam() + ".png");
  const auto result = run_softfinger({"figure", GetParam(), "--out", out.string()});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(result.err, "");
  ASSERT_TRUE(fs::exists(out));
  const std::string bytes = read_whole_file(out);
  // A real PNG: the 8-byte signature, and more than a blank canvas (a few kB of plot).
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_GT(bytes.size(), 10000u);
}

TEST_P(CliFigure, RendersAnSvgImage) {
  TemporaryDirectory dir;
  const fs::path out = dir.path() / (GetParam() + ".svg");
  const auto result = run_softfinger({"figure", GetParam(), "--out", out.string()});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const std::string text = read_whole_file(out);
  EXPECT_NE(text.find("<svg"), std::string::npos);
  EXPECT_NE(text.find("</svg>"), std::string::npos) << "a complete document";
  // The figure's own title made it into the drawing (plain text, no enhanced markup), and
  // every series was drawn: gnuplot's SVG terminal opens a <g id="gnuplot_plot_..."> group
  // for each plotted series (and another for its key sample).
  const softfinger::sim::FigureSpec figure = softfinger::sim::build_figure(GetParam());
  EXPECT_NE(text.find(figure.title), std::string::npos);
  std::size_t series = 0;
  for (const auto& panel : figure.panels) series += panel.series.size();
  std::size_t groups = 0;
  for (auto at = text.find("<g id=\"gnuplot_plot_"); at != std::string::npos;
       at = text.find("<g id=\"gnuplot_plot_", at + 1)) {
    ++groups;
  }
  EXPECT_GE(groups, series);
}

INSTANTIATE_TEST_SUITE_P(EveryFigure, CliFigure,
                         ::testing::ValuesIn(softfinger::sim::figure_names()),
                         [](const auto& info) {
                           std::string name = info.param;
                           for (char& c : name) c = c == '-' ? '_' : c;
                           return name;
                         });

TEST(CliFigureTool, MissingGnuplotExitsOneWithOneLine) {
  TemporaryDirectory dir;
  const fs::path out = dir.path() / "pressure.png";
  const auto result = run_softfinger({"figure", "pressure", "--out", out.string()},
                                     {{"PATH", dir.path().string()}});
  EXPECT_EQ(result.exit_code, 1) << result.err;
  ASSERT_EQ(result.error_lines().size(), 1u) << result.err;
  EXPECT_NE(result.err.find("gnuplot"), std::string::npos) << result.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(CliFigureTool, UnwritableOutputIsAnEnvironmentError) {
  TemporaryDirectory dir;
  const fs::path out = dir.path() / "no-such-dir" / "pressure.png";
  const auto result = run_softfinger({"figure", "pressure", "--out", out.string()});
  EXPECT_EQ(result.exit_code, 1) << result.err;
  EXPECT_EQ(result.error_lines().size(), 1u) << result.err;
}

}  // namespace
