// adrc/sim/recorder.hpp — per-sample signals of the closed loop, and their atomic CSV file.
//
// Recorder::sample(t, X) evaluates the closed loop at (t, X) and stores one Row:
//   t [s]; r [m], ṙ [m/s]; x1..x4; x1r [m]; e1 = x3 − r, e3 = x1 − x1r [m]; u [V];
//   the estimates x̃3 [m], x̃4 [m/s], ẽ3 [m], ẽ4 [m/s], Γ̃, Ψ̃ [m/s²];
//   the true Γ, Ψ [m/s²] and e4 = x2 − ẋ1r [m/s], so that estimation errors are visible.
// True Γ is TwoMassPlant::Gamma. True Ψ = PsiPlant − b1/m1·ẋ1r − ẍ1r (docs/model.md) needs
// ẍ1r = d/dt ẋ1r along the flow, computed exactly for the regularized loop by forward-mode
// AutoDiff over (X, t): ẍ1r = ∇_X ẋ1r · Ẋ + ∂ẋ1r/∂t. With the exact sign, the impulsive part of
// ẍ1r (from the switching of x̃4) has zero derivative almost everywhere and is not included.
//
// write_csv() writes to "<path>.tmp.<pid>", checks every write, flushes and renames onto
// <path>: the file either appears complete or not at all. An existing <path> that is not a
// regular file (a device, a directory) is never replaced. Failures throw adrc::io_error naming
// the path and the reason.
#pragma once

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>
#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>
#include <sys/stat.h>
#include <unistd.h>

#include "adrc/closed_loop.hpp"
#include "adrc/exceptions.hpp"

namespace adrc::sim {

struct Row {
  static constexpr int kColumns = 20;
  double t, r, rd, x1, x2, x3, x4, x1r, e1, e3, u, x3_hat, x4_hat, e3_hat, e4_hat, gamma_hat,
      psi_hat, gamma, psi, e4;
  std::array<double, kColumns> values() const {
    return {t, r, rd, x1, x2, x3, x4, x1r, e1, e3, u, x3_hat, x4_hat, e3_hat, e4_hat, gamma_hat,
            psi_hat, gamma, psi, e4};
  }
};

/// CSV header names with units, in Row order.
inline const std::array<const char*, Row::kColumns>& csv_columns() {
  static const std::array<const char*, Row::kColumns> c = {
      "t [s]",        "r [m]",        "rd [m/s]",       "x1 [m]",        "x2 [m/s]",
      "x3 [m]",       "x4 [m/s]",     "x1r [m]",        "e1 [m]",        "e3 [m]",
      "u [V]",        "x3_hat [m]",   "x4_hat [m/s]",   "e3_hat [m]",    "e4_hat [m/s]",
      "Gamma_hat [m/s^2]", "Psi_hat [m/s^2]", "Gamma [m/s^2]", "Psi [m/s^2]", "e4 [m/s]"};
  return c;
}

class Recorder {
 public:
  using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, 13, 1>>;

  explicit Recorder(const ClosedLoop<double>& loop)
      : loop_(loop), ad_loop_(loop.template cast<AD>()) {}

  void reserve(std::size_t n) { rows_.reserve(n); }

  void sample(double t, const Eigen::Matrix<double, 12, 1>& X) {
    using CL = ClosedLoop<double>;
    const auto s = loop_.evaluate(t, X);
    const auto& p = loop_.config().nominal;
    // ẍ1r by AutoDiff over (X, t).
    Eigen::Matrix<AD, 12, 1> Xa;
    for (int i = 0; i < 12; ++i) Xa(i) = AD(X(i), 13, i);
    const AD ta(t, 13, 12);
    const AD x1r_dot = ad_loop_.evaluate(ta, Xa).x1r_dot;
    const auto& g = x1r_dot.derivatives();
    const double x1r_ddot = g.head<12>().dot(s.xdot) + g(12);
    const Eigen::Vector4d xp = X.head<4>();
    Row r;
    r.t = t;
    r.r = s.ref.r;
    r.rd = s.ref.rd;
    r.x1 = X(CL::kX1);
    r.x2 = X(CL::kX2);
    r.x3 = X(CL::kX3);
    r.x4 = X(CL::kX4);
    r.x1r = s.ctrl.x1r;
    r.e1 = s.ctrl.e1;
    r.e3 = s.ctrl.e3;
    r.u = s.ctrl.u;
    r.x3_hat = X(CL::kX3Hat);
    r.x4_hat = X(CL::kX4Hat);
    r.e3_hat = X(CL::kE3Hat);
    r.e4_hat = X(CL::kE4Hat);
    r.gamma_hat = X(CL::kGamma);
    r.psi_hat = X(CL::kPsi);
    r.gamma = loop_.plant().Gamma(xp, s.ctrl.u);
    r.psi = loop_.plant().PsiPlant(xp, s.ctrl.u) - p.b1 / p.m1 * s.x1r_dot - x1r_ddot;
    r.e4 = X(CL::kX2) - s.x1r_dot;
    rows_.push_back(r);
  }

  const std::vector<Row>& rows() const { return rows_; }

 private:
  ClosedLoop<double> loop_;
  ClosedLoop<AD> ad_loop_;
  std::vector<Row> rows_;
};

/// Throws adrc::io_error unless `dir` is an existing, writable directory: for tools that must
/// refuse bad output paths before a long computation rather than after it.
inline void require_writable_directory(const std::string& dir) {
  struct stat st {};
  if (::stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
    throw io_error("output directory '" + dir + "' does not exist (create it first)");
  if (::access(dir.c_str(), W_OK) != 0)
    throw io_error("output directory '" + dir + "' is not writable");
}

/// Writes `contents` to `path` atomically (temporary file + rename). Throws adrc::io_error.
inline void write_file_atomically(const std::string& path, const std::string& contents) {
  // Renaming onto a device or directory would replace it: only regular files are targets.
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode))
    throw io_error("refusing to replace '" + path + "': it exists and is not a regular file");
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw io_error("cannot open '" + tmp + "' for writing: " + std::strerror(errno));
  const bool ok = std::fwrite(contents.data(), 1, contents.size(), f) == contents.size() &&
                  std::fflush(f) == 0 && ::fsync(::fileno(f)) == 0;
  const int err = errno;
  if (std::fclose(f) != 0 || !ok) {
    std::remove(tmp.c_str());
    throw io_error("cannot write '" + tmp + "': " + std::strerror(ok ? errno : err));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    std::remove(tmp.c_str());
    throw io_error("cannot rename '" + tmp + "' to '" + path + "': " + std::strerror(e));
  }
}

/// The CSV text of rows (header with units, %.10g). Throws adrc::io_error on a non-finite value.
inline std::string csv_text(const std::vector<Row>& rows) {
  std::string out;
  out.reserve(rows.size() * Row::kColumns * 16 + 512);
  const auto& cols = csv_columns();
  for (int i = 0; i < Row::kColumns; ++i) {
    out += cols[i];
    out += i + 1 < Row::kColumns ? ',' : '\n';
  }
  char buf[32];
  for (const Row& r : rows) {
    const auto v = r.values();
    for (int i = 0; i < Row::kColumns; ++i) {
      if (!std::isfinite(v[i]))
        throw io_error(std::string("refusing to write a non-finite value in column '") + cols[i] +
                       "' at t = " + adrc::detail::format_value(r.t) + " s");
      const int n = std::snprintf(buf, sizeof buf, "%.10g", v[i]);
      out.append(buf, static_cast<std::size_t>(n));
      out += i + 1 < Row::kColumns ? ',' : '\n';
    }
  }
  return out;
}

inline void write_csv(const std::string& path, const std::vector<Row>& rows) {
  write_file_atomically(path, csv_text(rows));
}

}  // namespace adrc::sim
