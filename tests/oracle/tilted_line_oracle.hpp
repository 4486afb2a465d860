#pragma once
// An oracle for a tilted hemicylinder's line contact (docs/model.md section 6, "Tilted
// hemicylinders"), written from the geometry and the contact-size formulas of section 3 alone:
// the rigid cylinder posed in 3-D at a tilt and a height, each section's lowest point found by a
// search over its circle, its half-width the chord there and its load per unit length the
// inverse of the size law (Hertz's line contact or a fit) over the whole length, the load
// integrated by composite Simpson over the part below the surface and the height found by
// bisection until it is N. Independent of models::tilted_line_contact's closed forms.
namespace softfinger::oracle {

struct LineLawOracle {
  double radius = 0.01;   // R (m)
  double length = 0.02;   // L (m)
  bool hertz = true;      // a = sqrt(4 N R / (pi L E*)); else the fit a = c N^gamma
  double e_star = 0.0;    // E* (Pa), Hertz
  double c = 0.0, gamma = 0.5;  // the fit's
};

struct TiltedLineOracle {
  double from = 0.0, to = 0.0;  // the part in contact along the axis (m)
  double deepest = 0.0;         // its indentation at the deeper end (m)
  double pressure_centre = 0.0; // where the load acts along the axis (m)
};

// The contact under N at tilt (rad, deeper towards +s) over the axial span [from, to].
TiltedLineOracle tilted_line_oracle(const LineLawOracle& law, double normal_force, double tilt, double from,
                                    double to);

}  // namespace softfinger::oracle
