#pragma once
// A hemicylinder's line contact with its axis tilted out of the object's surface: how much of
// its length touches, where, and how deep (docs/model.md section 6, "Tilted hemicylinders").
//
// Along the cylinder's lowest line (the generator nearest the surface) the indentation is linear
// in the axial coordinate s, delta(s) = delta_0 + s sin(tilt). Each section is taken as the
// flat-face line contact at its own indentation (a << R, the tilt small enough that a section's
// neighbours do not carry it): its half-width is the chord of the rigid section at that depth,
// a(s)^2 = 2 R' delta(s), and its load per unit length q(s) is what the fingertip's line law
// a = c (q L)^gamma gives that half-width,
//
//   q(delta) = K delta^m,   m = 1 / (2 gamma),   K = (2 R')^m / (L c^(1/gamma)),
//
// so that an untilted line (delta uniform) is the law itself, a = c N^gamma. The normal force is
// N = integral of q over the part with delta > 0, which fixes delta_0:
//
//   partial contact:  delta_max = ((m + 1) N sin(tilt) / K)^(1/(m+1)),  length delta_max / sin(tilt)
//   whole span:       delta_hi^(m+1) - delta_lo^(m+1) = (m + 1) N sin(tilt) / K,
//                     delta_hi - delta_lo = W sin(tilt)  (W the span's length; Newton)
//
// The contact goes continuously from the whole span (lying flat: no threshold) to the part near
// the deeper end as the tilt grows, shrinking as sin(tilt)^(-1/(m+1)).
#include "softfinger/models/soft_finger_law.hpp"

namespace softfinger::models {

// The line contact's law over the fingertip's whole length L: a = exp(log_c) N^gamma for a load
// N spread evenly over L, and the effective radius R' across the line (R on a flat face, R Ro /
// (R + Ro) along a cylinder of radius Ro).
struct LineContactLaw {
  double log_c = 0.0;
  double gamma = 0.5;   // (0, 1/2]
  double length = 0.0;  // L, m
  double radius = 0.0;  // R', m
};
// The fingertip's own line law on a flat face (a hemicylinder's; throws std::invalid_argument for
// a hemisphere).
LineContactLaw flat_line_law(const SoftFingerLaw& law);

struct LineIndentation {
  double from = 0.0, to = 0.0;  // the part in contact, axial coordinates (m), from < to
  double deepest = 0.0;         // delta at its deeper end (m)
  // Where the load q(s) acts: its centre along the axis (m), the middle for a level line, moving
  // towards the deeper end with the tilt (by (m + 1) / (m + 2) of the part from its shallow end
  // once it lifts off): the line's resistance to rocking.
  double pressure_centre = 0.0;
  bool lifted = false;          // part of the span lifts off (the contact is shorter than it)
  double length() const { return to - from; }
};

// The contact of the line law under normal force N > 0 with the indentation's slope along the
// axis d delta / ds = slope (sin of the tilt; positive: deeper towards +s; |slope| < 1), over the
// span [span_from, span_to] of the axis that lies over the object (the fingertip's [-L/2, L/2],
// clipped by the object's edges). Throws std::invalid_argument naming the bad value.
LineIndentation tilted_line_contact(const LineContactLaw& law, double normal_force, double slope, double span_from,
                                    double span_to);

// ln c of the line carrying its load over contact_length of its length L only: a = c (N L / L_c)^gamma,
// the load per unit length over the part in contact (docs/model.md section 8, "Edges").
double log_c_over(const LineContactLaw& law, double contact_length);

}  // namespace softfinger::models
