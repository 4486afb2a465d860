#include "softfinger/sim/figures.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <numbers>
#include <sstream>
#include <system_error>

#include "softfinger/models/limit_surface.hpp"
#include "softfinger/models/pressure_profile.hpp"
#include "softfinger/sim/cli_format.hpp"

extern char** environ;

namespace softfinger::sim {
namespace {

namespace fs = std::filesystem;
using models::CorAxis;
using models::LimitSurface;

// Okabe-Ito colours (distinguishable with colour-blindness and in greyscale print order).
constexpr std::array<const char*, 7> kPalette{"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                              "#E69F00", "#56B4E9", "#000000"};

// Points per integrated curve: enough markers to show where N.I. sits without hiding the
// dashed ellipse under them (the library spaces them evenly in angle on the ellipse).
constexpr int kCurvePoints = 31;
// Samples of the ellipse and of the pressure profiles: smooth at figure resolution.
constexpr int kEllipseSamples = 181;
constexpr int kProfileSamples = 801;

const char* const kForceLabel = "tangential force  f_t / ({/Symbol m}N)";
const char* const kMomentLabel = "moment  m_z / (a{/Symbol m}N)";

std::string k_label(double k) {
  return std::isinf(k) ? std::string("k = {/Symbol \\245}") : "k = " + fixed_number(k, 0);
}

std::string short_number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", value);
  return buffer;
}

PlotSeries integrated_series(const LimitSurface& surface, CorAxis axis, std::string title,
                             int colour) {
  PlotSeries series{std::move(title), SeriesStyle::integrated, colour, {}};
  for (const models::CurvePoint& p : surface.curve(axis, kCurvePoints)) {
    series.points.push_back({p.ft, p.mz});
  }
  return series;
}

// The quarter ellipse of Eq. 19 sampled evenly in angle (f_t = sin t), through the library's
// ellipse_moment so the figure shows exactly what the library computes.
PlotSeries ellipse_series(double lambda, std::string title, int colour) {
  PlotSeries series{std::move(title), SeriesStyle::ellipse, colour, {}};
  for (int i = 0; i < kEllipseSamples; ++i) {
    const double t = 0.5 * std::numbers::pi * i / (kEllipseSamples - 1);
    const double ft = std::min(1.0, std::sin(t));
    series.points.push_back({ft, models::ellipse_moment(lambda, ft)});
  }
  return series;
}

std::string lambda_note(double lambda) { return "{/Symbol l} = " + fixed_number(lambda, 4); }

PlotPanel limit_surface_panel(std::string title) {
  PlotPanel panel;
  panel.title = std::move(title);
  panel.x_label = kForceLabel;
  panel.y_label = kMomentLabel;
  panel.x_range = {0.0, 1.05};
  return panel;
}

// Leaves head room above the tallest curve for the key, so legend and curves never overlap.
void make_room_for_key(PlotPanel& panel, double tallest) { panel.y_range = {0.0, 1.5 * tallest}; }

FigureSpec pressure_figure() {
  FigureSpec figure{
      "pressure", "Normalised pressure across a hemicylinder contact (Fig. 3)", 900, 600, {}};
  PlotPanel panel;
  panel.title = "p(y) = C_k N/({/Symbol p}aL) (1 - |y/a|^k)^{1/k},  p_{uniform} = N/(2aL)";
  panel.x_label = "position across the contact  y / a";
  panel.y_label = "pressure  p / p_{uniform}";
  panel.x_range = {-1.05, 1.05};
  // With a = 1 and L = 1 the uniform pressure of N = 1 is 1 / 2: p / p_uniform = 2 p.
  constexpr double kForce = 1.0, kHalfWidth = 1.0, kHalfLength = 0.5;
  const double uniform = kForce / (2.0 * kHalfWidth * 2.0 * kHalfLength);
  double tallest = 0.0;
  const std::array<double, 5> ks{1, 2, 3, 4, 50};
  for (std::size_t i = 0; i < ks.size(); ++i) {
    const models::RectangularPressure profile(ks[i]);
    PlotSeries series{k_label(ks[i]) + "  (C_k = " + fixed_number(profile.coefficient, 4) + ")",
                      SeriesStyle::profile,
                      static_cast<int>(i),
                      {}};
    for (int j = 0; j < kProfileSamples; ++j) {
      const double y = -1.0 + 2.0 * j / (kProfileSamples - 1);
      const double p = profile.at(kForce, kHalfWidth, kHalfLength, 0.0, y) / uniform;
      series.points.push_back({y, p});
      tallest = std::max(tallest, p);
    }
    panel.series.push_back(std::move(series));
  }
  panel.series.push_back(
      {"uniform (k = {/Symbol \\245})", SeriesStyle::reference, 6, {{-1.0, 1.0}, {1.0, 1.0}}});
  panel.y_range = {0.0, 1.3 * tallest};
  figure.panels.push_back(std::move(panel));
  return figure;
}

FigureSpec limit_surface_figure() {
  FigureSpec figure{"limit-surface",
                    "Limit surface of a hemicylinder: integration against ellipse (Fig. 4)",
                    900,
                    650,
                    {}};
  PlotPanel panel = limit_surface_panel("hemicylinder, {/Symbol b} = l/a = 1, COR along x");
  double tallest = 0.0;
  const std::array<double, 3> ks{2, 4, 50};
  for (std::size_t i = 0; i < ks.size(); ++i) {
    const LimitSurface surface = LimitSurface::rectangle(ks[i], 1.0);
    const double lambda = surface.pitch();
    const int colour = static_cast<int>(i);
    panel.series.push_back(
        integrated_series(surface, CorAxis::x, k_label(ks[i]) + ", N.I.", colour));
    panel.series.push_back(
        ellipse_series(lambda, k_label(ks[i]) + ", E.A. (" + lambda_note(lambda) + ")", colour));
    tallest = std::max(tallest, lambda);
  }
  make_room_for_key(panel, tallest);
  figure.panels.push_back(std::move(panel));
  return figure;
}

FigureSpec shapes_figure() {
  FigureSpec figure{"shapes", "Hemicylinder against hemisphere, same a (Figs. 5-7)", 1500, 560, {}};
  const std::array<double, 3> ks{2, 4, 50};
  for (double k : ks) {
    PlotPanel panel = limit_surface_panel(k_label(k) + "   (hemicylinder {/Symbol b} = 1)");
    const LimitSurface cylinder = LimitSurface::rectangle(k, 1.0);
    const LimitSurface sphere = LimitSurface::disc(k);
    panel.series.push_back(integrated_series(cylinder, CorAxis::x, "hemicylinder N.I.", 0));
    panel.series.push_back(ellipse_series(
        cylinder.pitch(), "hemicylinder E.A. (" + lambda_note(cylinder.pitch()) + ")", 0));
    panel.series.push_back(integrated_series(sphere, CorAxis::x, "hemisphere N.I.", 1));
    panel.series.push_back(
        ellipse_series(sphere.pitch(), "hemisphere E.A. (" + lambda_note(sphere.pitch()) + ")", 1));
    make_room_for_key(panel, std::max(cylinder.pitch(), sphere.pitch()));
    figure.panels.push_back(std::move(panel));
  }
  return figure;
}

FigureSpec aspect_figure() {
  FigureSpec figure{
      "aspect", "Hemicylinder limit surface against aspect ratio (Fig. 8)", 900, 650, {}};
  PlotPanel panel = limit_surface_panel("k = 4, COR along x (the cylinder axis)");
  double tallest = 0.0;
  const std::array<double, 4> betas{0.5, 1, 2, 4};
  for (std::size_t i = 0; i < betas.size(); ++i) {
    const LimitSurface surface = LimitSurface::rectangle(4.0, betas[i]);
    const double lambda = surface.pitch();
    const std::string name = "{/Symbol b} = " + short_number(betas[i]);
    const int colour = static_cast<int>(i);
    panel.series.push_back(integrated_series(surface, CorAxis::x, name + ", N.I.", colour));
    panel.series.push_back(
        ellipse_series(lambda, name + ", E.A. (" + lambda_note(lambda) + ")", colour));
    tallest = std::max(tallest, lambda);
  }
  make_room_for_key(panel, tallest);
  figure.panels.push_back(std::move(panel));
  return figure;
}

FigureSpec anisotropy_figure() {
  FigureSpec figure{"anisotropy",
                    "Rectangular patch: COR along the cylinder axis against across it",
                    900,
                    650,
                    {}};
  constexpr double kBeta = 2.0, kK = 2.0;
  PlotPanel panel = limit_surface_panel("hemicylinder, k = 2, {/Symbol b} = l/a = 2");
  const LimitSurface surface = LimitSurface::rectangle(kK, kBeta);
  const double lambda = surface.pitch();
  panel.series.push_back(
      integrated_series(surface, CorAxis::x, "COR along x (cylinder axis), N.I.", 0));
  panel.series.push_back(
      integrated_series(surface, CorAxis::y, "COR along y (across the axis), N.I.", 1));
  panel.series.push_back(ellipse_series(lambda, "E.A. (" + lambda_note(lambda) + ")", 6));
  make_room_for_key(panel, lambda);
  figure.panels.push_back(std::move(panel));
  return figure;
}

// A section of the integrated surface through the moment axis, the tangential force at angle
// alpha from the cylinder axis, by integration alone (LimitSurface::boundary_along): the points
// along directions evenly spaced in the ellipse's normalised plane, from pure spin to pure
// translation.
PlotSeries section_series(const LimitSurface& surface, double alpha, std::string title, int colour) {
  PlotSeries series{std::move(title), SeriesStyle::integrated, colour, {}};
  const double lambda = surface.pitch();
  constexpr int kSectionPoints = 41;
  for (int i = 0; i < kSectionPoints; ++i) {
    const double t = 0.5 * std::numbers::pi * i / (kSectionPoints - 1);
    const models::Wrench w =
        surface.boundary_along({std::sin(t) * std::cos(alpha), std::sin(t) * std::sin(alpha), std::cos(t) * lambda});
    series.points.push_back({std::hypot(w.fx, w.fy), w.mz});
  }
  return series;
}

// The integrated limit surface of the hemicylinder against the paper's ellipse (docs/model.md
// section 10): three sections through the moment axis at beta = 1 and at 7.2 (the default
// fingertip at 4 N).
FigureSpec integrated_surface_figure() {
  FigureSpec figure{"integrated-surface",
                    "Integrated limit surface of the rectangular patch against the ellipse (k = 2)", 1200, 560, {}};
  for (const double beta : {1.0, 7.2}) {
    PlotPanel panel = limit_surface_panel("hemicylinder, k = 2, {/Symbol b} = l/a = " + short_number(beta));
    const LimitSurface surface = LimitSurface::rectangle(2.0, beta);
    const double lambda = surface.pitch();
    panel.series.push_back(section_series(surface, 0.5 * std::numbers::pi, "force across the axis, N.I.", 0));
    panel.series.push_back(section_series(surface, 0.25 * std::numbers::pi, "force at 45 deg, N.I.", 2));
    panel.series.push_back(section_series(surface, 0.0, "force along the axis, N.I.", 1));
    panel.series.push_back(ellipse_series(lambda, "E.A. (" + lambda_note(lambda) + ")", 6));
    make_room_for_key(panel, lambda);
    figure.panels.push_back(std::move(panel));
  }
  return figure;
}

using FigureBuilder = FigureSpec (*)();
const std::map<std::string, FigureBuilder, std::less<>>& figure_builders() {
  static const std::map<std::string, FigureBuilder, std::less<>> builders{
      {"anisotropy", anisotropy_figure},
      {"aspect", aspect_figure},
      {"integrated-surface", integrated_surface_figure},
      {"limit-surface", limit_surface_figure},
      {"pressure", pressure_figure},
      {"shapes", shapes_figure}};
  return builders;
}

// A gnuplot single-quoted string: only ' needs escaping (doubled).
std::string single_quoted(std::string_view text) {
  std::string out = "'";
  for (char c : text) {
    out += c;
    if (c == '\'') out += '\'';
  }
  return out + "'";
}

// Double-quoted for enhanced text (titles and labels keep {/Symbol ...} and sub/superscripts).
std::string enhanced(std::string_view text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string range_end(double value) { return std::isnan(value) ? "*" : exact_number(value); }

std::string series_style(const PlotSeries& series) {
  const std::string colour =
      std::string("lc rgb '") + kPalette[series.colour % kPalette.size()] + "'";
  switch (series.style) {
    case SeriesStyle::integrated:
      return "with linespoints lw 2 pt 7 ps 0.7 " + colour;
    case SeriesStyle::ellipse:
      return "with lines lw 2 dt (18,10) " + colour;
    case SeriesStyle::reference:
      return "with lines lw 1.5 dt (6,4) lc rgb '#555555'";
    case SeriesStyle::dots:
      return "with points pt 7 ps 0.9 " + colour;
    case SeriesStyle::crosses:
      return "with points pt 2 ps 1.1 lw 1.5 " + colour;
    case SeriesStyle::profile:
      break;
  }
  return "with lines lw 2 " + colour;
}

fs::path series_file(const fs::path& data_dir, std::size_t panel, std::size_t series) {
  return data_dir / ("p" + std::to_string(panel) + "_s" + std::to_string(series) + ".dat");
}

fs::path make_temporary_directory() {
  std::string pattern = (fs::temp_directory_path() / "softfinger-figure-XXXXXX").string();
  if (mkdtemp(pattern.data()) == nullptr) {
    throw ExternalToolError("figure: cannot create a temporary directory: " +
                            std::string(std::strerror(errno)));
  }
  return pattern;
}

// Removes the temporary directory however render_figure leaves.
struct DirectoryRemover {
  fs::path path;
  ~DirectoryRemover() {
    std::error_code ignored;
    fs::remove_all(path, ignored);
  }
};

// gnuplot echoes the failing line, then a caret line, then its message (one or two lines):
// the message is what follows the last caret line, joined into one line.
std::string gnuplot_message(const fs::path& log) {
  std::ifstream in(log);
  std::string message;
  for (std::string line; std::getline(in, line);) {
    const bool blank = line.find_first_not_of(" \t\r") == std::string::npos;
    const bool caret = !blank && line.find_first_not_of(" \t\r^") == std::string::npos;
    if (caret) {
      message.clear();
    } else if (!blank) {
      message += (message.empty() ? "" : "; ") + line;
    }
  }
  return message;
}

// ": <what gnuplot said>" or nothing when gnuplot said nothing.
std::string log_excerpt(const fs::path& log) {
  const std::string line = gnuplot_message(log);
  return line.empty() ? std::string() : ": " + line;
}

// Runs gnuplot on the script with stdout and stderr sent to `log`; returns its exit status.
int run_gnuplot(const fs::path& gnuplot, const fs::path& script, const fs::path& log) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  std::string program = gnuplot.string();
  std::string script_arg = script.string();
  char* argv[] = {program.data(), script_arg.data(), nullptr};
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, program.c_str(), &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) {
    throw ExternalToolError("gnuplot: cannot run " + program + ": " + std::strerror(spawned));
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw ExternalToolError("gnuplot: waitpid failed");
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

bool is_executable_file(const fs::path& path) {
  std::error_code error;
  return fs::is_regular_file(path, error) && access(path.c_str(), X_OK) == 0;
}

}  // namespace

std::vector<std::string> figure_names() {
  std::vector<std::string> names;
  for (const auto& [name, builder] : figure_builders()) names.push_back(name);
  return names;
}

FigureSpec build_figure(std::string_view name) {
  const auto& builders = figure_builders();
  const auto found = builders.find(name);
  if (found == builders.end()) {
    std::string known;
    for (const std::string& n : figure_names()) known += (known.empty() ? "" : ", ") + n;
    throw std::invalid_argument("NAME: unknown figure '" + std::string(name) + "' (expected " +
                                known + ")");
  }
  return found->second();
}

ImageFormat image_format_for(const fs::path& out) {
  const fs::path extension = out.extension();
  if (extension == ".svg") return ImageFormat::svg;
  if (extension == ".png") return ImageFormat::png;
  throw std::invalid_argument("--out: the file must end in .svg or .png (got '" + out.string() +
                              "')");
}

std::string gnuplot_script(const FigureSpec& figure, ImageFormat format, const fs::path& out,
                           const fs::path& data_dir) {
  std::ostringstream gp;
  gp << "# softfinger figure '" << figure.name << "' (generated; data files beside it)\n";
  gp << "set encoding utf8\n";
  if (format == ImageFormat::png) {
    gp << "set terminal pngcairo enhanced size " << figure.width << "," << figure.height
       << " font 'DejaVu Sans,12' background rgb 'white'\n";
  } else {
    gp << "set terminal svg enhanced size " << figure.width << "," << figure.height
       << " font 'DejaVu Sans,12' background rgb 'white'\n";
  }
  gp << "set output " << single_quoted(out.string()) << "\n";
  gp << "set grid back lt 1 lc rgb '#e4e4e4' lw 1\n";
  gp << "set border lw 1.2\n";
  gp << "set key opaque box lc rgb '#a0a0a0' spacing 1.2 samplen 3\n";
  gp << "set tics nomirror out\n";
  const std::size_t rows = static_cast<std::size_t>(std::max(figure.rows, 1));
  const std::size_t columns = (figure.panels.size() + rows - 1) / rows;
  gp << "set multiplot layout " << rows << "," << columns << " rowsfirst title " << enhanced(figure.title)
     << " font ',15'\n";
  for (std::size_t i = 0; i < figure.panels.size(); ++i) {
    const PlotPanel& panel = figure.panels[i];
    if (panel.series.empty()) {  // gnuplot cannot plot nothing: the place is left blank
      gp << "set multiplot next\n";
      continue;
    }
    gp << "set title " << enhanced(panel.title) << "\n";
    gp << "set xlabel " << enhanced(panel.x_label) << "\n";
    gp << "set ylabel " << enhanced(panel.y_label) << "\n";
    gp << "set xrange [" << range_end(panel.x_range[0]) << ":" << range_end(panel.x_range[1])
       << "]\n";
    gp << "set yrange [" << range_end(panel.y_range[0]) << ":" << range_end(panel.y_range[1])
       << "]\n";
    gp << "set key " << panel.key_position << "\n";
    gp << "plot ";
    for (std::size_t j = 0; j < panel.series.size(); ++j) {
      const PlotSeries& series = panel.series[j];
      gp << (j == 0 ? "" : ", \\\n     ") << single_quoted(series_file(data_dir, i, j).string())
         << " using 1:2 " << series_style(series) << " title " << enhanced(series.title);
    }
    gp << "\n";
  }
  gp << "unset multiplot\nset output\n";
  return gp.str();
}

void write_figure_data(const FigureSpec& figure, const fs::path& data_dir) {
  for (std::size_t i = 0; i < figure.panels.size(); ++i) {
    for (std::size_t j = 0; j < figure.panels[i].series.size(); ++j) {
      const fs::path file = series_file(data_dir, i, j);
      std::ofstream out(file);
      out << "# " << figure.panels[i].series[j].title << "\n";
      for (const auto& [x, y] : figure.panels[i].series[j].points) {
        out << exact_number(x) << ' ' << exact_number(y) << '\n';
      }
      if (!out) throw ExternalToolError("figure: cannot write " + file.string());
    }
  }
}

fs::path find_gnuplot() {
  if (const char* chosen = std::getenv("SOFTFINGER_GNUPLOT"); chosen != nullptr && *chosen) {
    if (is_executable_file(chosen)) return chosen;
    throw ExternalToolError(std::string("gnuplot: SOFTFINGER_GNUPLOT=") + chosen +
                            " is not an executable file");
  }
  const char* path = std::getenv("PATH");
  std::stringstream directories(path != nullptr ? path : "");
  std::string directory;
  while (std::getline(directories, directory, ':')) {
    if (directory.empty()) continue;
    const fs::path candidate = fs::path(directory) / "gnuplot";
    if (is_executable_file(candidate)) return candidate;
  }
  throw ExternalToolError("gnuplot: not found in PATH (install the Debian package gnuplot-nox)");
}

namespace {

// Draws `figure` with gnuplot into `image` (a temporary file) in `format`; `out` is the target,
// for messages.
void draw_figure(const FigureSpec& figure, ImageFormat format, const fs::path& image, const fs::path& out) {
  const fs::path gnuplot = find_gnuplot();
  const DirectoryRemover temporary{make_temporary_directory()};
  write_figure_data(figure, temporary.path);
  const fs::path script = temporary.path / "figure.gp";
  {
    std::ofstream file(script);
    file << gnuplot_script(figure, format, fs::absolute(image), temporary.path);
    if (!file) throw ExternalToolError("figure: cannot write gnuplot's script in " + temporary.path.string());
  }
  const fs::path log = temporary.path / "gnuplot.log";
  const int status = run_gnuplot(gnuplot, script, log);
  if (status != 0) {
    throw ExternalToolError("gnuplot failed (exit " + std::to_string(status) + ") drawing " + out.string() +
                            log_excerpt(log));
  }
  std::error_code error;
  if (!fs::is_regular_file(image, error) || fs::file_size(image, error) == 0) {
    throw ExternalToolError("gnuplot wrote no image for " + out.string() + log_excerpt(log));
  }
}

}  // namespace

void render_figure(const FigureSpec& figure, const fs::path& out, std::string_view option) {
  render_figures({{&figure, out}}, option);
}

void render_figures(const std::vector<std::pair<const FigureSpec*, fs::path>>& figures, std::string_view option) {
  // Every target checked before anything is drawn; every image drawn before any is put in place.
  std::vector<ImageFormat> formats;
  for (const auto& [figure, out] : figures) formats.push_back(image_format_for(out));
  std::vector<std::unique_ptr<ReplacingFile>> files;
  for (const auto& [figure, out] : figures) files.push_back(std::make_unique<ReplacingFile>(out, option));
  for (std::size_t i = 0; i < figures.size(); ++i)
    draw_figure(*figures[i].first, formats[i], files[i]->temporary(), figures[i].second);
  for (auto& file : files) file->commit();
}

}  // namespace softfinger::sim
