// tests/temp_dir.hpp — a fresh directory per use (mkdtemp), so that tests running in parallel
// or repeatedly never share or inherit files; removed by the destructor.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace adrc_test {

class TempDir {
 public:
  explicit TempDir(const std::string& stem) {
    std::string t = (std::filesystem::temp_directory_path() / (stem + ".XXXXXX")).string();
    if (!::mkdtemp(t.data())) throw std::runtime_error("mkdtemp failed for " + t);
    path_ = t;
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

}  // namespace adrc_test
