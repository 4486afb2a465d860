#pragma once
// The paper's figures recomputed from the models and drawn by gnuplot (Debian gnuplot-nox,
// terminals svg and pngcairo). A figure is first built as data (FigureSpec: panels of titled
// series of (x, y) points), which the tests inspect; render_figure then writes one data file
// per series and a gnuplot script to a temporary directory and runs gnuplot on it.
//
//   pressure       Fig. 3: p / p_uniform against y/a, p_uniform = N / (2 a L), k = 1, 2, 3, 4, 50
//   limit-surface  Fig. 4: integrated curves (N.I.) against ellipses (E.A.), k = 2, 4, 50,
//                  hemicylinder beta = 1, COR along x
//   shapes         Figs. 5-7: hemicylinder (beta = 1) against hemisphere, N.I. and E.A.,
//                  one panel each for k = 2, 4, 50
//   aspect         Fig. 8: hemicylinder at beta = 0.5, 1, 2, 4, k = 4
//   anisotropy     hemicylinder beta = 2, k = 2: COR along x (the cylinder axis) against y
// Limit-surface axes: f_t / (mu N) and m_z / (a mu N) (docs/model.md sections 4 and 5).
#include <array>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace softfinger::sim {

enum class SeriesStyle {
  integrated,  // numerical integration: solid line with point markers
  ellipse,     // elliptical approximation: dashed line
  profile,     // a plain solid line
  reference,   // a thin grey dashed reference line
  dots,        // filled circles, no line (measured points: a trial that held)
  crosses,     // crosses, no line (a trial that slipped)
};

struct PlotSeries {
  std::string title;  // legend entry (gnuplot enhanced text)
  SeriesStyle style = SeriesStyle::profile;
  int colour = 0;  // index into the figure palette; the same index = the same case (k, beta)
  std::vector<std::array<double, 2>> points;
};

struct PlotPanel {
  static constexpr double kAuto = std::numeric_limits<double>::quiet_NaN();
  std::string title, x_label, y_label;          // gnuplot enhanced text (f_t: t as a subscript)
  std::array<double, 2> x_range{kAuto, kAuto};  // NaN: let gnuplot choose that end
  std::array<double, 2> y_range{kAuto, kAuto};
  std::string key_position = "top right";
  std::vector<PlotSeries> series;
};

struct FigureSpec {
  std::string name;
  std::string title;  // over all panels
  int width = 900;    // pixels (PNG) / points (SVG)
  int height = 650;
  std::vector<PlotPanel> panels;  // laid out side by side
  // In this many rows instead, filled row by row; a panel without series is left blank.
  int rows = 1;
};

enum class ImageFormat { svg, png };

// "anisotropy", "aspect", "limit-surface", "pressure", "shapes".
std::vector<std::string> figure_names();
// Computes the figure's data; throws std::invalid_argument "NAME: unknown figure ..." for an
// unknown name.
FigureSpec build_figure(std::string_view name);

// From the extension of `out` (.svg or .png, case-sensitive); throws std::invalid_argument
// "--out: ..." otherwise.
ImageFormat image_format_for(const std::filesystem::path& out);

// gnuplot could not be found or failed: an environment problem, not bad input.
class ExternalToolError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The gnuplot script drawing `figure` to `out`, reading series j of panel i from
// data_dir / "p<i>_s<j>.dat" (written by write_figure_data).
std::string gnuplot_script(const FigureSpec& figure, ImageFormat format,
                           const std::filesystem::path& out, const std::filesystem::path& data_dir);
void write_figure_data(const FigureSpec& figure, const std::filesystem::path& data_dir);

// The gnuplot executable: $SOFTFINGER_GNUPLOT if set, else `gnuplot` searched in $PATH;
// throws ExternalToolError if there is none.
std::filesystem::path find_gnuplot();
// Writes data and script to a fresh temporary directory and has gnuplot draw the image into a
// temporary file beside `out`, which replaces `out` only once it is complete (cli_format.hpp,
// ReplacingFile): a failure leaves an existing `out` as it was. Throws std::invalid_argument
// naming `option` for a bad extension or a target that is not a regular file, ExternalToolError
// if gnuplot is missing, fails, or draws nothing.
void render_figure(const FigureSpec& figure, const std::filesystem::path& out, std::string_view option = "--out");
// Several figures, all or none: every image is drawn before any target is replaced.
void render_figures(const std::vector<std::pair<const FigureSpec*, std::filesystem::path>>& figures,
                    std::string_view option);

}  // namespace softfinger::sim
