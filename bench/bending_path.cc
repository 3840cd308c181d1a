// Continuation in the bending modulus B at a fixed eps (docs/model.md, "Known limitations"). A
// compressed rim is a bending boundary layer of width about sqrt(B/|T1|): with a larger B the
// nodes resolve it, and the branch is steady at flow strengths where the paper's B = 1e-5 stalls.
// This follows that steady shape as B is lowered at the same eps, to tell whether it reaches the
// target B (a steady state there, on the branch of the stiffer membrane) or ends first.
//
// The capsule is solved from the sphere at --from, then B is multiplied by --factor, each solve
// warm started from the last steady one (CapsuleSolver::Solve(p, start), the cold fallback off,
// so that a step that fails is not replaced by a solve from the sphere). A failed step is tried
// again with the square root of the factor, until the step is below 0.5% (factor 0.995): the path
// has ended there. Where it ends at a fold in B, the growth rate (max_growth_rate, V/R) of the
// last steady shapes tends to zero; the table shows it with the spectral tail score, so that a
// path that ends on unresolved shapes is told apart.
//
//   build/bench/bending_path --eps E [--psi X | --A X | --C X] [--alpha A] [--size S]
//                            [--from B0] [--to B1] [--factor F] [--intervals N] [--preset P]
// Defaults: MR Psi 0, alpha 3%, a/R 0.83 (the paper's section 5), B from 1e-3 to 1e-5, factor
// 0.5, the preset's intervals and refinement (--intervals N: N only, no refinement). Writes a
// Markdown table; exit 0 when the path reaches --to, 3 when it ends before, 2 on bad flags.
// --quick: Sk C = 1, alpha 3%, a/R 0.83, eps 0.1, B from 1e-4 to 2.5e-5 at N = 32 (smoke run).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "forward/capsule.h"
#include "forward/presets.h"

namespace {

using capfit::CapsuleParameters;
using capfit::CapsuleSolution;
using capfit::SolveStatus;

void Row(const CapsuleSolution& s, double seconds) {
  const capfit::ShapeEvidence& e = s.last_shape;
  const bool steady = s.status == SolveStatus::kSteady;
  std::printf(
      "| %.4g | %s | %d | %s | %s | %.3g | %.3g | %.3f | %.1f | %.1f |\n", s.parameters.bending,
      steady ? "steady" : capfit::ToString(s.failure), steady ? s.membrane_intervals : e.intervals,
      steady ? std::to_string(s.Lx).c_str() : "", steady ? std::to_string(s.Cr).c_str() : "",
      s.max_growth_rate, e.tail_score, e.min_T1, e.max_C1, seconds);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  CapsuleParameters p;
  p.law = capfit::MooneyRivlinLaw{0.0};
  p.alpha = 0.03;
  p.size = 0.83;
  p.eps = -1.0;
  double from = 1e-3, to = 1e-5, factor = 0.5;
  int intervals = 0;
  std::string preset = "standard";
  for (int i = 1; i < argc; ++i) {
    const bool has_value = i + 1 < argc;
    auto value = [&] { return std::atof(argv[++i]); };
    if (!std::strcmp(argv[i], "--quick")) {
      p.law = capfit::SkalakLaw{1.0};
      p.eps = 0.1;
      from = 1e-4;
      to = 2.5e-5;
      intervals = 32;
    } else if (!std::strcmp(argv[i], "--eps") && has_value) {
      p.eps = value();
    } else if (!std::strcmp(argv[i], "--psi") && has_value) {
      p.law = capfit::MooneyRivlinLaw{value()};
    } else if (!std::strcmp(argv[i], "--A") && has_value) {
      p.law = capfit::EvansSkalakLaw{value()};
    } else if (!std::strcmp(argv[i], "--C") && has_value) {
      p.law = capfit::SkalakLaw{value()};
    } else if (!std::strcmp(argv[i], "--alpha") && has_value) {
      p.alpha = value();
    } else if (!std::strcmp(argv[i], "--size") && has_value) {
      p.size = value();
    } else if (!std::strcmp(argv[i], "--from") && has_value) {
      from = value();
    } else if (!std::strcmp(argv[i], "--to") && has_value) {
      to = value();
    } else if (!std::strcmp(argv[i], "--factor") && has_value) {
      factor = value();
    } else if (!std::strcmp(argv[i], "--intervals") && has_value) {
      intervals = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--preset") && has_value) {
      preset = argv[++i];
    } else {
      std::fprintf(stderr, "bending_path: unknown or incomplete flag %s\n", argv[i]);
      return 2;
    }
  }
  capfit::CapsuleSolverOptions options;
  std::string error;
  if (!capfit::ApplyPreset(preset, &options, &error)) {
    std::fprintf(stderr, "bending_path: %s\n", error.c_str());
    return 2;
  }
  options.routes.cold_fallback = false;
  if (intervals > 0) {
    options.resolution.membrane_intervals = intervals;
    options.resolution.max_membrane_intervals = 0;
  }
  p.bending = from;
  if (!(p.eps > 0.0) || !(to > 0.0) || !(to < from) || !(factor > 0.0 && factor < 1.0) ||
      !p.IsValid(&error) || !options.IsValid(&error)) {
    std::fprintf(stderr, "bending_path: need --eps > 0, 0 < --to < --from, 0 < --factor < 1%s%s\n",
                 error.empty() ? "" : ": ", error.c_str());
    return 2;
  }

  std::printf("%s, alpha %.3g, a/R %.3g, eps %.4g, preset %s: B from %.3g towards %.3g\n\n",
              capfit::LawLabel(p.law).c_str(), p.alpha, p.size, p.eps, preset.c_str(), from, to);
  std::printf(
      "| B | outcome | N | Lx | Cr | growth rate (V/R) | tail score | min T1 | max C1 | s |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  capfit::CapsuleSolver solver(options);
  const auto t0 = std::chrono::steady_clock::now();
  auto seconds = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  CapsuleSolution last = solver.Solve(p);
  Row(last, seconds());
  if (last.status != SolveStatus::kSteady) return 3;
  constexpr double kSmallestStep = 0.995;
  while (last.parameters.bending > to * (1.0 + 1e-12)) {
    CapsuleParameters q = p;
    q.bending = std::max(to, last.parameters.bending * factor);
    const CapsuleSolution s = solver.Solve(q, last);
    Row(s, seconds());
    if (s.status == SolveStatus::kSteady) {
      last = s;
    } else if ((factor = std::sqrt(factor)) > kSmallestStep) {
      std::printf("\nThe path ended at B = %.4g (growth rate %.3g V/R there).\n",
                  last.parameters.bending, last.max_growth_rate);
      return 3;
    }
  }
  std::printf("\nThe path reached B = %.4g.\n", last.parameters.bending);
  return 0;
}
