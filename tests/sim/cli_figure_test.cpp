// `softfinger figure NAME --out FILE`: every figure renders to PNG and SVG through gnuplot,
// and a missing gnuplot is an environment error (exit 1), not bad input (exit 2).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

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
  // The message names the option and the file asked for, not a temporary file.
  EXPECT_NE(result.err.find("--out"), std::string::npos) << result.err;
  EXPECT_NE(result.err.find(out.string()), std::string::npos) << result.err;
}

// Files in `dir` other than `keep`: a failed run leaves no temporary file behind.
std::vector<std::string> other_files(const fs::path& dir, const std::string& keep) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.path().filename() != keep) names.push_back(entry.path().filename().string());
  return names;
}

// A fake gnuplot (a shell script in `dir`): writes half an image to the output its script names,
// then dies. With `only_for` it does so only for an output whose name contains that, and runs
// the real gnuplot otherwise.
fs::path dying_gnuplot(const fs::path& dir, const std::string& only_for = "") {
  const fs::path tool = dir / "dying-gnuplot";
  std::ofstream(tool) << "#!/bin/sh\n"
                      << "out=$(sed -n \"s/^set output '\\(.*\\)'$/\\1/p\" \"$1\" | head -n 1)\n"
                      << (only_for.empty() ? "" : "case \"$out\" in *" + only_for + "*) ;; *) exec gnuplot \"$@\" ;; esac\n")
                      << "printf '<svg partial' > \"$out\"\n"
                      << "exit 3\n";
  fs::permissions(tool, fs::perms::owner_all);
  return tool;
}

// An existing image survives a gnuplot that fails, and one that dies half-way through writing.
TEST(CliFigureTool, AFailedDrawingLeavesTheExistingFileAsItWas) {
  TemporaryDirectory dir;
  const fs::path tools = dir.path() / "tools";
  fs::create_directory(tools);
  const fs::path out = dir.path() / "keep.svg";
  for (const fs::path& gnuplot : {fs::path("/bin/false"), dying_gnuplot(tools)}) {
    std::ofstream(out) << "keep";
    const auto result = run_softfinger({"figure", "pressure", "--out", out.string()},
                                       {{"SOFTFINGER_GNUPLOT", gnuplot.string()}});
    EXPECT_EQ(result.exit_code, 1) << gnuplot << ": " << result.err;
    EXPECT_EQ(result.error_lines().size(), 1u) << result.err;
    EXPECT_EQ(read_whole_file(out), "keep") << gnuplot;
    EXPECT_EQ(other_files(dir.path(), "keep.svg"), std::vector<std::string>{"tools"}) << gnuplot;
  }
}

// A directory (even an empty one) or a device named like the output is refused, not replaced.
TEST(CliFigureTool, ATargetThatIsNotARegularFileIsRefused) {
  TemporaryDirectory dir;
  const fs::path folder = dir.path() / "image.svg";
  fs::create_directory(folder);
  for (const fs::path& out : {folder, fs::path("/dev/null")}) {
    const auto result = run_softfinger({"figure", "pressure", "--out", out.string()});
    EXPECT_EQ(result.exit_code, 2) << result.err;
    ASSERT_EQ(result.error_lines().size(), 1u) << result.err;
    EXPECT_NE(result.err.find("--out"), std::string::npos) << result.err;
  }
  EXPECT_TRUE(fs::is_directory(folder));
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
}

// compare --figures: the figure files are checked before the first simulation, and the two
// figures are replaced together or not at all, after the table has been printed (--table-only:
// how many measured points the figures show does not matter here).
TEST(CliFigureTool, CompareFiguresAreCheckedFirstAndReplacedTogether) {
  TemporaryDirectory dir;
  fs::create_directory(dir.path() / "slip_angle.svg");
  const auto refused = run_softfinger({"compare", "--figures", dir.path().string()});
  EXPECT_EQ(refused.exit_code, 2) << refused.err;
  ASSERT_EQ(refused.error_lines().size(), 1u) << refused.err;
  EXPECT_EQ(refused.err.find("compare: 1/"), std::string::npos) << "refused only after simulating";
  fs::remove(dir.path() / "slip_angle.svg");

  const fs::path tools = dir.path() / "tools";
  fs::create_directory(tools);
  std::ofstream(dir.path() / "torque_capacity.svg") << "keep";
  std::ofstream(dir.path() / "slip_angle.svg") << "keep";
  const auto failed = run_softfinger({"compare", "--table-only", "--figures", dir.path().string()},
                                     {{"SOFTFINGER_GNUPLOT", dying_gnuplot(tools, "slip_angle").string()}});
  EXPECT_EQ(failed.exit_code, 1) << failed.err;
  EXPECT_NE(failed.out.find("release: grip force at slip"), std::string::npos) << "the table is printed";
  EXPECT_EQ(read_whole_file(dir.path() / "torque_capacity.svg"), "keep");
  EXPECT_EQ(read_whole_file(dir.path() / "slip_angle.svg"), "keep");
}

}  // namespace
