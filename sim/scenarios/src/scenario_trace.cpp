// The --trace time series of `softfinger simulate` (scenarios.hpp): CSV, one row per step,
// written to a temporary file beside the target and renamed, so a failure leaves nothing
// half-written.
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string_view>
#include <system_error>

#include "softfinger/sim/cli_format.hpp"
#include "softfinger/sim/scenarios.hpp"

namespace softfinger::sim {

std::string_view to_string(plugin::ObjectSurfaceReading reading) {
  switch (reading) {
    case plugin::ObjectSurfaceReading::flat: return "flat";
    case plugin::ObjectSurfaceReading::curved: return "curved";
    case plugin::ObjectSurfaceReading::edge: return "edge";
    case plugin::ObjectSurfaceReading::unread: return "unread";
  }
  return "?";
}

void write_trace_csv(const std::vector<TraceSample>& trace, const std::filesystem::path& path) {
  ReplacingFile file(path, "--trace");
  {
    std::ofstream out(file.temporary());
    if (!out) throw std::runtime_error("--trace: cannot write " + path.string());
    out << "time_s,grip_force_N,wrist_angle_rad,slide_m,spin_rad";
    for (const char* side : {"left", "right"})
      out << ',' << side << "_N," << side << "_ft_N," << side << "_mz_Nm," << side
          << "_utilisation," << side << "_regime," << side << "_dx_m," << side << "_dy_m," << side
          << "_dz_m";
    // Added after the first release of the format: new columns go at the end.
    for (const char* side : {"left", "right"}) out << ',' << side << "_outside_model";
    for (const char* side : {"left", "right"})
      out << ',' << side << "_patch_shape," << side << "_a_m," << side << "_b_m," << side << "_object_surface,"
          << side << "_cut_by_edge";
    for (const char* side : {"left", "right"}) out << ',' << side << "_l_m," << side << "_indentation_m";
    out << '\n';
    for (const TraceSample& s : trace) {
      out << exact_number(s.time) << ',' << exact_number(s.grip_force) << ','
          << exact_number(s.wrist_angle) << ',' << exact_number(s.slide) << ','
          << exact_number(s.spin);
      for (const TracePatch& p : s.patches)
        out << ',' << exact_number(p.normal_force) << ',' << exact_number(p.tangential_force) << ','
            << exact_number(p.moment) << ',' << exact_number(p.utilisation) << ','
            << (p.slipping ? "slip" : "stick") << ',' << exact_number(p.centre_offset[0]) << ','
            << exact_number(p.centre_offset[1]) << ',' << exact_number(p.centre_offset[2]);
      for (const TracePatch& p : s.patches) out << ',' << (p.outside_model ? 1 : 0);
      for (const TracePatch& p : s.patches)
        out << ',' << models::to_string(p.shape) << ',' << exact_number(p.half_width) << ','
            << exact_number(p.semi_minor) << ',' << to_string(p.object_surface) << ','
            << (p.cut_by_edge ? 1 : 0);
      for (const TracePatch& p : s.patches)
        out << ',' << exact_number(p.half_length) << ',' << exact_number(p.indentation);
      out << '\n';
    }
    out.flush();
    if (!out) throw std::runtime_error("--trace: cannot write " + path.string());
  }
  file.commit();
}

}  // namespace softfinger::sim
