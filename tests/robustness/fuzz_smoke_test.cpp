// Smoke run of every fuzz target in the default test suite, with any compiler: the
// seed corpus (fuzz/corpus/<target>/) and a few thousand deterministic mutations of it (byte
// and bit flips, truncations, insertions of format keywords and hostile numbers, deletions,
// duplicated and swapped lines; std::mt19937_64 with a fixed seed) go through the same target
// bodies as the libFuzzer binaries (fuzz/targets.hpp). Each input must be accepted with every
// postcondition holding, or refused with a certgrasp::Error (not InternalError). Anything else
// fails the test and the input is saved to /tmp/certgrasp-fuzz-finding-<target>-<n> for
// reproduction (e.g. with the libFuzzer binary: build-fuzz/fuzz/fuzz_<target> FILE).
//
// Seeds named ok-* must be accepted. fuzz/corpus/regressions/<target>/ holds inputs found by
// fuzzing (each must no longer be a finding); tests/robustness/fuzz_regression_test.cpp has
// one named test per finding.
//
// CERTGRASP_FUZZ_SMOKE_SCALE=k multiplies the number of mutations (default 1), for longer
// deterministic runs without clang; scripts/fuzz.sh documents the libFuzzer runs.
// CERTGRASP_FUZZ_SMOKE_TRACE=1 keeps the current input in /tmp/certgrasp-fuzz-current-<target>
// (for crashes); CERTGRASP_FUZZ_REPLAY=TARGET:FILE replays one file (FuzzSmoke.Replay).

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "../../fuzz/targets.hpp"

namespace certgrasp {
namespace {

namespace fs = std::filesystem;
using fuzz::Outcome;

const fs::path kCorpus = fs::path(CERTGRASP_SOURCE_DIR) / "fuzz" / "corpus";

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Files of a directory, sorted by name (deterministic order).
std::vector<std::pair<std::string, std::string>> files_in(const fs::path& dir) {
  std::vector<std::pair<std::string, std::string>> out;
  if (!fs::is_directory(dir)) return out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file()) out.emplace_back(e.path().filename().string(), slurp(e.path()));
  std::sort(out.begin(), out.end());
  return out;
}

std::string printable(const std::string& s, std::size_t limit = 240) {
  std::string out;
  for (std::size_t i = 0; i < s.size() && i < limit; ++i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c == '\n') out += "\\n";
    else if (c == '\\') out += "\\\\";
    else if (c >= 32 && c < 127) out += static_cast<char>(c);
    else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    }
  }
  if (s.size() > limit) out += "...(" + std::to_string(s.size()) + " bytes)";
  return out;
}

std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return h;
}

const std::vector<std::string>& dictionary() {
  static const std::vector<std::string> d = {
      " ", "\n", "\r\n", "\t", std::string(1, '\0'), "-", "+", ".", "e", "E", "/", "#", "0", "1",
      "3", "-1", "2", "7", "00", "nan", "NaN", "-nan", "inf", "-inf", "Infinity", "1e308", "1e309",
      "-1e400", "1e-400", "1e-320", "1e300", "-1e300", "4.9e-324", "0x1p3", "4294967295",
      "4294967296", "2147483647", "2147483648", "-2147483649", "9223372036854775808",
      "99999999999999999999", "1/0", "3/7", "-0", "1e999999", "1e-999999",
      "OFF", "COFF", "4OFF", "NOFF", "STOFF", "BINARY", "v ", "f ", "vn ", "vt ", "o ", "g ",
      "usemtl x", "l 1 2", "facet normal 0 0 1", "vertex", "endfacet", "outer loop", "endloop",
      "solid", "endsolid", "ply", "format ascii 1.0", "format binary_little_endian 1.0",
      "format binary_big_endian 1.0", "element vertex ", "element face ", "element edge 1",
      "property float x", "property double nx", "property uchar red",
      "property list uchar int vertex_indices", "property list int int vertex_index",
      "property list uchar uint vertex_indices", "end_header", "comment ", "3 0 1 2", "4 0 1 2 3",
      "0 0 0", "1 0 0 0 0 0",
  };
  return d;
}

/// Deterministic structure-unaware mutations.
class Mutator {
public:
  explicit Mutator(std::uint64_t seed) : rng_(seed) {}

  std::uint64_t below(std::uint64_t n) { return n == 0 ? 0 : rng_() % n; }

  std::string mutate(std::string s) {
    const int rounds = 1 + static_cast<int>(below(4));
    for (int r = 0; r < rounds; ++r) s = once(std::move(s));
    if (s.size() > 1 << 16) s.resize(1 << 16);
    return s;
  }

private:
  std::size_t pos(const std::string& s) { return static_cast<std::size_t>(below(s.size() + 1)); }

  // [begin, end) of a random line.
  std::pair<std::size_t, std::size_t> line(const std::string& s) {
    std::size_t p = pos(s);
    std::size_t b = s.rfind('\n', p == 0 ? 0 : p - 1);
    b = (b == std::string::npos || p == 0) ? 0 : b + 1;
    std::size_t e = s.find('\n', p);
    e = e == std::string::npos ? s.size() : e + 1;
    return {b, std::max(b, e)};
  }

  std::string once(std::string s) {
    const auto& dict = dictionary();
    switch (below(11)) {
      case 0:  // flip one bit
        if (!s.empty()) s[pos(s) % s.size()] ^= static_cast<char>(1u << below(8));
        break;
      case 1:  // one byte := random byte
        if (!s.empty()) s[pos(s) % s.size()] = static_cast<char>(below(256));
        break;
      case 2: {  // delete a range
        const std::size_t p = pos(s);
        s.erase(p, static_cast<std::size_t>(below(16)) + 1);
        break;
      }
      case 3:  // insert a dictionary token
      case 4:
        s.insert(pos(s), dict[below(dict.size())]);
        break;
      case 5:  // truncate
        s.resize(pos(s));
        break;
      case 6: {  // duplicate a line
        auto [b, e] = line(s);
        s.insert(e, s.substr(b, e - b));
        break;
      }
      case 7: {  // replace a number (a digit run) by a dictionary token
        std::size_t p = pos(s);
        std::size_t b = s.find_first_of("0123456789", p);
        if (b == std::string::npos) b = s.find_first_of("0123456789");
        if (b == std::string::npos) break;
        std::size_t e = s.find_first_not_of("0123456789.eE+-", b);
        if (e == std::string::npos) e = s.size();
        s.replace(b, e - b, dict[below(dict.size())]);
        break;
      }
      case 8: {  // insert a few random bytes
        std::string r(static_cast<std::size_t>(below(8)) + 1, '\0');
        for (char& c : r) c = static_cast<char>(below(256));
        s.insert(pos(s), r);
        break;
      }
      case 9: {  // swap two lines
        auto [b1, e1] = line(s);
        const std::string l1 = s.substr(b1, e1 - b1);
        s.erase(b1, e1 - b1);
        s.insert(pos(s), l1);
        break;
      }
      default: {  // change a digit
        std::size_t b = s.find_first_of("0123456789", pos(s));
        if (b != std::string::npos) s[b] = static_cast<char>('0' + below(10));
        break;
      }
    }
    return s;
  }

  std::mt19937_64 rng_;
};

int scale() {
  const char* e = std::getenv("CERTGRASP_FUZZ_SMOKE_SCALE");
  const int k = e ? std::atoi(e) : 1;
  return k >= 1 ? k : 1;
}

struct Stats {
  int accepted = 0, rejected = 0, findings = 0;
  double slowest = 0;  // seconds
  std::string slowest_origin;
};

// One input taking longer than this is a finding (a hang, as libFuzzer's -timeout=20 in
// scripts/fuzz.sh; generous for sanitizer builds).
constexpr double kSlowInputSeconds = 30;

/// Runs one input; a finding is a test failure (the first few with their input).
void run_one(const fuzz::Target& t, const std::string& input, const std::string& origin, Stats& st) {
  // CERTGRASP_FUZZ_SMOKE_TRACE=1: every input is written first to
  // /tmp/certgrasp-fuzz-current-<target>, so a crash (which no test can catch) leaves it there,
  // and the slowest input (over 0.5 s) to /tmp/certgrasp-fuzz-slowest-<target>.
  static const bool trace = std::getenv("CERTGRASP_FUZZ_SMOKE_TRACE") != nullptr;
  if (trace) std::ofstream("/tmp/certgrasp-fuzz-current-" + std::string(t.name), std::ios::binary) << input;
  std::string message;
  const auto start = std::chrono::steady_clock::now();
  Outcome o = fuzz::run_guarded(t, reinterpret_cast<const std::uint8_t*>(input.data()), input.size(), &message);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (seconds > st.slowest) {  // with the trace: kept for inspection in /tmp/certgrasp-fuzz-slowest-<target>
    st.slowest = seconds;
    st.slowest_origin = origin;
    if (trace && seconds > 0.5)
      std::ofstream("/tmp/certgrasp-fuzz-slowest-" + std::string(t.name), std::ios::binary) << input;
  }
  if (seconds > kSlowInputSeconds && o != Outcome::finding) {
    o = Outcome::finding;
    message = "took " + std::to_string(seconds) + " s (a hang?)";
  }
  if (o == Outcome::accepted) ++st.accepted;
  if (o == Outcome::rejected) ++st.rejected;
  if (o != Outcome::finding) return;
  ++st.findings;
  if (st.findings > 5) return;
  const std::string saved = "/tmp/certgrasp-fuzz-finding-" + std::string(t.name) + "-" + std::to_string(st.findings);
  std::ofstream(saved, std::ios::binary) << input;
  ADD_FAILURE() << "fuzz target " << t.name << ", " << origin << ": " << message << "\n  input saved to "
                << saved << "\n  input: \"" << printable(input) << "\"";
}

/// Seeds, then `mutations` mutated inputs; returns the counts.
Stats smoke(const std::string& name, int mutations) {
  const fuzz::Target* t = fuzz::find_target(name);
  EXPECT_NE(t, nullptr) << name;
  Stats st;
  if (!t) return st;
  const auto seeds = files_in(kCorpus / name);
  EXPECT_FALSE(seeds.empty()) << "no seeds in " << (kCorpus / name);
  if (seeds.empty()) return st;
  for (const auto& [file, data] : seeds) {
    std::string message;
    const Outcome o = fuzz::run_guarded(*t, reinterpret_cast<const std::uint8_t*>(data.data()), data.size(), &message);
    if (file.rfind("ok-", 0) == 0)
      EXPECT_EQ(o, Outcome::accepted) << name << " seed " << file << " must be accepted: " << message;
    else
      EXPECT_NE(o, Outcome::finding) << name << " seed " << file << ": " << message;
  }
  Mutator m(0xC3A7'5EED'0000'0008ull ^ fnv1a(name));
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < mutations * scale(); ++i) {
    const auto& [file, data] = seeds[m.below(seeds.size())];
    std::string input = m.mutate(data);
    // Occasionally splice two seeds (the head of one, the tail of another).
    if (m.below(16) == 0) {
      const std::string& other = seeds[m.below(seeds.size())].second;
      input = input.substr(0, m.below(input.size() + 1)) + other.substr(m.below(other.size() + 1));
    }
    run_one(*t, input, "mutation " + std::to_string(i) + " of seed " + file, st);
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("[ fuzz     ] %-12s %6d inputs: %5d accepted, %5d refused, %d findings, %.2f s (slowest %.3f s: %s)\n",
              name.c_str(), mutations * scale(), st.accepted, st.rejected, st.findings, s, st.slowest,
              st.slowest_origin.c_str());
  // The mutations must reach both the accepting and the refusing paths.
  EXPECT_GT(st.accepted, 0) << name;
  EXPECT_GT(st.rejected, 0) << name;
  return st;
}

TEST(FuzzSmoke, WrenchFile) { EXPECT_EQ(smoke("wrench_file", 2000).findings, 0); }
TEST(FuzzSmoke, MeshOff) { EXPECT_EQ(smoke("mesh_off", 800).findings, 0); }
TEST(FuzzSmoke, MeshObj) { EXPECT_EQ(smoke("mesh_obj", 800).findings, 0); }
TEST(FuzzSmoke, MeshPly) { EXPECT_EQ(smoke("mesh_ply", 800).findings, 0); }
TEST(FuzzSmoke, MeshStl) { EXPECT_EQ(smoke("mesh_stl", 800).findings, 0); }
#if CERTGRASP_FUZZ_HAVE_POINT_CLOUD
TEST(FuzzSmoke, CloudXyz) { EXPECT_EQ(smoke("cloud_xyz", 800).findings, 0); }
TEST(FuzzSmoke, CloudPly) { EXPECT_EQ(smoke("cloud_ply", 800).findings, 0); }
#endif
TEST(FuzzSmoke, Rational) { EXPECT_EQ(smoke("rational", 3000).findings, 0); }

// Replays one file through one target: CERTGRASP_FUZZ_REPLAY=TARGET:FILE (skipped otherwise).
// For reproducing a finding without clang, e.g.
//   CERTGRASP_FUZZ_REPLAY=mesh_ply:/tmp/certgrasp-fuzz-finding-mesh_ply-1 \
//     build/tests/certgrasp_tests --gtest_filter=FuzzSmoke.Replay
TEST(FuzzSmoke, Replay) {
  const char* e = std::getenv("CERTGRASP_FUZZ_REPLAY");
  if (!e) GTEST_SKIP() << "set CERTGRASP_FUZZ_REPLAY=TARGET:FILE";
  const std::string spec = e;
  const auto colon = spec.find(':');
  ASSERT_NE(colon, std::string::npos) << spec;
  const fuzz::Target* t = fuzz::find_target(spec.substr(0, colon));
  ASSERT_NE(t, nullptr) << spec;
  const std::string input = slurp(spec.substr(colon + 1));
  Stats st;
  run_one(*t, input, "replay of " + spec.substr(colon + 1), st);
  std::printf("[ replay   ] %s: %s in %.3f s\n", t->name,
              st.accepted ? "accepted" : st.rejected ? "refused (clear error)" : "FINDING", st.slowest);
}

// Every input that fuzzing ever found (fuzz/corpus/regressions/<target>/NAME) is no longer a
// finding.
TEST(FuzzSmoke, RegressionCorpus) {
  const fs::path dir = kCorpus / "regressions";
  if (!fs::is_directory(dir)) GTEST_SKIP() << "no regressions recorded";
  for (const auto& e : fs::directory_iterator(dir)) {
    if (!e.is_directory()) continue;
    const fuzz::Target* t = fuzz::find_target(e.path().filename().string());
    ASSERT_NE(t, nullptr) << "regressions for an unknown target: " << e.path();
    for (const auto& [file, data] : files_in(e.path())) {
      std::string message;
      const Outcome o = fuzz::run_guarded(*t, reinterpret_cast<const std::uint8_t*>(data.data()), data.size(), &message);
      EXPECT_NE(o, Outcome::finding) << t->name << " regression " << file << ": " << message;
    }
  }
}

}  // namespace
}  // namespace certgrasp
