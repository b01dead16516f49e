// adrc/sim/metrics.hpp — the per-phase error bands of the summary JSON.
//
// Phases follow the paper's compensation schedule: "none" [0, gamma_on), "gamma"
// [gamma_on, psi_on), "gamma+psi" [psi_on, t_final] (paper: [0,20), [20,40), [40,60]).
//   max_abs_e1 [m]: tracking (sine): max |e1| over the last 10 s of the phase;
//                   regulation (pulse): max |e1| over the last 1 s of every plateau of r in the
//                   phase (plateaus are delimited by the pulse edges and the phase bounds).
//   max_abs_u [V]:  max |u| over the whole phase.
//   max_abs_u_band [V]: max |u| over the windows of max_abs_e1 (what the u-limits of the
//                   design goals refer to: the pulse-edge jumps are outside them).
//   tv_u_band [V/s]: total variation of u per second over the same windows: Σ|u_k − u_{k−1}|
//                   over consecutive samples inside one window, divided by the windows' summed
//                   length. A chattering measure; for a sampled run recorded every sample
//                   (output_dt = Ts) it is exactly the TV of the applied, held voltage.
//   rms_e1_band [m]: root mean square of e1 over the same windows' samples.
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
  double max_abs_u_band;  ///< max |u| over the band windows of max_abs_e1 [V]
  double tv_u_band = 0;   ///< total variation of u per second over those windows [V/s]
  double rms_e1_band = 0; ///< root mean square of e1 over those windows' samples [m]
};

enum class ReferenceKind { Tracking, Regulation };

inline const char* to_string(ReferenceKind k) {
  return k == ReferenceKind::Tracking ? "sine" : "pulse";
}

/// The phase metrics computed online, one sample at a time, so that a run need not keep its
/// rows: add(t, e1, u) for every recorded sample in time order, then result().
class PhaseAccumulator {
 public:
  /// @param edges the reference's discontinuity times in (0, t_final) (regulation only).
  PhaseAccumulator(ReferenceKind kind, const CompensationSchedule& sched, double t_final,
                   const std::vector<double>& edges) {
    phases_ = {{"none", 0.0, sched.gamma_on, 0, 0, 0, 0, 0},
               {"gamma", sched.gamma_on, sched.psi_on, 0, 0, 0, 0, 0},
               {"gamma+psi", sched.psi_on, t_final, 0, 0, 0, 0, 0}};
    // A shortened horizon drops the phases it does not reach and truncates the one it ends in.
    while (!phases_.empty() && phases_.back().t0 >= t_final) phases_.pop_back();
    if (!phases_.empty()) phases_.back().t1 = t_final;
    for (std::size_t ip = 0; ip < phases_.size(); ++ip) {
      const PhaseMetrics& ph = phases_[ip];
      const bool last = ip + 1 == phases_.size();
      if (kind == ReferenceKind::Tracking) {
        windows_.push_back({ip, std::max(ph.t0, ph.t1 - 10.0), ph.t1, last, false, 0, 0, 0, 0, 0, 0});
      } else {
        std::vector<double> bounds = {ph.t0};
        for (double e : edges)
          if (e > ph.t0 && e < ph.t1) bounds.push_back(e);
        bounds.push_back(ph.t1);
        for (std::size_t i = 0; i + 1 < bounds.size(); ++i)
          windows_.push_back({ip, std::max(bounds[i], bounds[i + 1] - 1.0), bounds[i + 1], false, false, 0, 0, 0, 0, 0, 0});
      }
    }
  }

  void add(double t, double e1, double u) {
    for (std::size_t ip = 0; ip < phases_.size(); ++ip) {
      PhaseMetrics& ph = phases_[ip];
      if (inside(t, ph.t0, ph.t1, ip + 1 == phases_.size()))
        ph.max_abs_u = std::max(ph.max_abs_u, std::abs(u));
    }
    for (Window& w : windows_)
      if (inside(t, w.a, w.b, w.closed)) {
        PhaseMetrics& ph = phases_[w.phase];
        ph.max_abs_e1 = std::max(ph.max_abs_e1, std::abs(e1));
        ph.max_abs_u_band = std::max(ph.max_abs_u_band, std::abs(u));
        w.sum_e1_sq += e1 * e1;
        ++w.samples;
        if (w.seen) {
          w.tv += std::abs(u - w.u_last);
          w.span = t - w.t_first;
        } else {
          w.seen = true;
          w.t_first = t;
        }
        w.u_last = u;
      }
  }
  void add(const Row& r) { add(r.t, r.e1, r.u); }

  /// The metrics so far (tv_u_band from the windows' samples up to now).
  std::vector<PhaseMetrics> result() const {
    std::vector<PhaseMetrics> out = phases_;
    std::vector<double> tv(out.size(), 0.0), span(out.size(), 0.0), sq(out.size(), 0.0);
    std::vector<long> n(out.size(), 0);
    for (const Window& w : windows_) {
      tv[w.phase] += w.tv;
      span[w.phase] += w.span;
      sq[w.phase] += w.sum_e1_sq;
      n[w.phase] += w.samples;
    }
    for (std::size_t i = 0; i < out.size(); ++i) {
      out[i].tv_u_band = span[i] > 0 ? tv[i] / span[i] : 0.0;
      out[i].rms_e1_band = n[i] > 0 ? std::sqrt(sq[i] / static_cast<double>(n[i])) : 0.0;
    }
    return out;
  }

 private:
  struct Window {
    std::size_t phase;
    double a, b;
    bool closed;
    bool seen = false;
    double t_first = 0, u_last = 0, tv = 0, span = 0, sum_e1_sq = 0;
    long samples = 0;
  };
  static bool inside(double t, double a, double b, bool closed) {
    return t >= a && (closed ? t <= b : t < b);
  }
  std::vector<PhaseMetrics> phases_;
  std::vector<Window> windows_;
};

/// The metrics of recorded rows (PhaseAccumulator over all of them).
/// @param edges the reference's discontinuity times in (0, t_final) (regulation only).
inline std::vector<PhaseMetrics> phase_metrics(const std::vector<Row>& rows, ReferenceKind kind,
                                               const CompensationSchedule& sched, double t_final,
                                               const std::vector<double>& edges) {
  PhaseAccumulator acc(kind, sched, t_final, edges);
  for (const Row& r : rows) acc.add(r);
  return acc.result();
}

}  // namespace adrc::sim
