#include "softfinger/sim/paper_tables.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "softfinger/models/limit_surface.hpp"
#include "softfinger/models/pressure_profile.hpp"
#include "softfinger/sim/cli_format.hpp"

namespace softfinger::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Values printed in the paper (transcribed; the comparison column only).
struct PrintedTable1 {
  double k, ck;
};
constexpr std::array<PrintedTable1, 5> kPaperTable1{
    {{1, 3.1416}, {2, 2.0}, {3, 1.7782}, {4, 1.6944}, {kInf, 1.5708}}};

struct PrintedTable23 {
  double k;
  double lambda_hemicylinder, lambda_hemisphere;  // Table II
  double area_hemicylinder, area_hemisphere;      // Table III
  double improvement_pct;                         // Table III
};
constexpr std::array<PrintedTable23, 3> kPaperTables23{
    {{2, 0.711375, 0.589018, 0.558938, 0.4628, 17.2001},
     {4, 0.744213, 0.63535, 0.584739, 0.499204, 14.6279},
     {50, 0.76494, 0.6654, 0.601024, 0.522814, 13.0128}}};

// The paper's comparison is at beta = 1 (the rectangle's l = a), COR along the x axis.
constexpr double kPaperBeta = 1.0;

double quarter_ellipse_area(double lambda) { return std::numbers::pi * lambda / 4.0; }

}  // namespace

double improvement_percent(double cylinder, double sphere, double reference) {
  return 100.0 * (cylinder - sphere) / reference;
}

std::vector<Table1Row> compute_table1() {
  std::vector<Table1Row> rows;
  for (const auto& printed : kPaperTable1) {
    rows.push_back({printed.k, models::rectangle_pressure_coefficient(printed.k), printed.ck});
  }
  return rows;
}

std::vector<Table2Row> compute_table2() {
  std::vector<Table2Row> rows;
  for (const auto& printed : kPaperTables23) {
    rows.push_back({printed.k, models::rectangle_pitch(printed.k, kPaperBeta),
                    models::disc_pitch(printed.k), printed.lambda_hemicylinder,
                    printed.lambda_hemisphere});
  }
  return rows;
}

std::vector<Table3Row> compute_table3() {
  std::vector<Table3Row> rows;
  for (const auto& printed : kPaperTables23) {
    const auto cylinder =
        models::LimitSurface::rectangle(printed.k, kPaperBeta).summary(models::CorAxis::x);
    const auto sphere = models::LimitSurface::disc(printed.k).summary(models::CorAxis::x);
    Table3Row row{};
    row.k = printed.k;
    // Our own pi lambda / 4 rather than the summary's copy, so the relation is explicit here
    // and the test can check the library's area_ellipse against it.
    row.area_ellipse_hemicylinder = quarter_ellipse_area(cylinder.lambda);
    row.area_ellipse_hemisphere = quarter_ellipse_area(sphere.lambda);
    row.area_ni_hemicylinder = cylinder.area_ni;
    row.area_ni_hemisphere = sphere.area_ni;
    row.improvement_paper_pct = improvement_percent(
        row.area_ellipse_hemicylinder, row.area_ellipse_hemisphere, row.area_ellipse_hemicylinder);
    row.improvement_pct = improvement_percent(
        row.area_ellipse_hemicylinder, row.area_ellipse_hemisphere, row.area_ellipse_hemisphere);
    row.improvement_ni_pct = improvement_percent(row.area_ni_hemicylinder, row.area_ni_hemisphere,
                                                 row.area_ni_hemisphere);
    row.paper_area_hemicylinder = printed.area_hemicylinder;
    row.paper_area_hemisphere = printed.area_hemisphere;
    row.paper_improvement_pct = printed.improvement_pct;
    rows.push_back(row);
  }
  return rows;
}

PaperTables compute_paper_tables() {
  return {compute_table1(), compute_table2(), compute_table3()};
}

nlohmann::json to_json(const PaperTables& tables) {
  nlohmann::json out;
  out["table1"] = nlohmann::json::array();
  for (const auto& r : tables.table1) {
    out["table1"].push_back(
        {{"k", json_number(r.k)}, {"Ck", json_number(r.ck)}, {"paper", json_number(r.paper)}});
  }
  out["table2"] = nlohmann::json::array();
  for (const auto& r : tables.table2) {
    out["table2"].push_back({{"k", json_number(r.k)},
                             {"hemicylinder", json_number(r.hemicylinder)},
                             {"hemisphere", json_number(r.hemisphere)},
                             {"paper_hemicylinder", json_number(r.paper_hemicylinder)},
                             {"paper_hemisphere", json_number(r.paper_hemisphere)}});
  }
  out["table3"] = nlohmann::json::array();
  for (const auto& r : tables.table3) {
    nlohmann::json row{{"k", json_number(r.k)}};
    row["area_ellipse_hemicylinder"] = json_number(r.area_ellipse_hemicylinder);
    row["area_ellipse_hemisphere"] = json_number(r.area_ellipse_hemisphere);
    row["area_ni_hemicylinder"] = json_number(r.area_ni_hemicylinder);
    row["area_ni_hemisphere"] = json_number(r.area_ni_hemisphere);
    row["improvement_paper_pct"] = json_number(r.improvement_paper_pct);
    row["improvement_pct"] = json_number(r.improvement_pct);
    row["improvement_ni_pct"] = json_number(r.improvement_ni_pct);
    row["paper_area_hemicylinder"] = json_number(r.paper_area_hemicylinder);
    row["paper_area_hemisphere"] = json_number(r.paper_area_hemisphere);
    row["paper_improvement_pct"] = json_number(r.paper_improvement_pct);
    out["table3"].push_back(row);
  }
  return out;
}

namespace {

std::string k_cell(double k) { return std::isinf(k) ? "inf" : fixed_number(k, 0); }
// Differences are printed in scientific notation: they span 1e-17 (exact) to 1e-3.
std::string diff_cell(double ours, double paper) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%+.2e", ours - paper);
  return buffer;
}

}  // namespace

std::string to_text(const PaperTables& tables) {
  std::vector<std::vector<std::string>> rows1;
  for (const auto& r : tables.table1) {
    rows1.push_back(
        {k_cell(r.k), fixed_number(r.ck, 6), fixed_number(r.paper, 4), diff_cell(r.ck, r.paper)});
  }
  std::vector<std::vector<std::string>> rows2;
  for (const auto& r : tables.table2) {
    rows2.push_back(
        {k_cell(r.k), fixed_number(r.hemicylinder, 6), fixed_number(r.paper_hemicylinder, 6),
         diff_cell(r.hemicylinder, r.paper_hemicylinder), fixed_number(r.hemisphere, 6),
         fixed_number(r.paper_hemisphere, 6), diff_cell(r.hemisphere, r.paper_hemisphere)});
  }
  std::vector<std::vector<std::string>> rows3a;
  std::vector<std::vector<std::string>> rows3b;
  for (const auto& r : tables.table3) {
    rows3a.push_back({k_cell(r.k), fixed_number(r.area_ellipse_hemicylinder, 6),
                      fixed_number(r.paper_area_hemicylinder, 6),
                      diff_cell(r.area_ellipse_hemicylinder, r.paper_area_hemicylinder),
                      fixed_number(r.area_ni_hemicylinder, 6),
                      fixed_number(r.area_ellipse_hemisphere, 6),
                      fixed_number(r.paper_area_hemisphere, 6),
                      diff_cell(r.area_ellipse_hemisphere, r.paper_area_hemisphere),
                      fixed_number(r.area_ni_hemisphere, 6)});
    rows3b.push_back({k_cell(r.k), fixed_number(r.improvement_paper_pct, 4),
                      fixed_number(r.paper_improvement_pct, 4),
                      diff_cell(r.improvement_paper_pct, r.paper_improvement_pct),
                      fixed_number(r.improvement_pct, 4), fixed_number(r.improvement_ni_pct, 4)});
  }
  std::string text;
  text += format_text_table("Table I: pressure coefficient C_k of the rectangular patch (Eq. 5)",
                            {"k", "C_k", "paper", "diff"}, rows1);
  text += "\n";
  text += format_text_table("Table II: characteristic pitch lambda = m_z,max / (a mu N), beta = 1",
                            {"k", "hemicylinder", "paper", "diff", "hemisphere", "paper", "diff"},
                            rows2);
  text += "\n";
  text += format_text_table(
      "Table III, areas in (f_t/(mu N), m_z/(a mu N)), beta = 1\n"
      "  ellipse = pi lambda / 4 (what the paper prints), NI = under the integrated curve",
      {"k", "cyl ellipse", "paper", "diff", "cyl NI", "sph ellipse", "paper", "diff", "sph NI"},
      rows3a);
  text += "\n";
  text += format_text_table(
      "Table III, improvement of the hemicylinder in %, from the ellipse areas (NI: integrated)\n"
      "  paper's def = (A_cyl - A_sph) / A_cyl; vs sphere = (A_cyl - A_sph) / A_sph",
      {"k", "paper's def", "paper", "diff", "vs sphere", "vs sphere NI"}, rows3b);
  return text;
}

}  // namespace softfinger::sim
