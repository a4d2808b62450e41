// Randomized property tests of the hostile-input contract: any scene file or command line ends
// in a result (exit 0) or in exit 2 with a message; never a crash, a sanitizer report (exit 1 or
// a signal), a hang, or an exit 2 without a message. Seeds are fixed for reproducible CI runs
// (VIBROCOAT_FUZZ_SEED picks another); the seed corpus is tests/app/corpus/.
#include <doctest/doctest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <unistd.h>

#include "params/input_error.hpp"
#include "app/schema_flags.hpp"
#include "tests/support/process.hpp"

namespace {

namespace fs = std::filesystem;
using vibrocoat::testing::run_vibrocoat;
using vibrocoat::testing::slurp;

std::uint64_t fuzz_seed() {
  const char* s = std::getenv("VIBROCOAT_FUZZ_SEED");
  return s ? std::strtoull(s, nullptr, 10) : 20261215;
}

fs::path corpus_dir() {
  const char* src = std::getenv("VIBROCOAT_SOURCE");
  REQUIRE_MESSAGE(src != nullptr, "VIBROCOAT_SOURCE is not set (run the test through ctest)");
  return fs::path(src) / "tests" / "app" / "corpus";
}

std::vector<std::string> corpus() {
  std::vector<std::string> out;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(corpus_dir())) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const auto& f : files) out.push_back(slurp(f));
  REQUIRE(out.size() >= 3);
  return out;
}

// Values a user (or an attacker) might type: out of range, wrong type, not a number, huge,
// tiny, quoted, multi-line, tables, TOML syntax errors.
const std::vector<std::string> kHostileValues{
    "nan", "-nan", "inf", "-inf", "+inf", "0", "-0", "-1", "1e400", "1e-400", "0x10", "1_000",
    "\"\"", "\"three\"", "\"inf\"", "\"nan\"", "\"1e999\"", "[]", "[1, \"a\"]", "{}", "{ a = 1 }",
    "true", "false", "1979-05-27", "\"\\u0000\"", "\"'; rm -rf /tmp/x; '\"", "\"$(touch pwned)\"",
    "'''\nmulti\n'''", "\"\"\"\n\"\"\"", "=", "", "[[x]]", "\"\xff\xfe\"", "9223372036854775808",
    "-9223372036854775809", "0.5", "1", "2", "100"};

/// One mutation of a TOML text: replace a value, duplicate or delete a line, or change bytes.
std::string mutate(std::string text, std::mt19937_64& rng) {
  auto pick = [&](size_t n) { return std::uniform_int_distribution<size_t>(0, n - 1)(rng); };
  std::vector<std::string> lines;
  for (size_t a = 0; a <= text.size();) {
    const size_t b = std::min(text.find('\n', a), text.size());
    lines.push_back(text.substr(a, b - a));
    a = b + 1;
  }
  const int rounds = 1 + static_cast<int>(pick(3));
  for (int k = 0; k < rounds && !lines.empty(); ++k) {
    std::string& line = lines[pick(lines.size())];
    switch (pick(5)) {
      case 0:
      case 1: {  // a hostile value for a key
        const auto eq = line.find('=');
        if (eq != std::string::npos) line = line.substr(0, eq + 1) + " " + kHostileValues[pick(kHostileValues.size())];
        break;
      }
      case 2: lines.push_back(line); break;  // a duplicate key
      case 3: line.clear(); break;
      default: {  // random bytes
        const int n = 1 + static_cast<int>(pick(4));
        for (int i = 0; i < n; ++i) {
          const char c = static_cast<char>(pick(256));
          if (line.empty() || pick(2)) line.insert(line.begin() + static_cast<long>(pick(line.size() + 1)), c);
          else line[pick(line.size())] = c;
        }
      }
    }
  }
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

/// The property: a result, or exit 2 with a one-line "vibrocoat: error: ..." message.
void check_outcome(const vibrocoat::testing::ProcessResult& r, const std::string& input) {
  CAPTURE(input);
  CAPTURE(r.err);
  CHECK_FALSE(r.timed_out);
  CHECK(r.signal == 0);
  CHECK((r.status == 0 || r.status == 2));
  if (r.status == 2) CHECK(r.err.find("error") != std::string::npos);
}

fs::path scratch() {
  fs::path d = fs::temp_directory_path() / ("vibrocoat_fuzz_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

}  // namespace

TEST_SUITE("app.fuzz") {
  TEST_CASE("the scene parser, in process: 3000 mutated scenes end in a ParamSet or an InputError "
            "naming file:line, never another exception") {
    using namespace vibrocoat::app;
    std::vector<ParamSpec> schema(6);
    schema[0] = {"kind", ParamKind::Text, "", "scene kind"};
    schema[1] = {"Fr", ParamKind::Real, "3", "Froude number", 0, 100, true, false};
    schema[2] = {"mu", ParamKind::RealOrInf, "inf", "friction", 0, 1e300};
    schema[3] = {"particles", ParamKind::Integer, "8", "tablets", 1, 1e7};
    schema[4] = {"mu_inf_impact", ParamKind::Choice, "stick", "rule", -1e300, 1e300, false, false, {"stick", "limit"}};
    schema[5] = {"no_plot", ParamKind::Flag, "", "no plot"};
    const auto seeds = corpus();
    std::mt19937_64 rng(fuzz_seed());
    const fs::path file = scratch() / "mutant.toml";
    long accepted = 0, rejected = 0;
    for (int i = 0; i < 3000; ++i) {
      const std::string text = mutate(seeds[i % seeds.size()], rng);
      std::ofstream(file, std::ios::binary | std::ios::trunc) << text;
      ParamSet p(schema);
      try {
        load_scene(p, file.string());
        ++accepted;
      } catch (const InputError& e) {
        ++rejected;
        CHECK_MESSAGE(std::string(e.what()).find(file.string()) != std::string::npos, e.what());
      } catch (const std::exception& e) {
        FAIL("not an InputError: " << e.what() << "\ninput:\n" << text);
      }
    }
    // Both outcomes occur, so the mutations neither always break nor never break the scene.
    CHECK(accepted > 0);
    CHECK(rejected > 0);
  }

  TEST_CASE("vibrocoat run on 40 mutated corpus scenes: exit 0 or exit 2 with a message, no crash, "
            "no hang") {
    const auto seeds = corpus();
    std::mt19937_64 rng(fuzz_seed() + 1);
    const fs::path dir = scratch();
    for (int i = 0; i < 40; ++i) {
      const std::string text = mutate(seeds[i % seeds.size()], rng);
      const fs::path file = dir / ("scene_" + std::to_string(i) + ".toml");
      std::ofstream(file, std::ios::binary | std::ios::trunc) << text;
      check_outcome(run_vibrocoat({"run", file.string(), "--out", (dir / "out").string()}, {}, 60),
                    text);
    }
    fs::remove_all(dir);
  }

  TEST_CASE("40 random command lines (real and unknown flags, hostile values): exit 0 or exit 2 "
            "with a message, no crash, no hang") {
    std::mt19937_64 rng(fuzz_seed() + 2);
    auto pick = [&](size_t n) { return std::uniform_int_distribution<size_t>(0, n - 1)(rng); };
    const fs::path dir = scratch();
    // Each command starts with the flags that keep a valid run short; the random part never
    // repeats them.
    const std::vector<std::vector<std::string>> heads{
        {"trajectory", "--t-end", "0.05", "--no-plot"},
        {"dem", "--particles", "8", "--settle", "0.002", "--t-end", "0.004", "--skip", "0",
         "--threads", "1", "--quiet", "--no-plot", "--snapshot-interval", "0"},
        {"nonsense"},
        {"run"},
        {},
    };
    const std::vector<std::string> flags{"--Fr", "--a-over-R", "--mu", "--mu-inf-impact", "--R",
                                         "--g", "--restitution", "--backend", "--rtol", "--dt",
                                         "--mu-wall", "--e-wall", "--wall", "--plates", "--seed",
                                         "--set", "--resume", "--lag", "--frobnicate", "-x", "--",
                                         "---", "-", "--out"};
    std::vector<std::string> values = kHostileValues;
    values.insert(values.end(), {"cvode", "analytic", "stick", "plates", "Fr=2", "=3", "-1e9"});
    for (int i = 0; i < 40; ++i) {
      std::vector<std::string> args = heads[pick(heads.size())];
      const int n = static_cast<int>(pick(4));
      for (int k = 0; k < n; ++k) {
        args.push_back(flags[pick(flags.size())]);
        if (pick(4)) args.push_back(values[pick(values.size())]);
      }
      args.insert(args.end(), {"--out", (dir / "out").string()});
      std::string line;
      for (const auto& a : args) line += "[" + a + "] ";
      check_outcome(run_vibrocoat(args, dir, 60), line);
    }
    fs::remove_all(dir);
  }
}
