// adrc/sim/metrics.hpp — the per-phase error bands of the summary JSON.
//
// Phases follow the paper's compensation schedule: "none" [0, gamma_on), "gamma"
// [gamma_on, psi_on), "gamma+psi" [psi_on, t_final] (paper: [0,20), [20,40), [40,60]).
//   max_abs_e1 [m]: tracking (sine): max |e1| over the last 10 s of the phase;
//                   regulation (pulse): max |e1| over the last 1 s of every plateau of r in the
//                   phase (plateaus are delimited by the pulse edges and the phase bounds).
//   max_abs_u [V]:  max |u| over the whole phase.
// Both are taken over the recorded samples (1 ms in the paper runs). Every interval is
// half-open [a, b) except that the last phase and its tracking window include t_final. The
// plateau windows [b − 1, b) are always half-open: r jumps at b (also at b = t_final = 60 s,
// where the pulse starts a new period). A horizon shorter than the
// schedule keeps only the phases it reaches, the last one ending at t_final.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "adrc/sim/recorder.hpp"

namespace adrc::sim {

struct PhaseMetrics {
  std::string name;
  double t0, t1;
  double max_abs_e1;
  double max_abs_u;
};

enum class ReferenceKind { Tracking, Regulation };

inline const char* to_string(ReferenceKind k) {
  return k == ReferenceKind::Tracking ? "sine" : "pulse";
}

/// @param edges the reference's discontinuity times in (0, t_final) (regulation only).
inline std::vector<PhaseMetrics> phase_metrics(const std::vector<Row>& rows, ReferenceKind kind,
                                               const CompensationSchedule& sched, double t_final,
                                               const std::vector<double>& edges) {
  struct Window {
    double a, b;
    bool closed;
  };
  std::vector<PhaseMetrics> out = {{"none", 0.0, sched.gamma_on, 0, 0},
                                   {"gamma", sched.gamma_on, sched.psi_on, 0, 0},
                                   {"gamma+psi", sched.psi_on, t_final, 0, 0}};
  // A shortened horizon drops the phases it does not reach and truncates the one it ends in.
  while (!out.empty() && out.back().t0 >= t_final) out.pop_back();
  if (!out.empty()) out.back().t1 = t_final;
  for (std::size_t ip = 0; ip < out.size(); ++ip) {
    PhaseMetrics& ph = out[ip];
    const bool last = ip + 1 == out.size();
    std::vector<Window> windows;
    if (kind == ReferenceKind::Tracking) {
      windows.push_back({std::max(ph.t0, ph.t1 - 10.0), ph.t1, last});
    } else {
      std::vector<double> bounds = {ph.t0};
      for (double e : edges)
        if (e > ph.t0 && e < ph.t1) bounds.push_back(e);
      bounds.push_back(ph.t1);
      for (std::size_t i = 0; i + 1 < bounds.size(); ++i)
        windows.push_back({std::max(bounds[i], bounds[i + 1] - 1.0), bounds[i + 1], false});
    }
    auto inside = [](double t, double a, double b, bool closed) {
      return t >= a && (closed ? t <= b : t < b);
    };
    for (const Row& r : rows) {
      if (inside(r.t, ph.t0, ph.t1, last)) ph.max_abs_u = std::max(ph.max_abs_u, std::abs(r.u));
      for (const Window& w : windows)
        if (inside(r.t, w.a, w.b, w.closed)) ph.max_abs_e1 = std::max(ph.max_abs_e1, std::abs(r.e1));
    }
  }
  return out;
}

}  // namespace adrc::sim
