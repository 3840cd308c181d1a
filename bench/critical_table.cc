// Computes the paper's table 1 grid (Sk, C = 1; a/R 0.8, 0.9, 1.0; alpha 0, 2.5, 5, 10%) of
// critical capillary numbers eps_c with capfit's own solver at the standard preset, as a
// markdown table with the reason for every cell that could not be computed (docs/accuracy.md).
// The published values are withheld from the reference copy on purpose: nothing is matched.
//
// Sample run: build/bench/critical_table
#include <cstdio>

#include "forward/critical.h"
#include "forward/presets.h"

int main() {
  std::printf("| a/R | alpha | eps_c | bracket | solves | seconds | note |\n|---|---|---|---|---|---|---|\n");
  for (double size : {0.8, 0.9, 1.0}) {
    for (double alpha : {0.0, 0.025, 0.05, 0.10}) {
      capfit::CapsuleSolverOptions o;
      capfit::ApplyPreset("standard", &o, nullptr);
      capfit::CapsuleParameters p;
      p.law = capfit::SkalakLaw{1.0};
      p.alpha = alpha;
      p.size = size;
      const capfit::CriticalResult r = capfit::FindCriticalCapillary(o, p);
      if (r.status == capfit::SolveStatus::kSteady) {
        std::printf("| %.1f | %.1f%% | %.4f | [%.5f, %.5f] | %d | %.1f | |\n", size, 100 * alpha,
                    r.eps_c, r.eps_lo, r.eps_hi, r.solves, r.wall_seconds);
      } else {
        std::printf("| %.1f | %.1f%% | not computed | | %d | %.1f | %s |\n", size, 100 * alpha,
                    r.solves, r.wall_seconds, r.message.c_str());
      }
      std::fflush(stdout);
    }
  }
  return 0;
}
