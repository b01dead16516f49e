// Replays a libFuzzer corpus through a fuzz target's entry point, once per file, without
// libFuzzer: the committed corpus (tests/fuzz/corpus/<target>/, including the inputs of the bugs
// fuzzing found) becomes a ctest regression test, in every build and under the sanitizers.
//   usage: fuzz_<target>_replay CORPUS_DIR
// A target signals a broken property by aborting (abort, __builtin_trap, a sanitizer report), so
// the test fails on the first bad input, whose path is printed before it runs.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s CORPUS_DIR\n", argv[0]);
    return 2;
  }
  std::vector<std::filesystem::path> files;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(argv[1], ec))
    if (e.is_regular_file()) files.push_back(e.path());
  if (ec || files.empty()) {
    std::fprintf(stderr, "%s: no corpus files in '%s'\n", argv[0], argv[1]);
    return 2;
  }
  for (const auto& f : files) {
    std::ifstream in(f, std::ios::binary);
    const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::fprintf(stderr, "replay %s (%zu bytes)\n", f.string().c_str(), bytes.size());
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  }
  std::printf("%zu corpus files replayed without a failure\n", files.size());
  return 0;
}
