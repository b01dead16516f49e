// adrc-montecarlo — seeded Monte Carlo robustness study of a paper run with the true plant
// drawn around the nominal one (include/adrc/sim/monte_carlo.hpp).
//
//   adrc-montecarlo run   --out FILE.csv [--summary FILE.json] [--run NAME] [--n N] [--seed S]
//                         [--spread S] [--spread-<p> S ...] [--model continuous|sampled]
//                         [--t-final T] [--threads K] [--shard k/n]
//   adrc-montecarlo merge --out FILE.csv [--summary FILE.json] SHARD.csv ...
// Exit codes: 0 success, 2 bad usage or input, 1 anything else (I/O). Output files are written
// atomically at the end; their directory is checked for writability before any run starts.
#include <adrc/sim/monte_carlo.hpp>
#include <adrc/sim/improved.hpp>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <string>
#include <unistd.h>
#include <vector>

namespace {

constexpr const char* kUsage = R"(usage:
  adrc-montecarlo run   --out FILE.csv [options]
  adrc-montecarlo merge --out FILE.csv [--summary FILE.json] SHARD.csv ...

run options (defaults in brackets):
  --run NAME        base paper run: reference and nominal d [fig08_tracking_d0.001]
  --n N             number of runs, > 0 [100]
  --seed S          master seed; run i uses seed_for(S, i) [1]
  --spread S        relative half-width of the uniform spread of every plant parameter,
                    0 <= S < 1 [0.1]
  --spread-m1 S ... one parameter: m1 m2 k1 k2 b1 b2 ka d
  --model M         continuous (CVODE, the reproduction's loop) or sampled (the experiment
                    emulation: Ts = 1e-5 s, encoder, +-10 V, play backlash) [continuous]
  --t-final T       horizon [s], > 0 [60]
  --controller K    paper_adrc, ladrc, pid, backlash_inverse, play_inverse or
                    ladrc_play_inverse, each at its tuning rule's defaults (the LADRC kinds
                    and PID told the +-10 V limit with --model sampled) [paper_adrc]
  --improved        the improved design at its one setting (docs/improved.md): play_inverse
                    with its tuned w/d, kp1 and kd1, super-twisting observers, the spring
                    model and, with --model sampled, the observers' switching at one encoder
                    count (not with --controller, the gain flags or --lambda-e/--lambda-x)
  --lambda-e --lambda-x L     super-twisting gains of observers (27), (28) [m^0.5/s], >= 0
                    [0: the paper's observers] (not with the LADRC kinds or pid)
  --width-ratio R   the inverse's smoothing w/d of backlash_inverse, play_inverse or
                    ladrc_play_inverse (with
                    --controller; [its rule's value])
  --kp1 --kd1 --kp2 --kd2 G   controller gains of (35)-(36) [158.8, 3.76, 7533, 174.7]
                    (paper_adrc, backlash_inverse and play_inverse only)
  --threads K       worker threads, 0 = all cores [0]
  --shard k/n       run only shard k of n (0 <= k < n), e.g. from SLURM_ARRAY_TASK_ID
  --out FILE.csv    one row per run: drawn parameters and each phase's error band
  --summary FILE    JSON summary: median, 95th percentile and max of each phase's band,
                    fractions diverged, at the amplifier limit, and at it in the last
                    phase's band window (band_at_limit) [FILE.csv with .json]
Progress (completed, total, rate, ETA) goes to stderr when it is a terminal.
Exit codes: 0 ok, 2 bad usage or input, 1 other errors (I/O).
)";

double parse_double(const std::string& flag, const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0')
    throw adrc::invalid_argument(flag + " expects a number, got '" + text + "'");
  return v;
}

long parse_long(const std::string& flag, const std::string& text) {
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno == ERANGE)
    throw adrc::invalid_argument(flag + " expects an integer, got '" + text + "'");
  return v;
}

/// Fails now, before hours of computation, if `path` cannot be created later.
void check_writable(const std::string& path) {
  const std::filesystem::path p(path);
  adrc::sim::require_writable_directory(p.has_parent_path() ? p.parent_path().string() : ".");
  std::error_code ec;
  if (std::filesystem::exists(p, ec) && !std::filesystem::is_regular_file(p, ec))
    throw adrc::io_error("refusing to replace '" + path + "': it exists and is not a regular file");
}

std::string default_summary(const std::string& csv) {
  const std::string ext = ".csv";
  if (csv.size() > ext.size() && csv.compare(csv.size() - ext.size(), ext.size(), ext) == 0)
    return csv.substr(0, csv.size() - ext.size()) + ".json";
  return csv + ".json";
}

void print_summary(const std::string& spec_line, const adrc::sim::MonteCarloSummary& s) {
  std::printf("%s\n", spec_line.c_str());
  std::printf("runs %ld, diverged %ld (%.1f %%), at the amplifier limit %ld (%.1f %%)\n", s.runs,
              s.diverged, s.runs ? 100.0 * double(s.diverged) / double(s.runs) : 0.0, s.hit_limit,
              s.runs ? 100.0 * double(s.hit_limit) / double(s.runs) : 0.0);
  std::printf("at the limit in the last phase's band window %ld (%.1f %%)\n", s.band_at_limit,
              s.runs ? 100.0 * double(s.band_at_limit) / double(s.runs) : 0.0);
  for (const auto& p : s.phases)
    std::printf("  %-10s max|e1| median %.3e  p95 %.3e  max %.3e m  (%ld runs)\n", p.phase.c_str(),
                p.median, p.p95, p.max, p.runs);
}

int run_command(const std::vector<std::string>& args) {
  adrc::sim::MonteCarloSpec spec;
  bool gains_set = false;   // --kp1 ... given
  bool lambda_set = false;  // --lambda-e / --lambda-x given
  bool controller_set = false, improved = false;
  double width_ratio = std::numeric_limits<double>::quiet_NaN();  // --width-ratio, if given
  adrc::sim::Shard shard;
  unsigned threads = 0;
  std::string out, summary;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= args.size()) throw adrc::invalid_argument(a + " needs a value");
      return args[++i];
    };
    if (a == "--out") {
      out = value();
    } else if (a == "--summary") {
      summary = value();
    } else if (a == "--run") {
      spec.run = value();
    } else if (a == "--n") {
      spec.n = parse_long(a, value());
    } else if (a == "--seed") {
      const long s = parse_long(a, value());
      if (s < 0) throw adrc::invalid_argument("--seed must be >= 0, got " + std::to_string(s));
      spec.seed = static_cast<std::uint64_t>(s);
    } else if (a == "--spread") {
      spec.spread = adrc::sim::ParameterSpread::all(parse_double(a, value()));
    } else if (a.rfind("--spread-", 0) == 0) {
      const std::string name = a.substr(9);
      int j = 0;
      while (j < 8 && name != adrc::sim::ParameterSpread::kNames[j]) ++j;
      if (j == 8)
        throw adrc::invalid_argument("unknown option '" + a + "': parameters are m1 m2 k1 k2 b1 b2 ka d");
      spec.spread.data()[j] = parse_double(a, value());
    } else if (a == "--model") {
      const std::string m = value();
      if (m == "continuous")
        spec.model = adrc::sim::MonteCarloModel::Continuous;
      else if (m == "sampled")
        spec.model = adrc::sim::MonteCarloModel::Sampled;
      else
        throw adrc::invalid_argument("--model must be continuous or sampled, got '" + m + "'");
    } else if (a == "--controller") {
      const std::string k = value();
      using adrc::sim::ControllerKind;
      bool found = false;
      for (ControllerKind c : {ControllerKind::PaperAdrc, ControllerKind::Ladrc, ControllerKind::Pid,
                               ControllerKind::BacklashInverse, ControllerKind::PlayInverse,
                               ControllerKind::LadrcPlayInverse})
        if (k == adrc::sim::to_string(c)) {
          spec.controller.kind = c;
          found = true;
        }
      if (!found)
        throw adrc::invalid_argument("--controller must be paper_adrc, ladrc, pid, backlash_inverse, play_inverse or ladrc_play_inverse, got '" + k + "'");
      controller_set = true;
    } else if (a == "--improved") {
      improved = true;
    } else if (a == "--lambda-e") {
      lambda_set = true;
      spec.lambda_e = parse_double(a, value());
    } else if (a == "--lambda-x") {
      lambda_set = true;
      spec.lambda_x = parse_double(a, value());
    } else if (a == "--width-ratio") {
      width_ratio = parse_double(a, value());
    } else if (a == "--kp1") {
      gains_set = true;
      spec.gains.kp1 = parse_double(a, value());
    } else if (a == "--kd1") {
      gains_set = true;
      spec.gains.kd1 = parse_double(a, value());
    } else if (a == "--kp2") {
      gains_set = true;
      spec.gains.kp2 = parse_double(a, value());
    } else if (a == "--kd2") {
      gains_set = true;
      spec.gains.kd2 = parse_double(a, value());
    } else if (a == "--t-final") {
      spec.t_final = parse_double(a, value());
    } else if (a == "--threads") {
      const long t = parse_long(a, value());
      if (t < 0 || t > 4096) throw adrc::invalid_argument("--threads must be in 0..4096, got " + std::to_string(t));
      threads = static_cast<unsigned>(t);
    } else if (a == "--shard") {
      shard = adrc::sim::Shard::parse(value());
    } else {
      throw adrc::invalid_argument("unknown option '" + a + "' (see --help)");
    }
  }
  if (out.empty()) throw adrc::invalid_argument("--out FILE.csv is required");
  {
    using adrc::sim::ControllerKind;
    const ControllerKind k = spec.controller.kind;
    if (gains_set && !adrc::sim::has_paper_cascade(k))
      throw adrc::invalid_argument(std::string("--kp1/--kd1/--kp2/--kd2 apply to paper_adrc, backlash_inverse and play_inverse, not to --controller ") +
                                   adrc::sim::to_string(k));
    const double u_limit = spec.model == adrc::sim::MonteCarloModel::Sampled ? spec.u_limit : 0.0;
    spec.controller = adrc::sim::rule_controller(k, adrc::PlantParameters<double>{}, u_limit);
    if (improved) {
      if (controller_set || gains_set || lambda_set)
        throw adrc::invalid_argument(
            "--improved sets the controller, kp1, kd1 and the super-twisting gains itself: drop --controller, "
            "--kp1/--kd1/--kp2/--kd2 and --lambda-e/--lambda-x");
      adrc::ObserverGains<double> observer;
      adrc::sim::apply_improved(spec.controller, spec.gains, observer);
      spec.lambda_e = observer.lambda_e;
      spec.lambda_x = observer.lambda_x;
      spec.encoder_layer = adrc::sim::kImprovedSetting.encoder_layer;
    }
    if (!std::isnan(width_ratio)) {
      if (improved) throw adrc::invalid_argument("--improved sets the width itself: drop --width-ratio");
      if (k == ControllerKind::BacklashInverse)
        spec.controller.inverse_width_ratio = width_ratio;
      else if (k == ControllerKind::PlayInverse || k == ControllerKind::LadrcPlayInverse)
        spec.controller.play_inverse.width_ratio = width_ratio;
      else
        throw adrc::invalid_argument(std::string("--width-ratio applies to backlash_inverse, play_inverse and ladrc_play_inverse, not to --controller ") +
                                     adrc::sim::to_string(k));
    }
  }
  if (summary.empty()) summary = default_summary(out);
  spec.validate();
  check_writable(out);
  check_writable(summary);

  const bool tty = ::isatty(STDERR_FILENO) != 0;
  const auto start = std::chrono::steady_clock::now();
  adrc::sim::MonteCarloProgress progress;
  if (tty)
    progress = [&](long done, long total) {
      const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const double rate = el > 0 ? double(done) / el : 0.0;
      const double eta = rate > 0 ? double(total - done) / rate : 0.0;
      std::fprintf(stderr, "\r  %ld/%ld runs  %.1f runs/s  ETA %.0f s   ", done, total, rate, eta);
      if (done == total) std::fprintf(stderr, "\n");
    };
  const auto results = adrc::sim::run_monte_carlo(spec, shard, threads, progress);
  adrc::sim::write_file_atomically(out, adrc::sim::monte_carlo_csv(spec, results));
  const auto s = adrc::sim::summarize(results);
  adrc::sim::write_file_atomically(summary, adrc::sim::summary_json(spec.spec_line(), s));
  if (shard.n > 1)
    std::printf("shard %ld/%ld: runs %ld..%ld\n", shard.k, shard.n, shard.begin(spec.n),
                shard.end(spec.n) - 1);
  print_summary(spec.spec_line(), s);
  return 0;
}

int merge_command(const std::vector<std::string>& args) {
  std::string out, summary;
  std::vector<std::string> inputs;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= args.size()) throw adrc::invalid_argument(a + " needs a value");
      return args[++i];
    };
    if (a == "--out")
      out = value();
    else if (a == "--summary")
      summary = value();
    else if (a.rfind("--", 0) == 0)
      throw adrc::invalid_argument("unknown option '" + a + "' (see --help)");
    else
      inputs.push_back(a);
  }
  if (out.empty()) throw adrc::invalid_argument("--out FILE.csv is required");
  if (inputs.empty()) throw adrc::invalid_argument("merge needs the shard files");
  if (summary.empty()) summary = default_summary(out);
  check_writable(out);
  check_writable(summary);
  const auto table = adrc::sim::merge_monte_carlo(inputs);
  const auto s = adrc::sim::summarize(table);
  adrc::sim::write_file_atomically(out, adrc::sim::table_csv(table));
  adrc::sim::write_file_atomically(summary, adrc::sim::summary_json(table.spec_line, s));
  print_summary(table.spec_line, s);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> all(argv + 1, argv + argc);
  try {
    if (all.empty()) {
      std::fputs(kUsage, stderr);
      return 2;
    }
    if (all[0] == "--help" || all[0] == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    const std::vector<std::string> rest(all.begin() + 1, all.end());
    for (const auto& a : rest)
      if (a == "--help" || a == "-h") {
        std::fputs(kUsage, stdout);
        return 0;
      }
    if (all[0] == "run") return run_command(rest);
    if (all[0] == "merge") return merge_command(rest);
    throw adrc::invalid_argument("unknown command '" + all[0] + "': expected run or merge");
  } catch (const adrc::invalid_argument& e) {
    std::fprintf(stderr, "adrc-montecarlo: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "adrc-montecarlo: error: %s\n", e.what());
    return 1;
  }
}
