// A fixed amount of DEM work for instruction counts (valgrind --tool=callgrind), which a shared
// machine's load does not disturb: restores a checkpoint of the default scene (the CLI's, e.g.
// `vibrocoat dem --shape biconvex --t-end 0.002 --skip 0 --checkpoint-interval 0`), advances it
// STEPS steps on one thread and prints the per-step detection stages and a hash of the final
// checkpoint (equal hashes: the same trajectory, bit for bit). STEPS 0 counts the restore alone.
//   valgrind --tool=callgrind build/release/bench/dem_steps biconvex CHECKPOINT 200
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "bench/discard_series.hpp"
#include "dem_lite/simulation.hpp"

int main(int argc, char** argv) {
  using namespace vibrocoat::dem;
  if (argc != 4) {
    std::fprintf(stderr, "usage: dem_steps sphere|biconvex CHECKPOINT STEPS\n");
    return 2;
  }
  DemConfig c;  // the CLI's defaults; t_end and skip are not part of the checkpoint's key
  c.shape = std::string(argv[1]) == "biconvex" ? TabletShape::Biconvex : TabletShape::Sphere;
  c.t_end = 100.0;
  c.skip = 0.0;
  c.threads = 1;
  vibrocoat::bench::DiscardSeries series;
  Simulation sim(c);
  sim.stream_series(&series);
  std::ifstream in(argv[2], std::ios::binary);
  std::stringstream buf;
  buf << in.rdbuf();
  sim.restore(buf.str());
  const long steps = std::atol(argv[3]);
  const StageCounts s0 = sim.world().stage_counts();
  sim.advance(steps);
  const StageCounts s = sim.world().stage_counts();
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a of the checkpoint
  for (const unsigned char ch : sim.checkpoint()) h = (h ^ ch) * 1099511628211ull;
  const double n = steps > 0 ? static_cast<double>(steps) : 1.0;
  std::printf("state hash %016llx; per step: cap-stage survivors %.1f, fine checks %.1f, "
              "reused %.1f, contacts %.1f\n",
              static_cast<unsigned long long>(h), double(s.cap - s0.cap) / n,
              double(s.fine - s0.fine) / n, double(s.reused - s0.reused) / n,
              double(s.contacts - s0.contacts) / n);
}
