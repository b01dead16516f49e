// adrc/sim/recorder.hpp — per-sample signals of the closed loop, and their atomic CSV file.
//
// Recorder::sample(t, X) evaluates the closed loop at (t, X) and stores one Row:
//   t [s]; r [m], ṙ [m/s]; x1..x4; x1r [m]; e1 = x3 − r, e3 = x1 − x1r [m]; u [V];
//   the estimates x̃3 [m], x̃4 [m/s], ẽ3 [m], ẽ4 [m/s], Γ̃, Ψ̃ [m/s²];
//   the true Γ, Ψ [m/s²] and e4 = x2 − ẋ1r [m/s], so that estimation errors are visible.
// True Γ is TwoMassPlant::Gamma. True Ψ = PsiPlant − b1/m1·ẋ1r − ẍ1r (docs/model.md) needs
// ẍ1r = d/dt ẋ1r along the flow: ClosedLoop::evaluate(t, X, true), the analytic derivative (exact
// for the regularized loop; tests/autodiff_test.cpp checks it against forward-mode AutoDiff). With
// the exact sign, the impulsive part of ẍ1r (from the switching of x̃4) is not included.
// A row is one closed-loop evaluation (the plant's saturation once) plus a few dozen flops.
//
// Output: CsvWriter streams rows (formatted in parallel with the run) to "<path>.tmp.<pid>" and
// renames it onto <path> at commit(): the file either appears complete or not at all, and memory
// does not grow with the horizon. Numbers are std::to_chars' shortest round-trip form (a cell
// parses back to the exact double), written by the identical but faster to_chars_shortest
// (shortest_double.hpp). An existing <path> that is not a regular file (a device, a directory)
// is never replaced. Failures throw adrc::io_error naming the path and the reason.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cerrno>
#include <condition_variable>
#include <deque>
#include <exception>
#include <limits>
#include <mutex>
#include <optional>
#include <thread>
#include <cstdio>
#include <cstring>
#include <string>
#include <utility>
#include <vector>
#include <fcntl.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include "adrc/closed_loop.hpp"
#include "adrc/exceptions.hpp"
#include "adrc/sim/shortest_double.hpp"

namespace adrc::sim {

/// One recorded sample: the columns every controller has (t, the reference, the plant state,
/// the virtual reference x1r of the cascade, e1, e3 and u), then up to kSignals of the
/// controller's own named signals (a RowLayout names them; the paper's are PaperSignal).
struct Row {
  static constexpr int kCommon = 11;
  static constexpr int kSignals = 10;  // the most any controller records (the gap-filter form)
  static constexpr int kColumns = kCommon + kSignals;  ///< at most
  double t, r, rd, x1, x2, x3, x4, x1r, e1, e3, u;
  std::array<double, kSignals> s;  ///< the controller's signals, RowLayout order

  // The paper controller's signals by name (PaperSignal order).
  double& x3_hat() { return s[0]; }
  double& x4_hat() { return s[1]; }
  double& e3_hat() { return s[2]; }
  double& e4_hat() { return s[3]; }
  double& gamma_hat() { return s[4]; }
  double& psi_hat() { return s[5]; }
  double& gamma() { return s[6]; }
  double& psi() { return s[7]; }
  double& e4() { return s[8]; }
  double x3_hat() const { return s[0]; }
  double x4_hat() const { return s[1]; }
  double e3_hat() const { return s[2]; }
  double e4_hat() const { return s[3]; }
  double gamma_hat() const { return s[4]; }
  double psi_hat() const { return s[5]; }
  double gamma() const { return s[6]; }
  double psi() const { return s[7]; }
  double e4() const { return s[8]; }

  std::array<double, kColumns> values() const {
    static_assert(kSignals == 10, "values() lists every signal slot: update it with kSignals");
    return {t, r, rd, x1, x2, x3, x4, x1r, e1, e3, u, s[0], s[1], s[2], s[3], s[4], s[5], s[6], s[7], s[8], s[9]};
  }
};

/// Names with units of a controller's signal columns (at most Row::kSignals).
struct RowLayout {
  std::vector<std::string> signals;
  int columns() const { return Row::kCommon + static_cast<int>(signals.size()); }
};

/// The common column names with units, in Row order.
inline const std::array<const char*, Row::kCommon>& common_columns() {
  static const std::array<const char*, Row::kCommon> c = {
      "t [s]", "r [m]", "rd [m/s]", "x1 [m]", "x2 [m/s]", "x3 [m]", "x4 [m/s]", "x1r [m]", "e1 [m]", "e3 [m]", "u [V]"};
  return c;
}

/// The paper controller's signals: the estimates x̃3 [m], x̃4 [m/s], ẽ3 [m], ẽ4 [m/s], Γ̃, Ψ̃
/// [m/s²] and the true Γ, Ψ [m/s²] and e4 = x2 − ẋ1r [m/s].
inline RowLayout paper_layout() {
  return {{"x3_hat [m]", "x4_hat [m/s]", "e3_hat [m]", "e4_hat [m/s]", "Gamma_hat [m/s^2]", "Psi_hat [m/s^2]",
           "Gamma [m/s^2]", "Psi [m/s^2]", "e4 [m/s]"}};
}

/// CSV header names with units of `layout`, in Row order.
inline std::vector<std::string> csv_columns(const RowLayout& layout = paper_layout()) {
  std::vector<std::string> c(common_columns().begin(), common_columns().end());
  c.insert(c.end(), layout.signals.begin(), layout.signals.end());
  return c;
}

/// Records the signals of the paper's loop (Row). A class template only so that the project's
/// build compiles it once (src/runs.cpp, ADRC_EXTERN_RUNS below); use the alias Recorder.
template <int = 0>
class BasicRecorder {
 public:
  explicit BasicRecorder(const ClosedLoop<double>& loop);

  void reserve(std::size_t n) { rows_.reserve(n); }

  /// The recorded signals at (t, X), without storing them.
  Row row(double t, const Eigen::Matrix<double, 12, 1>& X) const;

  /// row(t, X), stored.
  void sample(double t, const Eigen::Matrix<double, 12, 1>& X) { rows_.push_back(row(t, X)); }

  const std::vector<Row>& rows() const { return rows_; }

 private:
  ClosedLoop<double> loop_;
  std::vector<Row> rows_;
};
using Recorder = BasicRecorder<>;

// Defined outside the class (not implicitly inline), so that the explicit instantiation
// declaration below keeps every includer of the project's build from compiling them again.
template <int I>
BasicRecorder<I>::BasicRecorder(const ClosedLoop<double>& loop) : loop_(loop) {}

template <int I>
Row BasicRecorder<I>::row(double t, const Eigen::Matrix<double, 12, 1>& X) const {
  using CL = ClosedLoop<double>;
  const auto s = loop_.evaluate(t, X, /*acceleration=*/true);
  const auto& p = loop_.config().nominal;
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
  r.x3_hat() = X(CL::kX3Hat);
  r.x4_hat() = X(CL::kX4Hat);
  r.e3_hat() = X(CL::kE3Hat);
  r.e4_hat() = X(CL::kE4Hat);
  r.gamma_hat() = X(CL::kGamma);
  r.psi_hat() = X(CL::kPsi);
  const auto lumped = loop_.plant().lumped(xp, s.ctrl.u, s.xdot.head<4>());
  r.gamma() = lumped.gamma;
  r.psi() = lumped.psi_plant - p.b1 / p.m1 * s.x1r_dot - s.x1r_ddot;
  r.e4() = X(CL::kX2) - s.x1r_dot;
  return r;
}

#ifdef ADRC_EXTERN_RUNS
extern template class BasicRecorder<0>;
#endif

/// A Row with the common columns filled: t, the reference, the plant state x, x1r, e1 = x3 − r,
/// e3 = x1 − x1r and u; the controller's signals zero.
inline Row common_row(double t, const ReferenceSample<double>& ref, const Eigen::Vector4d& x, double x1r, double u) {
  Row r{};
  r.t = t;
  r.r = ref.r;
  r.rd = ref.rd;
  r.x1 = x(0);
  r.x2 = x(1);
  r.x3 = x(2);
  r.x4 = x(3);
  r.x1r = x1r;
  r.e1 = x(2) - ref.r;
  r.e3 = x(0) - x1r;
  r.u = u;
  return r;
}

/// The recorded row of any ControlLoop<C> at (t, X): the common columns and C's own signals
/// (C::signal_names()); the layout of its CSV is control_loop_layout<C>().
template <typename Controller>
Row control_loop_row(const ControlLoop<Controller>& loop, double t,
                     const typename ControlLoop<Controller>::State& X) {
  const ReferenceSample<double> ref = loop.reference(t);
  const Measurement<double> y{X(0), X(2)};
  const typename Controller::State z = X.template tail<Controller::kStates>();
  const auto sig = loop.controller().signals(t, z, y, ref);
  static_assert(decltype(sig.values)().size() <= static_cast<std::size_t>(Row::kSignals),
                "more controller signals than Row holds");
  Row r = common_row(t, ref, X.template head<4>(), sig.x1r, loop.controller().evaluate(t, z, y, ref).u);
  for (std::size_t i = 0; i < sig.values.size(); ++i) r.s[i] = sig.values[i];
  return r;
}

template <typename Controller>
RowLayout control_loop_layout() {
  return {Controller::signal_names()};
}

/// Throws adrc::io_error unless `dir` is an existing, writable directory: for tools that must
/// refuse bad output paths before a long computation rather than after it.
inline void require_writable_directory(const std::string& dir) {
  struct stat st {};
  if (::stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
    throw io_error("output directory '" + dir + "' does not exist (create it first)");
  if (::access(dir.c_str(), W_OK) != 0)
    throw io_error("output directory '" + dir + "' is not writable");
}

/// The longest CSV line of one row: 20 cells of at most 24 characters (std::to_chars' shortest
/// form of a double, sign and exponent included) and their separators [bytes].
inline constexpr long kCsvRowMaxBytes = Row::kColumns * 25;

/// Throws adrc::invalid_argument, with the numbers, unless the free space of directory `dir`
/// holds `rows` CSV rows at their longest (kCsvRowMaxBytes): a run whose output cannot fit is
/// refused before it starts rather than failing after hours.
inline void require_space_for_csv(const std::string& dir, long rows) {
  struct statvfs fs {};
  // Unknown (no statvfs, or a pseudo file system such as /proc that reports no blocks): the
  // writes themselves will tell.
  if (::statvfs(dir.c_str(), &fs) != 0 || fs.f_blocks == 0) return;
  const double free_bytes = static_cast<double>(fs.f_bavail) * static_cast<double>(fs.f_frsize);
  const double need = static_cast<double>(rows) * static_cast<double>(kCsvRowMaxBytes);
  if (need > free_bytes) {
    char buf[320];
    std::snprintf(buf, sizeof buf,
                  "the output would not fit: %.6g rows x up to %ld bytes = %.3g GB, but '%s' has "
                  "%.3g GB free; shorten simulation.t_final or raise simulation.output_dt",
                  static_cast<double>(rows), kCsvRowMaxBytes, need / 1e9, dir.c_str(), free_bytes / 1e9);
    throw invalid_argument(buf);
  }
}

/// A file that appears complete at `path` or not at all: written to "<path>.tmp.<pid>", every
/// write checked, then flushed, fsync'ed and renamed onto <path> by commit(). An existing <path>
/// that is not a regular file (a device, a directory) is never replaced. Destroyed without
/// commit() (an exception, a stopped run), it removes the temporary file. Throws adrc::io_error
/// naming the path and the reason.
class AtomicFile {
 public:
  explicit AtomicFile(std::string path) : path_(std::move(path)) {
    // Renaming onto a device or directory would replace it: only regular files are targets.
    struct stat st {};
    if (::stat(path_.c_str(), &st) == 0 && !S_ISREG(st.st_mode))
      throw io_error("refusing to replace '" + path_ + "': it exists and is not a regular file");
    tmp_ = path_ + ".tmp." + std::to_string(::getpid());
    f_ = std::fopen(tmp_.c_str(), "wb");
    if (!f_) throw io_error("cannot open '" + tmp_ + "' for writing: " + std::strerror(errno));
  }
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile() { discard(); }

  const std::string& path() const { return path_; }

  void write(const char* data, std::size_t n) {
    if (!f_) throw io_error("'" + tmp_ + "' is already closed");
    if (std::fwrite(data, 1, n, f_) != n) fail_write(errno);
#ifdef __linux__
    // Start the write-back of every further MiB now (asynchronously), so that the fsync of
    // commit() waits only for the tail instead of the whole file.
    if ((unsynced_ += n) >= (std::size_t(1) << 20)) {
      if (std::fflush(f_) != 0) fail_write(errno);
      ::sync_file_range(::fileno(f_), 0, 0, SYNC_FILE_RANGE_WRITE);
      unsynced_ = 0;
    }
#endif
  }
  void write(const std::string& s) { write(s.data(), s.size()); }

  /// Flushes, syncs, closes and renames the temporary file onto path().
  void commit() {
    if (!f_) throw io_error("'" + tmp_ + "' is already closed");
    const bool ok = std::fflush(f_) == 0 && ::fsync(::fileno(f_)) == 0;
    const int err = errno;
    const bool closed = std::fclose(f_) == 0;
    f_ = nullptr;
    if (!ok || !closed) {
      std::remove(tmp_.c_str());
      throw io_error("cannot write '" + tmp_ + "': " + std::strerror(ok ? errno : err));
    }
    if (std::rename(tmp_.c_str(), path_.c_str()) != 0) {
      const int e = errno;
      std::remove(tmp_.c_str());
      throw io_error("cannot rename '" + tmp_ + "' to '" + path_ + "': " + std::strerror(e));
    }
  }

 private:
  [[noreturn]] void fail_write(int err) {
    discard();
    throw io_error("cannot write '" + tmp_ + "': " + std::strerror(err));
  }
  void discard() noexcept {
    if (!f_) return;
    std::fclose(f_);
    f_ = nullptr;
    std::remove(tmp_.c_str());
  }

  std::string path_, tmp_;
  std::FILE* f_ = nullptr;
  std::size_t unsynced_ = 0;  ///< bytes written since the last write-back was started
};

/// Writes `contents` to `path` atomically (AtomicFile). Throws adrc::io_error.
inline void write_file_atomically(const std::string& path, const std::string& contents) {
  AtomicFile f(path);
  f.write(contents);
  f.commit();
}

/// The CSV header line of `layout` (names with units, Row order, '\n'-terminated).
inline std::string csv_header(const RowLayout& layout = paper_layout()) {
  std::string out;
  const auto cols = csv_columns(layout);
  for (std::size_t i = 0; i < cols.size(); ++i) {
    out += cols[i];
    out += i + 1 < cols.size() ? ',' : '\n';
  }
  return out;
}

/// Appends one CSV line of `r` (the common columns and the first `signals` controller signals)
/// to `out`. Numbers are std::to_chars' shortest round-trip form: parsing a cell back (strtod,
/// Python's float) gives exactly the recorded double. Throws adrc::io_error on a non-finite
/// value, naming the column (of `layout`) and t.
inline void append_csv_row(std::string& out, const Row& r, const RowLayout& layout = paper_layout()) {
  const auto v = r.values();
  const int n = layout.columns();
  char buf[Row::kColumns * 32];
  char* p = buf;
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(v[i]))
      throw io_error("refusing to write a non-finite value in column '" + csv_columns(layout)[i] +
                     "' at t = " + adrc::detail::format_value(r.t) + " s");
    p = to_chars_shortest(p, buf + sizeof buf, v[i]).ptr;  // = std::to_chars; ≤ 24 characters
    *p++ = i + 1 < n ? ',' : '\n';
  }
  out.append(buf, static_cast<std::size_t>(p - buf));
}

/// A CSV file written row by row as a run produces them, so that memory does not grow with the
/// horizon; atomic like AtomicFile (commit() at the end, nothing left behind otherwise).
///
/// Formatting the numbers costs more than the CVODE run itself (≈ 45 ns per number, 20 per
/// row), so it runs in parallel with the simulation and on more than one thread:
/// - write() appends the row to a block of kBlock rows; a full block is queued with its
///   sequence number.
/// - `formatters` threads take blocks from the queue, format each into their own buffer, and
///   write the buffers to the temporary file strictly in sequence order.
/// - The producing thread helps instead of waiting: when kBlocksInFlight blocks are queued it
///   formats the oldest one itself, and commit() formats what is left on it too. Memory stays
///   bounded by the blocks in flight.
/// An error of any formatter (a non-finite value, a failed write) is rethrown by the next
/// write() that hands over a block, or by commit(), with the message it would have had inline;
/// of several, the one of the earliest row wins, so the message does not depend on scheduling.
class CsvWriter {
 public:
  static constexpr std::size_t kBlock = 1024;        ///< rows per block (160 KiB of rows)
  static constexpr std::size_t kBlocksInFlight = 4;  ///< blocks queued at most

  /// `formatters`: threads besides the producer; 0 picks hardware_concurrency() − 1, clamped
  /// to 1…3 (the producer is busy with the simulation, and 1 ms rows rarely need more).
  explicit CsvWriter(const std::string& path, RowLayout layout = paper_layout(), unsigned formatters = 0)
      : file_(path), layout_(std::move(layout)) {
    if (layout_.signals.size() > static_cast<std::size_t>(Row::kSignals))
      throw invalid_argument("CsvWriter: " + std::to_string(layout_.signals.size()) + " signal columns, at most " +
                             std::to_string(Row::kSignals));
    if (formatters == 0)
      formatters = std::clamp(std::thread::hardware_concurrency(), 2u, 4u) - 1;
    file_.write(csv_header(layout_));
    block_.reserve(kBlock);
    for (unsigned i = 0; i < formatters; ++i)
      threads_.emplace_back([this] {
        std::string text;
        while (auto job = next_job()) process(std::move(*job), text);
      });
  }
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;
  ~CsvWriter() { stop(/*discard=*/true); }  // then AtomicFile removes the temporary file

  void write(const Row& r) {
    block_.push_back(r);
    ++rows_;
    if (block_.size() == kBlock) hand_over();
  }
  std::size_t rows() const { return rows_; }
  const std::string& path() const { return file_.path(); }
  std::size_t formatters() const { return threads_.size(); }

  /// Writes the remaining rows (helping the formatters), waits for them, and renames the file
  /// into place.
  void commit() {
    hand_over();
    std::unique_lock<std::mutex> lock(mutex_);
    help(lock, 0);
    turn_.wait(lock, [this] { return written_ == queued_ || error_; });
    lock.unlock();
    stop();
    if (error_) std::rethrow_exception(error_);
    file_.commit();
  }

 private:
  struct Job {
    std::size_t seq;
    std::vector<Row> rows;
  };

  Job pop_locked() {
    Job job = std::move(queue_.front());
    queue_.pop_front();
    return job;
  }
  std::optional<Job> next_job() {
    std::unique_lock<std::mutex> lock(mutex_);
    work_.wait(lock, [this] { return !queue_.empty() || done_ || error_; });
    if (queue_.empty() || error_) return std::nullopt;
    return pop_locked();
  }
  /// On the producing thread, with `lock` held: formats the oldest queued blocks until at most
  /// `keep` are queued (or a formatter has failed).
  void help(std::unique_lock<std::mutex>& lock, std::size_t keep) {
    while (queue_.size() > keep && !error_) {
      Job job = pop_locked();
      lock.unlock();
      process(std::move(job), help_text_);
      lock.lock();
    }
  }
  void hand_over() {
    std::unique_lock<std::mutex> lock(mutex_);
    help(lock, kBlocksInFlight - 1);  // a full queue: format here rather than wait for a formatter
    if (error_) {
      lock.unlock();
      stop();  // the formatters finish their blocks, so error_ is the earliest row's
      std::rethrow_exception(error_);
    }
    if (!block_.empty()) queue_.push_back({queued_++, std::move(block_)});
    // Reuse a block a formatter has finished with (no fresh allocation, no new page faults).
    if (!free_.empty()) {
      block_ = std::move(free_.back());
      free_.pop_back();
    } else {
      block_ = {};
      block_.reserve(kBlock);
    }
    lock.unlock();
    work_.notify_one();
  }
  /// Formats `job` into `text`, waits for its turn, and appends it to the file.
  void process(Job job, std::string& text) {
    try {
      text.clear();
      text.reserve(kBlock * static_cast<std::size_t>(kCsvRowMaxBytes));
      for (const Row& r : job.rows) append_csv_row(text, r, layout_);
    } catch (...) {
      fail(job.seq, std::current_exception());
      return;
    }
    {
      std::unique_lock<std::mutex> lock(mutex_);
      turn_.wait(lock, [&] { return written_ == job.seq || error_; });
      if (error_) return;
    }
    // Only the job whose turn it is writes, so the file needs no lock of its own.
    try {
      file_.write(text.data(), text.size());
    } catch (...) {
      fail(job.seq, std::current_exception());
      return;
    }
    job.rows.clear();  // keeps its capacity for the next block
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++written_;
      free_.push_back(std::move(job.rows));
    }
    turn_.notify_all();
  }
  void fail(std::size_t seq, std::exception_ptr e) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!error_ || seq < error_seq_) {
        error_ = std::move(e);
        error_seq_ = seq;
      }
      queue_.clear();  // only later blocks are still queued
    }
    turn_.notify_all();
    work_.notify_all();
  }
  void stop(bool discard = false) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      done_ = true;
      if (discard) queue_.clear();
    }
    work_.notify_all();
    turn_.notify_all();
    for (std::thread& t : threads_)
      if (t.joinable()) t.join();
  }

  AtomicFile file_;
  RowLayout layout_;
  std::vector<Row> block_;
  std::size_t rows_ = 0;
  std::string help_text_;  ///< the producer's buffer when it formats a block itself
  std::mutex mutex_;
  std::condition_variable work_, turn_;
  std::deque<Job> queue_;
  std::size_t queued_ = 0;   ///< blocks queued so far (the next block's sequence number)
  std::size_t written_ = 0;  ///< blocks written so far (the sequence number whose turn it is)
  std::vector<std::vector<Row>> free_;  ///< written blocks, returned for reuse
  bool done_ = false;
  std::exception_ptr error_;
  std::size_t error_seq_ = 0;
  std::vector<std::thread> threads_;
};

inline void write_csv(const std::string& path, const std::vector<Row>& rows, const RowLayout& layout = paper_layout()) {
  CsvWriter w(path, layout);
  for (const Row& r : rows) w.write(r);
  w.commit();
}

}  // namespace adrc::sim
