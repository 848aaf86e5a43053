// A main() for a harness outside libFuzzer: runs LLVMFuzzerTestOneInput on
// every file given (a folder: each regular file in it, by name), times each,
// and fails when one takes longer than --max-seconds. Linked with the
// harness's own source, so the contract checks are the fuzzer's (a broken
// contract aborts). The test suite runs the seeds and findings with it,
// under a limit that only a hang reaches; scripts/fuzz.sh replays the
// fuzzer's corpus with it in a Release build at the fuzzers' 1 s limit: the
// instrumented fuzz build is 20-50x slower, so that limit is checked where a
// user runs the code.
//
//   replay_<harness> [--max-seconds S] FILE_OR_DIR...
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  double max_seconds = 1.0;
  std::vector<fs::path> files;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--max-seconds" && i + 1 < argc) {
      max_seconds = std::atof(argv[++i]);
      continue;
    }
    const fs::path p(a);
    if (fs::is_directory(p)) {
      std::vector<fs::path> in;
      for (const auto& e : fs::directory_iterator(p))
        if (e.is_regular_file()) in.push_back(e.path());
      std::sort(in.begin(), in.end());
      files.insert(files.end(), in.begin(), in.end());
    } else if (fs::is_regular_file(p)) {
      files.push_back(p);
    } else {
      std::fprintf(stderr, "replay: %s is not a file or folder\n", a.c_str());
      return 2;
    }
  }
  if (files.empty()) {
    std::fprintf(stderr, "replay: no inputs\n");
    return 2;
  }
  double slowest = 0.0;
  fs::path slowest_file;
  int over = 0;
  for (const fs::path& f : files) {
    std::ifstream in(f, std::ios::binary);
    const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto t0 = std::chrono::steady_clock::now();
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (s > slowest) {
      slowest = s;
      slowest_file = f;
    }
    if (s > max_seconds) {
      ++over;
      std::fprintf(stderr, "replay: %s took %.3f s (limit %.3g s)\n", f.c_str(), s, max_seconds);
    }
  }
  std::printf("replay: %zu inputs, slowest %.3f s (%s), %d over %.3g s\n", files.size(), slowest,
              slowest_file.c_str(), over, max_seconds);
  return over == 0 ? 0 : 1;
}
