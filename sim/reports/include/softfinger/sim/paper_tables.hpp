#pragma once
// The paper's Tables I, II and III (Bakhy 2014) recomputed with the converged models, next to
// the values the paper prints (docs/model.md sections 2 and 5).
//
//   Table I   C_k of the rectangular patch for k = 1, 2, 3, 4, inf (Eq. 5).
//   Table II  the normalised characteristic pitch lambda = m_z,max / (a mu N), beta = 1,
//             for the hemicylinder (rectangle) and the hemisphere (disc), k = 2, 4, 50.
//   Table III the "friction limit surface zone" and the hemicylinder's "improvement".
//             docs/model.md section 5: the paper's areas are quarter-ellipse areas pi lambda / 4
//             and its improvement is (A_cyl - A_sph) / A_cyl. We report both areas (quarter
//             ellipse and area under the integrated curve) and both improvements:
//               improvement_paper_pct = 100 (A_cyl - A_sph) / A_cyl   (paper's definition)
//               improvement_pct       = 100 (A_cyl - A_sph) / A_sph   (relative to the sphere)
//             both from our quarter-ellipse areas, and improvement_ni_pct, the latter from the
//             areas under the integrated curves.
//
// The printed values are data transcribed from the paper, used only as the comparison column.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace softfinger::sim {

struct Table1Row {
  double k;      // shape factor (inf: uniform)
  double ck;     // C_k computed
  double paper;  // C_k printed
};

struct Table2Row {
  double k;
  double hemicylinder;  // lambda of the rectangle, beta = 1
  double hemisphere;    // lambda of the disc
  double paper_hemicylinder;
  double paper_hemisphere;
};

struct Table3Row {
  double k;
  double area_ellipse_hemicylinder;  // pi lambda / 4
  double area_ellipse_hemisphere;
  double area_ni_hemicylinder;  // area under the integrated curve (COR along x, beta = 1)
  double area_ni_hemisphere;
  double improvement_paper_pct;  // (A_cyl - A_sph) / A_cyl, ellipse areas
  double improvement_pct;        // (A_cyl - A_sph) / A_sph, ellipse areas
  double improvement_ni_pct;     // (A_cyl - A_sph) / A_sph, integrated areas
  double paper_area_hemicylinder;
  double paper_area_hemisphere;
  double paper_improvement_pct;
};

struct PaperTables {
  std::vector<Table1Row> table1;
  std::vector<Table2Row> table2;
  std::vector<Table3Row> table3;
};

std::vector<Table1Row> compute_table1();
std::vector<Table2Row> compute_table2();
std::vector<Table3Row> compute_table3();
PaperTables compute_paper_tables();

// Improvement of area `cylinder` over `sphere` in percent, relative to `reference`.
double improvement_percent(double cylinder, double sphere, double reference);

// JSON keys as in the CLI contract: table1 [{k, Ck, paper}], table2 [{k, hemicylinder,
// hemisphere, paper_hemicylinder, paper_hemisphere}], table3 [{k, area_ellipse_hemicylinder,
// area_ellipse_hemisphere, area_ni_hemicylinder, area_ni_hemisphere, improvement_paper_pct,
// improvement_pct, paper_improvement_pct}] plus improvement_ni_pct, paper_area_hemicylinder,
// paper_area_hemisphere. k = inf is the string "inf" (cli_format.hpp).
nlohmann::json to_json(const PaperTables& tables);
// Three titled, aligned text tables, each with a diff (ours - paper) column.
std::string to_text(const PaperTables& tables);

}  // namespace softfinger::sim
