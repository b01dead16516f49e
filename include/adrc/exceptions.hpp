// adrc/exceptions.hpp — the library's exception family.
//
// Library code never prints or aborts. It throws one of:
//   adrc::invalid_argument  a parameter or input violates a documented constraint;
//                           the message names the field, the value and the constraint.
//   adrc::solver_error      a numerical integrator failed (see adrc/sim/cvode_integrator.hpp);
//                           carries the SUNDIALS function, its flag name and the time t [s].
//   adrc::io_error          an output file could not be written completely.
//   adrc::run_stopped       a run was stopped on request (a wall-time limit) before its
//                           horizon; carries the simulated time t [s] reached.
#pragma once

#include <cstdio>
#include <stdexcept>
#include <string>

namespace adrc {

class invalid_argument : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

class io_error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class solver_error : public std::runtime_error {
 public:
  solver_error(std::string function, std::string flag_name, double t, const std::string& detail = {})
      : std::runtime_error(function + " failed with " + flag_name + " at t = " + format_time(t) +
                           " s" + (detail.empty() ? std::string{} : ": " + detail)),
        function_(std::move(function)),
        flag_name_(std::move(flag_name)),
        detail_(detail),
        t_(t) {}

  const std::string& function() const noexcept { return function_; }
  const std::string& flag_name() const noexcept { return flag_name_; }
  double t() const noexcept { return t_; }
  const std::string& detail() const noexcept { return detail_; }

 private:
  static std::string format_time(double t) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.9g", t);
    return buf;
  }
  std::string function_;
  std::string flag_name_;
  std::string detail_;
  double t_;
};

class run_stopped : public std::runtime_error {
 public:
  run_stopped(const std::string& why, double t) : std::runtime_error(why), t_(t) {}
  double t() const noexcept { return t_; }

 private:
  double t_;
};

}  // namespace adrc
