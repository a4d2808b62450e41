// Grid expansion, point numbering, shards and the sbatch script's quoting (sweep/grid.hpp,
// sweep/sbatch.hpp): pure functions, checked against hand-written expansions and a real shell.
#include <doctest/doctest.h>

#include <set>
#include <string>
#include <vector>

#include "params/input_error.hpp"
#include "params/tablet_keys.hpp"
#include "sweep/grid.hpp"
#include "sweep/sbatch.hpp"
#include "tests/support/process.hpp"

namespace {

using vibrocoat::params::InputError;
using vibrocoat::params::ParamSet;
namespace sw = vibrocoat::sweep;

ParamSet tablet_keys() { return ParamSet(vibrocoat::params::tablet_schema()); }

std::string error_of(const std::string& arg) {
  try {
    sw::parse_axis(arg, tablet_keys());
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_SUITE("sweep.grid") {
  TEST_CASE("a:b:step lists a, a + step, ... and includes b when whole steps land on it") {
    CHECK(sw::parse_axis("Fr=1:3:0.5", tablet_keys()).values ==
          std::vector<std::string>{"1", "1.5", "2", "2.5", "3"});
    // 0.01 + 2 * 0.01 is 0.030000000000000002 in binary: written with 12 digits it is 0.03.
    CHECK(sw::parse_axis("a_over_R=0.01:0.05:0.01", tablet_keys()).values ==
          std::vector<std::string>{"0.01", "0.02", "0.03", "0.04", "0.05"});
    CHECK(sw::parse_axis("psi0=0:1:0.3", tablet_keys()).values ==
          std::vector<std::string>{"0", "0.3", "0.6", "0.9"});
    CHECK(sw::parse_axis("Fr=4:2:-1", tablet_keys()).values ==
          std::vector<std::string>{"4", "3", "2"});
    CHECK(sw::parse_axis("Fr=2:2:1", tablet_keys()).values == std::vector<std::string>{"2"});
  }

  TEST_CASE("a list keeps its values as written, for any key type") {
    CHECK(sw::parse_axis("mu=0.2, 0.5,inf", tablet_keys()).values ==
          std::vector<std::string>{"0.2", "0.5", "inf"});
    CHECK(sw::parse_axis("backend=cvode,odeint", tablet_keys()).values ==
          std::vector<std::string>{"cvode", "odeint"});
  }

  TEST_CASE("every grid value is checked against its key's range: the error names --grid KEY, the value and the range") {
    const std::string e = error_of("Fr=0:3:1");  // Fr > 0: the range's first value is out
    CHECK(e.find("--grid Fr") != std::string::npos);
    CHECK(e.find("'0'") != std::string::npos);
    CHECK(e.find("0 < X <= 100") != std::string::npos);
    CHECK(error_of("a_over_R=0.1,0.6").find("'0.6'") != std::string::npos);
    CHECK(error_of("froude=1,2").find("unknown key 'froude'") != std::string::npos);
    CHECK(error_of("backend=cvode:odeint:1").find("numeric key") != std::string::npos);
    CHECK(error_of("Fr=1:3:0").find("step") != std::string::npos);
    CHECK(error_of("Fr=3:1:1").find("step") != std::string::npos);
    CHECK(error_of("Fr=1,,2").find("empty value") != std::string::npos);
    CHECK(error_of("Fr=nan,2").find("--grid Fr") != std::string::npos);
    CHECK(error_of("Fr").find("KEY=VALUES") != std::string::npos);
    CHECK(error_of("Fr=1:1e9:1e-3").find("at most") != std::string::npos);
    CHECK_THROWS_AS(sw::check_grid({{"Fr", {"1"}}, {"Fr", {"2"}}}), InputError);
  }

  TEST_CASE("points number the Cartesian product once each, the last axis varying fastest") {
    const sw::Grid g{{"Fr", {"1", "2", "3"}}, {"mu", {"0.2", "inf"}}, {"psi0", {"0", "0.1"}}};
    REQUIRE(sw::point_count(g) == 12);
    using KV = std::vector<std::pair<std::string, std::string>>;
    CHECK(sw::point_values(g, 0) == KV{{"Fr", "1"}, {"mu", "0.2"}, {"psi0", "0"}});
    CHECK(sw::point_values(g, 1) == KV{{"Fr", "1"}, {"mu", "0.2"}, {"psi0", "0.1"}});
    CHECK(sw::point_values(g, 2) == KV{{"Fr", "1"}, {"mu", "inf"}, {"psi0", "0"}});
    CHECK(sw::point_values(g, 11) == KV{{"Fr", "3"}, {"mu", "inf"}, {"psi0", "0.1"}});
    std::set<KV> seen;
    for (std::size_t k = 0; k < 12; ++k) seen.insert(sw::point_values(g, k));
    CHECK(seen.size() == 12);
    CHECK(sw::point_count({}) == 1);
  }

  TEST_CASE("shards partition the points: point k in shard k mod N, every point in exactly one") {
    for (std::size_t n : {1, 2, 3, 5, 7, 13}) {
      std::vector<int> hits(10, 0);
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t k : sw::shard_points(10, {i, n})) {
          CHECK(k % n == i);
          ++hits[k];
        }
      for (int h : hits) CHECK(h == 1);
    }
    CHECK(sw::shard_points(6, {1, 3}) == std::vector<std::size_t>{1, 4});
    CHECK(sw::shard_points(2, {4, 5}).empty());  // more shards than points: some have none
  }

  TEST_CASE("--shard I/N needs 0 <= I < N, and a Slurm array task's shard is ID - MIN of COUNT") {
    const auto s = sw::parse_shard("2/3");
    CHECK(s.index == 2);
    CHECK(s.count == 3);
    CHECK_THROWS_AS(sw::parse_shard("3/3"), InputError);
    CHECK_THROWS_AS(sw::parse_shard("-1/3"), InputError);
    CHECK_THROWS_AS(sw::parse_shard("1/0"), InputError);
    CHECK_THROWS_AS(sw::parse_shard("a/3"), InputError);
    CHECK_THROWS_AS(sw::parse_shard("2"), InputError);
    const auto t = sw::shard_from_slurm("5", "0", "6");
    REQUIRE(t);
    CHECK(t->index == 5);
    CHECK(t->count == 6);
    const auto u = sw::shard_from_slurm("7", "2", "6");  // --array=2-7
    REQUIRE(u);
    CHECK(u->index == 5);
    const auto v = sw::shard_from_slurm("3", nullptr, "4");  // MIN unset counts as 0
    REQUIRE(v);
    CHECK(v->index == 3);
    CHECK_FALSE(sw::shard_from_slurm(nullptr, nullptr, nullptr));
    CHECK_FALSE(sw::shard_from_slurm("3", "0", nullptr));
    CHECK_THROWS_AS(sw::shard_from_slurm("10", "0", "6"), InputError);  // --array=0-10:2
  }

  TEST_CASE("the sbatch script holds --array=0-(N-1) and its command reaches the program word for word through bash") {
    const std::vector<std::string> words{"/bin/printf", "[%s]", "it's", "a b", "$HOME", "`x`", "\\"};
    const std::string script = sw::sbatch_script({words, "/tmp/sweep_dir", 6, 2});
    CHECK(script.rfind("#!/bin/bash\n", 0) == 0);
    CHECK(script.find("\n#SBATCH --array=0-5\n") != std::string::npos);
    CHECK(script.find("\n#SBATCH --cpus-per-task=2\n") != std::string::npos);
    CHECK(script.find("\n#SBATCH --chdir=/tmp/sweep_dir\n") != std::string::npos);
    const auto exec_at = script.find("\nexec ");
    REQUIRE(exec_at != std::string::npos);
    const std::string command = script.substr(exec_at + 6, script.find('\n', exec_at + 1) - exec_at - 6);
    vibrocoat::testing::Process sh({"/bin/bash", "-c", command});
    const auto r = sh.wait(10);
    CHECK(r.status == 0);
    CHECK(r.out == "[it's][a b][$HOME][`x`][\\]");
    CHECK_THROWS_AS(sw::sbatch_script({words, "/tmp/a dir", 6, 1}), InputError);
  }
}
