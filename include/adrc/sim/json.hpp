// adrc/sim/json.hpp — a minimal JSON writer for the summary files (objects, arrays, numbers,
// strings, booleans). Numbers are written with 10 significant digits; a non-finite number is
// an error (adrc::io_error), since JSON cannot represent it.
#pragma once

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "adrc/exceptions.hpp"

namespace adrc::sim {

class JsonWriter {
 public:
  JsonWriter& begin_object() { return open('{'); }
  JsonWriter& end_object() { return close('}'); }
  JsonWriter& begin_array() { return open('['); }
  JsonWriter& end_array() { return close(']'); }
  JsonWriter& key(const std::string& k) {
    separator();
    string_literal(k);
    out_ += ": ";
    after_key_ = true;
    return *this;
  }
  JsonWriter& value(double v) {
    if (!std::isfinite(v)) throw io_error("JSON cannot hold the non-finite number at key '" + last_key() + "'");
    separator();
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.10g", v);
    out_ += buf;
    return *this;
  }
  JsonWriter& value(long v) {
    separator();
    out_ += std::to_string(v);
    return *this;
  }
  JsonWriter& value(int v) { return value(static_cast<long>(v)); }
  JsonWriter& value(unsigned long long v) {
    separator();
    out_ += std::to_string(v);
    return *this;
  }
  JsonWriter& value(unsigned long v) { return value(static_cast<unsigned long long>(v)); }
  JsonWriter& value(bool v) {
    separator();
    out_ += v ? "true" : "false";
    return *this;
  }
  JsonWriter& value(const std::string& v) {
    separator();
    string_literal(v);
    return *this;
  }
  JsonWriter& value(const char* v) { return value(std::string(v)); }
  /// JSON null (a value that was not computed, e.g. the band of a diverged run).
  JsonWriter& null() {
    separator();
    out_ += "null";
    return *this;
  }
  template <typename T>
  JsonWriter& field(const std::string& k, const T& v) {
    key(k);
    return value(v);
  }
  const std::string& str() const { return out_; }

 private:
  JsonWriter& open(char c) {
    separator();
    out_ += c;
    first_.push_back(true);
    return *this;
  }
  JsonWriter& close(char c) {
    first_.pop_back();
    out_ += '\n' + std::string(2 * first_.size(), ' ') + c;
    if (first_.empty()) out_ += '\n';
    return *this;
  }
  void separator() {
    if (after_key_) {
      after_key_ = false;
      return;
    }
    if (!first_.empty()) {
      if (!first_.back()) out_ += ',';
      first_.back() = false;
      out_ += '\n' + std::string(2 * first_.size(), ' ');
    }
  }
  void string_literal(const std::string& s) {
    out_ += '"';
    for (char ch : s) {
      if (ch == '"' || ch == '\\') {
        out_ += '\\';
        out_ += ch;
      } else if (static_cast<unsigned char>(ch) < 0x20) {
        char buf[8];
        std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned char>(ch));
        out_ += buf;
      } else {
        out_ += ch;
      }
    }
    out_ += '"';
    last_key_ = s;
  }
  std::string last_key() const { return last_key_; }

  std::string out_;
  std::vector<bool> first_;
  bool after_key_ = false;
  std::string last_key_;
};

}  // namespace adrc::sim
