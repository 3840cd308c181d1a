// The same parameters must get the same verdict whichever path reached them (issue 20,
// docs/accuracy.md "Verdicts by path"). For a sample of points it solves each three ways, as
// capfit's users reach them:
//   sphere: a fresh solver, CapsuleSolver::Solve(p) (capfit solve);
//   sweep:  one solver continued up the branch's eps grid, each solve warm started from the last
//           steady one, the cold fallback on (capfit sweep);
//   fit:    a solver with the cold fallback off (as inverse/fit.cc sets it), warm started from
//           the steady shape at a neighbouring point, alpha + 0.005 and the law parameter x 1.05
//           (a fit's step), solved from the sphere first;
// and writes a Markdown table: each path's outcome (steady, fold, or the typed failure), the
// largest difference in Lx and Cr between the steady ones, and how the paths' verdicts (steady,
// fold, or none for a typed failure) compare: agree, differ (one path's verdict is another's
// failure) or contradict (steady by one path, a fold by another; the exit code is then 1).
//
//   build/bench/verdict_paths [--preset P] [--jobs J] [--quick]
// The sample: Sk C 1, MR Psi 0, ES A 3 and NH; alpha 0.005 and 0.04; a/R 0.75 and 0.9; eps
// 0.03 and 0.2 (32 points, 16 branches on the eps grid 0.002, 0.01, 0.03, 0.1, 0.2). --quick:
// one branch (Sk, alpha 0.04, a/R 0.9) up to eps 0.03, the CTest smoke run.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <string>
#include <thread>
#include <type_traits>
#include <variant>
#include <vector>

#include "forward/capsule.h"
#include "forward/presets.h"

namespace {

using capfit::CapsuleParameters;
using capfit::CapsuleSolution;
using capfit::CapsuleSolver;
using capfit::CapsuleSolverOptions;
using capfit::SolveStatus;

// The verdict a solution states: steady, a located fold, or none (a typed failure).
enum class Verdict { kSteady, kFold, kNone };
Verdict VerdictOf(const CapsuleSolution& s) {
  return s.status == SolveStatus::kSteady          ? Verdict::kSteady
         : s.status == SolveStatus::kNoSteadyState ? Verdict::kFold
                                                   : Verdict::kNone;
}

std::string Outcome(const CapsuleSolution& s) {
  if (s.status == SolveStatus::kSteady) return "steady";
  if (s.status == SolveStatus::kNoSteadyState) return "fold";
  return capfit::ToString(s.failure);
}

// The fit's neighbour: alpha + 0.005, the law parameter x 1.05 (Psi towards 1 by 0.05).
CapsuleParameters Neighbour(CapsuleParameters p) {
  p.alpha += 0.005;
  p.law = std::visit(
      [](auto law) -> capfit::MembraneLaw {
        if constexpr (std::is_same_v<decltype(law), capfit::SkalakLaw>)
          return capfit::SkalakLaw{1.05 * law.C};
        else if constexpr (std::is_same_v<decltype(law), capfit::EvansSkalakLaw>)
          return capfit::EvansSkalakLaw{1.05 * law.A};
        else
          return capfit::MooneyRivlinLaw{std::min(1.0, law.psi + 0.05)};
      },
      p.law);
  return p;
}

struct Branch {
  CapsuleParameters p;             // eps unset
  std::vector<std::string> lines;  // table rows, one per sampled eps
  int steady_all = 0, contradictions = 0, differ = 0, points = 0, no_verdict = 0;
};

void RunBranch(const CapsuleSolverOptions& options, const std::vector<double>& grid,
               const std::vector<double>& sampled, Branch* b) {
  CapsuleSolver sweep(options);
  CapsuleSolution previous;
  for (double eps : grid) {
    CapsuleParameters p = b->p;
    p.eps = eps;
    CapsuleSolution by_sweep = sweep.Solve(p, previous);
    if (by_sweep.status == SolveStatus::kSteady) previous = by_sweep;
    if (std::find(sampled.begin(), sampled.end(), eps) == sampled.end()) continue;
    CapsuleSolver fresh(options);
    const CapsuleSolution by_sphere = fresh.Solve(p);
    CapsuleSolverOptions fit_options = options;
    fit_options.routes.cold_fallback = false;
    CapsuleSolver fit(fit_options);
    CapsuleParameters q = Neighbour(p);
    const CapsuleSolution at_q = fit.Solve(q);
    const CapsuleSolution by_fit = at_q.status == SolveStatus::kSteady ? fit.Solve(p, at_q) : at_q;
    const std::string fit_outcome =
        at_q.status == SolveStatus::kSteady ? Outcome(by_fit) : "(neighbour " + Outcome(at_q) + ")";
    const CapsuleSolution* all[] = {&by_sphere, &by_sweep, &by_fit};
    double dLx = 0.0, dCr = 0.0;
    int steady = 0, folds = 0;
    for (const CapsuleSolution* s : all) {
      steady += s->status == SolveStatus::kSteady;
      folds += s->status == SolveStatus::kNoSteadyState;
    }
    for (const CapsuleSolution* s : all)
      for (const CapsuleSolution* t : all)
        if (s->status == SolveStatus::kSteady && t->status == SolveStatus::kSteady) {
          dLx = std::max(dLx, std::abs(s->Lx - t->Lx));
          dCr = std::max(dCr, std::abs(s->Cr - t->Cr));
        }
    // The fit path's verdict: none when its neighbour has no steady shape (the fit fails there).
    const Verdict fit_verdict =
        at_q.status == SolveStatus::kSteady ? VerdictOf(by_fit) : Verdict::kNone;
    const bool agree =
        VerdictOf(by_sphere) == VerdictOf(by_sweep) && VerdictOf(by_sweep) == fit_verdict;
    const bool contradiction = steady > 0 && folds > 0;
    ++b->points;
    b->steady_all += steady == 3;
    b->contradictions += contradiction;
    b->differ += !agree && !contradiction;
    b->no_verdict += agree && fit_verdict == Verdict::kNone;
    char dl[32] = "", dc[32] = "";
    if (steady >= 2) {
      std::snprintf(dl, sizeof dl, "%.1e", dLx);
      std::snprintf(dc, sizeof dc, "%.1e", dCr);
    }
    char line[512];
    std::snprintf(
        line, sizeof line,
        "| %s | %.3g%% | %.2f | %g | %s | %s | %s | %s | %s | %s | %.1f / %.1f / %.1f |",
        capfit::LawLabel(p.law).c_str(), 100 * p.alpha, p.size, eps, Outcome(by_sphere).c_str(),
        Outcome(by_sweep).c_str(), fit_outcome.c_str(), dl, dc,
        contradiction ? "**contradiction**"
        : agree       ? "agree"
                      : "differ",
        by_sphere.wall_seconds, by_sweep.wall_seconds,
        at_q.wall_seconds + (at_q.status == SolveStatus::kSteady ? by_fit.wall_seconds : 0.0));
    b->lines.push_back(line);
    std::fprintf(stderr, "%s\n", line);  // progress (one fprintf: whole lines)
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::string preset = "standard";
  int jobs = 2;
  bool quick = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--preset") && i + 1 < argc)
      preset = argv[++i];
    else if (!std::strcmp(argv[i], "--jobs") && i + 1 < argc)
      jobs = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--quick"))
      quick = true;
    else {
      std::fprintf(stderr, "usage: verdict_paths [--preset P] [--jobs J] [--quick]\n");
      return 2;
    }
  }
  CapsuleSolverOptions options;
  std::string error;
  if (!capfit::ApplyPreset(preset, &options, &error)) {
    std::fprintf(stderr, "verdict_paths: %s\n", error.c_str());
    return 2;
  }
  std::vector<double> grid{0.002, 0.01, 0.03, 0.1, 0.2};
  std::vector<double> sampled{0.03, 0.2};
  std::vector<Branch> branches;
  const std::vector<capfit::MembraneLaw> laws{capfit::SkalakLaw{1.0}, capfit::MooneyRivlinLaw{0.0},
                                              capfit::EvansSkalakLaw{3.0},
                                              capfit::MooneyRivlinLaw{1.0}};
  for (const capfit::MembraneLaw& law : laws)
    for (double alpha : {0.005, 0.04})
      for (double size : {0.75, 0.9}) {
        Branch b;
        b.p.law = law;
        b.p.alpha = alpha;
        b.p.size = size;
        branches.push_back(b);
      }
  if (quick) {
    branches = {branches[3]};  // Sk, alpha 0.04, a/R 0.9
    grid = {0.002, 0.01, 0.03};
    sampled = {0.03};
  }
  const auto t0 = std::chrono::steady_clock::now();
  std::atomic<size_t> next{0};
  std::vector<std::thread> pool;
  for (int t = 0; t < jobs; ++t)
    pool.emplace_back([&] {
      for (size_t k = next++; k < branches.size(); k = next++)
        RunBranch(options, grid, sampled, &branches[k]);
    });
  for (std::thread& t : pool) t.join();
  std::printf(
      "| law | alpha | a/R | eps | sphere | sweep | fit | max dLx | max dCr | paths | s (sphere / "
      "sweep / fit) |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
  int points = 0, steady_all = 0, contradictions = 0, differ = 0, no_verdict = 0;
  for (const Branch& b : branches) {
    for (const std::string& line : b.lines) std::printf("%s\n", line.c_str());
    points += b.points;
    steady_all += b.steady_all;
    contradictions += b.contradictions;
    differ += b.differ;
    no_verdict += b.no_verdict;
  }
  std::printf(
      "\n%d points, preset %s: %d steady by every path, %d with no verdict by any path, %d where "
      "one path's verdict is another's failure, %d contradictions (steady by one path, a fold by "
      "another); %.0f s.\n",
      points, preset.c_str(), steady_all, no_verdict, differ, contradictions,
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return contradictions > 0 ? 1 : 0;
}
