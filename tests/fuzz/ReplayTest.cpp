// The fuzz targets in the normal build. Replay: every input under tests/fuzz/corpus/NAME
// and tests/fuzz/crashes/NAME (each crash libFuzzer ever found, kept once fixed) goes
// through the target again. Short run: a seeded mutation of the corpus — bit flips,
// byte edits, cut and repeated ranges, spliced tokens — a few hundred inputs a target,
// the same every run. A broken invariant aborts the test (FuzzTargets.h).

#include "FuzzTargets.h"

#include "tako/core/Rng.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <ostream>
#include <string>
#include <vector>

namespace tako::fuzz {

// gtest names a failing target by its name, not its bytes.
void PrintTo(const Target& t, std::ostream* os) { *os << t.name; }

namespace {

namespace fs = std::filesystem;

std::vector<std::vector<std::uint8_t>> readAll(const fs::path& dir) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_regular_file()) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  std::vector<std::vector<std::uint8_t>> out;
  for (const auto& f : files) {
    std::ifstream in(f, std::ios::binary);
    out.emplace_back(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  return out;
}

// The process's peak resident set (MB), from /proc/self/status (VmHWM).
double peakResidentMb() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  return 0.0;
}

fs::path fuzzDir() { return fs::path(TAKO_SOURCE_DIR) / "tests" / "fuzz"; }

// Under AddressSanitizer freed blocks stay resident in its quarantine (256 MB by default,
// ASAN_OPTIONS quarantine_size_mb), so the peak may exceed the bound by that much (the
// meshes corpus read 372 MB there); the inputs the bound is for need 643 MB or more.
#if defined(__SANITIZE_ADDRESS__)
constexpr double kSanitizerQuarantineMb = 256.0;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr double kSanitizerQuarantineMb = 256.0;
#else
constexpr double kSanitizerQuarantineMb = 0.0;
#endif
#else
constexpr double kSanitizerQuarantineMb = 0.0;
#endif

class FuzzTarget : public ::testing::TestWithParam<Target> {};

TEST_P(FuzzTarget, ReplaysTheCorpusAndEveryCrashFound) {
  const Target t = GetParam();
  const auto corpus = readAll(fuzzDir() / "corpus" / t.name);
  // A target without seeds would fuzz from nothing and replay nothing.
  ASSERT_GE(corpus.size(), 3u) << "tests/fuzz/corpus/" << t.name;
  for (const auto& input : corpus) EXPECT_EQ(t.run(input.data(), input.size()), 0);
  for (const auto& input : readAll(fuzzDir() / "crashes" / t.name)) EXPECT_EQ(t.run(input.data(), input.size()), 0);
  // Memory is a finding too: crashes/heightmap/oversized-9000x9000.png (79 KB) made the
  // heightmap loader allocate 800 MB before refusing it. Every input here is small and
  // declares (or is) a small image; 256 MB is far above what any of them needs (≈ 10 MB).
  EXPECT_LT(peakResidentMb(), 256.0 + kSanitizerQuarantineMb);
}

// Tokens a mutation splices in: the edges where loaders break (huge, tiny, negative,
// non-finite, wrong types, structure).
const char* const kTokens[] = {"1e308",
                               "-1e308",
                               "1e-320",
                               "0",
                               "-0",
                               "-1",
                               "NaN",
                               "Infinity",
                               "9223372036854775807",
                               "\"\"",
                               "null",
                               "true",
                               "[]",
                               "{}",
                               "[",
                               "{",
                               "}",
                               "]",
                               ",",
                               ":",
                               "\"",
                               "\\u0000",
                               "#bundle",
                               "/tako/device/state",
                               ",iffffffif",
                               "\x7f\x80\x00\x00",
                               "\x89PNG\r\n\x1a\n"};

std::vector<std::uint8_t> mutate(std::vector<std::uint8_t> in, const std::vector<std::vector<std::uint8_t>>& corpus,
                                 Rng& rng) {
  const auto edits = 1 + rng.below(8);
  for (std::uint64_t e = 0; e < edits; ++e) {
    const auto pos = in.empty() ? 0 : rng.below(in.size() + 1);
    switch (rng.below(6)) {
      case 0:  // flip a bit
        if (!in.empty()) in[std::min<std::size_t>(pos, in.size() - 1)] ^= static_cast<std::uint8_t>(1u << rng.below(8));
        break;
      case 1:  // set a byte
        if (!in.empty()) in[std::min<std::size_t>(pos, in.size() - 1)] = static_cast<std::uint8_t>(rng.below(256));
        break;
      case 2: {  // cut a range
        const auto n = std::min<std::size_t>(in.size() - std::min(pos, in.size()), rng.below(16) + 1);
        in.erase(in.begin() + static_cast<std::ptrdiff_t>(pos), in.begin() + static_cast<std::ptrdiff_t>(pos + n));
        break;
      }
      case 3: {  // repeat a range
        const auto n = std::min<std::size_t>(in.size() - std::min(pos, in.size()), rng.below(32) + 1);
        const std::vector<std::uint8_t> piece(in.begin() + static_cast<std::ptrdiff_t>(pos),
                                              in.begin() + static_cast<std::ptrdiff_t>(pos + n));
        in.insert(in.begin() + static_cast<std::ptrdiff_t>(pos), piece.begin(), piece.end());
        break;
      }
      case 4: {  // splice a token
        const std::string token = kTokens[rng.below(std::size(kTokens))];
        in.insert(in.begin() + static_cast<std::ptrdiff_t>(pos), token.begin(), token.end());
        break;
      }
      default: {  // splice a piece of another input
        const auto& other = corpus[rng.below(corpus.size())];
        if (other.empty()) break;
        const auto from = rng.below(other.size());
        const auto n = std::min<std::size_t>(other.size() - from, rng.below(64) + 1);
        in.insert(in.begin() + static_cast<std::ptrdiff_t>(pos), other.begin() + static_cast<std::ptrdiff_t>(from),
                  other.begin() + static_cast<std::ptrdiff_t>(from + n));
        break;
      }
    }
  }
  return in;
}

TEST_P(FuzzTarget, SurvivesAShortSeededMutationRun) {
  const Target t = GetParam();
  const auto corpus = readAll(fuzzDir() / "corpus" / t.name);
  ASSERT_FALSE(corpus.empty());
  Rng rng(0xF022);
  // 400 inputs a target keeps the run to seconds (the content target reads three loaders
  // and the coefficient tables per input); libFuzzer does the long runs.
  for (int i = 0; i < 400; ++i) {
    const auto input = mutate(corpus[rng.below(corpus.size())], corpus, rng);
    ASSERT_EQ(t.run(input.data(), input.size()), 0);
  }
}

INSTANTIATE_TEST_SUITE_P(Targets, FuzzTarget, ::testing::ValuesIn(targets().begin(), targets().end()),
                         [](const ::testing::TestParamInfo<Target>& p) { return std::string(p.param.name); });

}  // namespace
}  // namespace tako::fuzz
