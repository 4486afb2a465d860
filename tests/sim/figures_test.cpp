// The figure data (softfinger::sim::build_figure) against the models it shows, the gnuplot
// script built from it, and one real render when gnuplot is installed.
#include "softfinger/sim/figures.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "softfinger/models/limit_surface.hpp"
#include "softfinger/models/pressure_profile.hpp"

namespace {

using namespace softfinger::sim;
namespace models = softfinger::models;
namespace fs = std::filesystem;

const PlotSeries& series_titled(const PlotPanel& panel, const std::string& prefix) {
  for (const PlotSeries& s : panel.series) {
    if (s.title.rfind(prefix, 0) == 0) return s;
  }
  throw std::runtime_error("no series titled " + prefix);
}

TEST(Figures, TheSixNamesInOrder) {
  EXPECT_EQ(figure_names(), (std::vector<std::string>{"anisotropy", "aspect", "integrated-surface",
                                                      "limit-surface", "pressure", "shapes"}));
}

// The integrated surface's sections meet the ellipse at pure spin and pure translation, and at
// beta = 7.2 the ellipse holds over twice the twist across the axis at 90 % of the force
// (docs/model.md section 10: 2.179), less than along it.
TEST(Figures, IntegratedSurfaceSectionsAgainstTheEllipse) {
  const FigureSpec figure = build_figure("integrated-surface");
  ASSERT_EQ(figure.panels.size(), 2u);
  const PlotPanel& panel = figure.panels.at(1);  // beta = 7.2
  const PlotSeries& across = series_titled(panel, "force across");
  const PlotSeries& along = series_titled(panel, "force along");
  const double lambda = models::rectangle_pitch(2.0, 7.2);
  for (const PlotSeries* s : {&across, &along}) {
    EXPECT_NEAR(s->points.front()[0], 0.0, 1e-9);
    EXPECT_NEAR(s->points.front()[1], lambda, 1e-6 * lambda);
    EXPECT_NEAR(s->points.back()[0], 1.0, 1e-6);
    EXPECT_NEAR(s->points.back()[1], 0.0, 1e-6);
  }
  // The moment at f_t = 0.9 by linear interpolation between the section's points.
  const auto moment_at = [](const PlotSeries& s, double ft) {
    for (std::size_t i = 1; i < s.points.size(); ++i)
      if (s.points[i][0] >= ft) {
        const auto& a = s.points[i - 1];
        const auto& b = s.points[i];
        return a[1] + (b[1] - a[1]) * (ft - a[0]) / (b[0] - a[0]);
      }
    return 0.0;
  };
  const double ellipse = lambda * std::sqrt(1.0 - 0.81);
  EXPECT_NEAR(ellipse / moment_at(across, 0.9), 2.179, 0.003);  // measured 2.1798 from 41 points
  EXPECT_LT(ellipse / moment_at(along, 0.9), 0.95);
}

TEST(Figures, UnknownNameThrowsNamingTheArgument) {
  try {
    build_figure("fig9");
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("NAME"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("fig9"), std::string::npos) << e.what();
  }
}

TEST(Figures, OutputFormatFromTheExtension) {
  EXPECT_EQ(image_format_for("a/b.svg"), ImageFormat::svg);
  EXPECT_EQ(image_format_for("b.png"), ImageFormat::png);
  for (const char* bad : {"b.jpg", "b", "b.PNG", "png"}) {
    EXPECT_THROW(image_format_for(bad), std::invalid_argument) << bad;
  }
}

TEST(Figures, EverySeriesHasFinitePointsAndEveryPanelItsLabels) {
  for (const std::string& name : figure_names()) {
    const FigureSpec figure = build_figure(name);
    EXPECT_EQ(figure.name, name);
    EXPECT_FALSE(figure.title.empty());
    ASSERT_FALSE(figure.panels.empty()) << name;
    for (const PlotPanel& panel : figure.panels) {
      EXPECT_FALSE(panel.x_label.empty()) << name;
      EXPECT_FALSE(panel.y_label.empty()) << name;
      ASSERT_GE(panel.series.size(), 2u) << name;
      for (const PlotSeries& s : panel.series) {
        EXPECT_FALSE(s.title.empty()) << name;
        ASSERT_GE(s.points.size(), 2u) << name << ": " << s.title;
        for (const auto& [x, y] : s.points) {
          EXPECT_TRUE(std::isfinite(x) && std::isfinite(y)) << name << ": " << s.title;
        }
      }
    }
  }
}

TEST(Figures, PressureProfilesAverageToTheUniformPressure) {
  const FigureSpec figure = build_figure("pressure");
  const PlotPanel& panel = figure.panels.at(0);
  int profiles = 0;
  for (const PlotSeries& s : panel.series) {
    if (s.style != SeriesStyle::profile) continue;
    ++profiles;
    // p / p_uniform averages to 1 over y/a in [-1, 1] (the profile integrates to N). The
    // trapezoid rule on 801 samples misses the infinite slope at the edges by
    // O(h^(1 + 1/k)) ~ 4e-4 at k = 2 (h = 2.5e-3): 2e-3 allows that, not a wrong C_k (>= 5 %).
    double integral = 0.0;
    for (std::size_t i = 1; i < s.points.size(); ++i) {
      integral +=
          0.5 * (s.points[i][1] + s.points[i - 1][1]) * (s.points[i][0] - s.points[i - 1][0]);
    }
    EXPECT_NEAR(integral / 2.0, 1.0, 2e-3) << s.title;
    EXPECT_EQ(s.points.front()[0], -1.0);
    EXPECT_EQ(s.points.back()[0], 1.0);
  }
  EXPECT_EQ(profiles, 5);
  // The triangle (k = 1) peaks at 2 C_1 / pi = 2 times the uniform pressure, at y = 0.
  const PlotSeries& triangle = series_titled(panel, "k = 1");
  const auto peak = std::max_element(triangle.points.begin(), triangle.points.end(),
                                     [](const auto& a, const auto& b) { return a[1] < b[1]; });
  EXPECT_NEAR((*peak)[0], 0.0, 1e-12);
  EXPECT_NEAR((*peak)[1], 2.0, 1e-12);
}

TEST(Figures, LimitSurfaceCurvesRunFromPitchToUnitForce) {
  const FigureSpec figure = build_figure("limit-surface");
  const PlotPanel& panel = figure.panels.at(0);
  for (double k : {2.0, 4.0, 50.0}) {
    const std::string label = "k = " + std::to_string(static_cast<int>(k)) + ", ";
    const PlotSeries& integrated = series_titled(panel, label + "N.I.");
    const PlotSeries& ellipse = series_titled(panel, label + "E.A.");
    const double lambda = models::rectangle_pitch(k, 1.0);
    // Converged integration (1e-10 relative): the ends are checked at 1e-9.
    EXPECT_NEAR(integrated.points.front()[0], 0.0, 1e-9);
    EXPECT_NEAR(integrated.points.front()[1], lambda, 1e-9);
    EXPECT_NEAR(integrated.points.back()[0], 1.0, 1e-9);
    EXPECT_NEAR(integrated.points.back()[1], 0.0, 1e-9);
    EXPECT_NEAR(ellipse.points.front()[1], lambda, 1e-12);
    EXPECT_NEAR(ellipse.points.back()[0], 1.0, 1e-12);
    // The integrated curve lies inside its ellipse (docs/model.md section 5: the NI area is the
    // smaller one), point by point up to the integration tolerance.
    for (const auto& [ft, mz] : integrated.points) {
      EXPECT_LE(mz, models::ellipse_moment(lambda, std::min(ft, 1.0)) + 1e-9);
    }
  }
}

TEST(Figures, ShapesHasOnePanelPerKWithBothShapes) {
  const FigureSpec figure = build_figure("shapes");
  ASSERT_EQ(figure.panels.size(), 3u);
  for (const PlotPanel& panel : figure.panels) {
    const double cylinder = series_titled(panel, "hemicylinder N.I.").points.front()[1];
    const double sphere = series_titled(panel, "hemisphere N.I.").points.front()[1];
    EXPECT_GT(cylinder, sphere) << panel.title << ": Table II, the square patch twists more";
  }
}

TEST(Figures, AspectPitchGrowsWithBeta) {
  const FigureSpec figure = build_figure("aspect");
  const PlotPanel& panel = figure.panels.at(0);
  double previous = 0.0;
  for (const char* beta : {"0.5", "1", "2", "4"}) {
    const double lambda =
        series_titled(panel, std::string("{/Symbol b} = ") + beta + ", N.I.").points.front()[1];
    EXPECT_GT(lambda, previous) << "beta " << beta;
    EXPECT_NEAR(lambda, models::rectangle_pitch(4.0, std::stod(beta)), 1e-9);
    previous = lambda;
  }
}

TEST(Figures, AnisotropyCurvesShareTheirEndsButDifferBetween) {
  const FigureSpec figure = build_figure("anisotropy");
  const PlotPanel& panel = figure.panels.at(0);
  const PlotSeries& along_x = series_titled(panel, "COR along x");
  const PlotSeries& along_y = series_titled(panel, "COR along y");
  ASSERT_EQ(along_x.points.size(), along_y.points.size());
  // Same pure rotation and pure translation (1e-9: integration tolerance)...
  EXPECT_NEAR(along_x.points.front()[1], along_y.points.front()[1], 1e-9);
  EXPECT_NEAR(along_x.points.back()[0], along_y.points.back()[0], 1e-9);
  // ...but a 2:1 rectangle is not isotropic in between: a visible difference (> 0.5 % of
  // lambda) somewhere, far above the integration error.
  double largest = 0.0;
  for (std::size_t i = 0; i < along_x.points.size(); ++i) {
    largest = std::max(largest, std::hypot(along_x.points[i][0] - along_y.points[i][0],
                                           along_x.points[i][1] - along_y.points[i][1]));
  }
  EXPECT_GT(largest, 5e-3 * along_x.points.front()[1]);
}

TEST(Figures, ScriptDrawsEveryDataFileWithTheChosenTerminal) {
  const FigureSpec figure = build_figure("shapes");
  const std::string png = gnuplot_script(figure, ImageFormat::png, "/tmp/x/out.png", "/tmp/d");
  EXPECT_NE(png.find("set terminal pngcairo"), std::string::npos);
  EXPECT_NE(png.find("set output '/tmp/x/out.png'"), std::string::npos);
  EXPECT_NE(png.find("set multiplot layout 1,3"), std::string::npos);
  for (std::size_t i = 0; i < figure.panels.size(); ++i) {
    for (std::size_t j = 0; j < figure.panels[i].series.size(); ++j) {
      const std::string file = "'/tmp/d/p" + std::to_string(i) + "_s" + std::to_string(j) + ".dat'";
      EXPECT_NE(png.find(file), std::string::npos) << file;
    }
  }
  const std::string svg = gnuplot_script(figure, ImageFormat::svg, "o'k.svg", "/tmp/d");
  EXPECT_NE(svg.find("set terminal svg"), std::string::npos);
  EXPECT_NE(svg.find("set output 'o''k.svg'"), std::string::npos) << "quote doubled";
}

TEST(Figures, RenderWritesTheImageAndNothingElse) {
  try {
    find_gnuplot();
  } catch (const ExternalToolError&) {
    GTEST_SKIP() << "gnuplot not installed";
  }
  const fs::path dir =
      fs::temp_directory_path() / ("softfinger-figures-test-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  FigureSpec figure{"test", "a test", 400, 300, {}};
  PlotPanel panel;
  panel.x_label = "x";
  panel.y_label = "y";
  panel.series.push_back({"line", SeriesStyle::profile, 0, {{0, 0}, {1, 1}}});
  figure.panels.push_back(panel);
  render_figure(figure, dir / "t.svg");
  EXPECT_GT(fs::file_size(dir / "t.svg"), 0u);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}), 1)
      << "temporary data and script are not left beside the image";
  fs::remove_all(dir);
}

}  // namespace
