// Peak memory of a long streamed run (release build; the ASan build's shadow memory is not the
// program's, so it skips).
#include <doctest/doctest.h>

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>
#include <unistd.h>

#include "tests/support/process.hpp"

namespace {

namespace fs = std::filesystem;
using vibrocoat::testing::run_vibrocoat;
using vibrocoat::testing::slurp;

bool sanitized() {
#if defined(__SANITIZE_ADDRESS__)
  return true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
  return true;
#endif
#endif
  return false;
}

}  // namespace

TEST_SUITE("app.memory") {
  TEST_CASE("a trajectory of t_end 2e4 s without dense output peaks under 64 MB resident "
            "(it held 1.0 GB when every event was kept)") {
    if (sanitized()) {
      MESSAGE("skipped: ASan's shadow memory is not the program's");
      return;
    }
    const fs::path out = fs::temp_directory_path() / ("vibrocoat_rss_" + std::to_string(::getpid()));
    fs::remove_all(out);
    const auto r = run_vibrocoat({"trajectory", "--Fr", "3", "--t-end", "2e4",
                                  "--samples-per-period", "0", "--no-plot", "--out", out.string()},
                                 {}, 900);
    REQUIRE(r.status == 0);
    CAPTURE(r.err);
    const auto summary = nlohmann::json::parse(slurp(out / "summary.json"));
    CHECK(summary["events"].get<long>() > 100000);
    CHECK(r.max_rss_kb > 0);
    CHECK(r.max_rss_kb < 64 * 1024);
    MESSAGE("peak RSS " << r.max_rss_kb << " kB for " << summary["events"].get<long>() << " events");
    fs::remove_all(out);
  }

}
