// Prints the tables of docs/accuracy.md: for representative capsules, the error of each
// descriptor at each preset against a converged reference (N = 96, wall h = 0.025), the time of a
// solve from the inflated sphere and from a neighbouring eps (eps - 0.005), and whether the
// preset resolves the shape at all.
//
// With --methods, instead: the cost of Newton against the explicit reference (the paper's time
// integration to its steady criteria) on the same case, Newton converged both to the velocity
// residual the explicit run ends with (the same steady tolerance) and to its own default.
//
// Then the direct start from the sphere against the continuation alone.
//
// With --krylov: the matrix-free Newton steps against the measured full Jacobian on hard cases.
//
// Sample runs:
//   build/bench/capsule_accuracy            # full table (several minutes)
//   build/bench/capsule_accuracy --quick    # one case, fast preset: the CTest smoke run
//   build/bench/capsule_accuracy --methods  # Newton against explicit (a few minutes)
//   build/bench/capsule_accuracy --krylov   # matrix-free against measured Jacobian (3 min)
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "forward/capsule.h"
#include "forward/presets.h"

namespace {

using capfit::CapsuleParameters;
using capfit::CapsuleSolution;
using capfit::CapsuleSolver;
using capfit::CapsuleSolverOptions;

struct Case {
  const char* name;
  CapsuleParameters p;
};

CapsuleParameters Make(capfit::MembraneLaw law, double alpha, double size, double eps) {
  CapsuleParameters p;
  p.law = law;
  p.alpha = alpha;
  p.size = size;
  p.eps = eps;
  return p;
}

void PrintRow(const char* preset, const char* method, double tolerance, const CapsuleSolution& s,
              const CapsuleSolution& explicit_run) {
  std::printf("| %s | %s | %.1e | %s | %.1e | %d | %d | %.2f | %.6f | %.1e | %.0f |\n", preset,
              method, tolerance, capfit::ToString(s.status), s.residual, s.iterations,
              s.operator_evaluations, s.wall_seconds, s.Lx, std::abs(s.dp / explicit_run.dp - 1.0),
              static_cast<double>(explicit_run.operator_evaluations) / s.operator_evaluations);
}

// The direct probe from the sphere (CapsuleNewtonOptions::direct_iterations) against the
// continuation alone, standard preset. Every target is above continuation.initial_eps_step, so one
// continuation step reported means the probe was kept.
void DirectAgainstContinuation() {
  const Case cases[] = {
      {"Sk C=1, alpha 2.5%, a/R 0.8, eps 0.03", Make(capfit::SkalakLaw{1.0}, 0.025, 0.8, 0.03)},
      {"Sk C=1, alpha 2.5%, a/R 0.8, eps 0.06", Make(capfit::SkalakLaw{1.0}, 0.025, 0.8, 0.06)},
      {"Sk C=1, alpha 2.5%, a/R 0.8, eps 0.2", Make(capfit::SkalakLaw{1.0}, 0.025, 0.8, 0.2)},
      {"Sk C=1, alpha 10%, a/R 1.0, eps 0.1", Make(capfit::SkalakLaw{1.0}, 0.1, 1.0, 0.1)},
      {"ES A=3, alpha 2.5%, a/R 0.8, eps 0.05", Make(capfit::EvansSkalakLaw{3.0}, 0.025, 0.8, 0.05)},
      {"NH, alpha 3%, a/R 0.83, eps 0.24", Make(capfit::MooneyRivlinLaw{1.0}, 0.03, 0.83, 0.24)},
  };
  std::printf("\nThe direct start from the sphere against the continuation alone (standard preset)\n\n"
              "| case | status | probe | evaluations | without probe | s | without probe | "
              "max node difference, R |\n|---|---|---|---|---|---|---|---|\n");
  for (const Case& c : cases) {
    CapsuleSolverOptions o;
    capfit::ApplyPreset("standard", &o, nullptr);
    const CapsuleSolution with = CapsuleSolver(o).Solve(c.p);
    o.newton.direct_iterations = 0;
    const CapsuleSolution without = CapsuleSolver(o).Solve(c.p);
    char difference[32] = "-";
    const bool same_nodes = with.map.strength == without.map.strength &&
                            with.map.center == without.map.center &&
                            with.map.width == without.map.width;
    if (with.nodes.size() > 0 && with.nodes.cols() == without.nodes.cols() && same_nodes)
      std::snprintf(difference, sizeof difference, "%.1e",
                    (with.nodes - without.nodes).cwiseAbs().maxCoeff());
    std::printf("| %s | %s | %s | %d | %d | %.2f | %.2f | %s |\n", c.name,
                capfit::ToString(with.status), with.continuation_steps == 1 ? "kept" : "discarded",
                with.operator_evaluations, without.operator_evaluations, with.wall_seconds,
                without.wall_seconds, difference);
  }
}

// The Newton steps where the frozen-operator Jacobian converges slowly: matrix-free with the full
// Jacobian (GMRES, newton.krylov_from_intervals = 0) against the measured full Jacobian (the
// default at the presets' N), standard preset, on the hard cases (parachutes, unstressed
// and soft-area membranes).
void KrylovAgainstMeasured() {
  const Case cases[] = {
      {"Sk C=1, alpha 0, a/R 0.8, eps 0.012", Make(capfit::SkalakLaw{1.0}, 0.0, 0.8, 0.012)},
      {"Sk C=1, alpha 0, a/R 0.8, eps 0.6", Make(capfit::SkalakLaw{1.0}, 0.0, 0.8, 0.6)},
      {"Sk C=1, alpha 2.5%, a/R 0.8, eps 0.6", Make(capfit::SkalakLaw{1.0}, 0.025, 0.8, 0.6)},
      {"ES A=1, alpha 2.5%, a/R 0.8, eps 0.02",
       Make(capfit::EvansSkalakLaw{1.0}, 0.025, 0.8, 0.02)},
      {"ES A=1, alpha 2.5%, a/R 0.8, eps 0.05",
       Make(capfit::EvansSkalakLaw{1.0}, 0.025, 0.8, 0.05)},
      {"ES A=3, alpha 3%, a/R 0.83, eps 0.375",
       Make(capfit::EvansSkalakLaw{3.0}, 0.03, 0.83, 0.375)},
      {"Sk C=1, alpha 3%, a/R 0.83, eps 0.375", Make(capfit::SkalakLaw{1.0}, 0.03, 0.83, 0.375)},
  };
  std::printf(
      "\nMatrix-free full Jacobian (GMRES) against the measured one (standard preset)\n\n"
      "| case | status | N | s | evaluations (sensitivity) | measured: status | N | s | "
      "evaluations (sensitivity) | Lx difference |\n"
      "|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Case& c : cases) {
    CapsuleSolverOptions o;
    capfit::ApplyPreset("standard", &o, nullptr);
    const CapsuleSolution measured = CapsuleSolver(o).Solve(c.p);
    o.newton.krylov_from_intervals = 0;
    const CapsuleSolution krylov = CapsuleSolver(o).Solve(c.p);
    std::printf("| %s | %s | %d | %.1f | %d (%d) | %s | %d | %.1f | %d (%d) | %.1e |\n", c.name,
                capfit::ToString(krylov.status), krylov.membrane_intervals, krylov.wall_seconds,
                krylov.operator_evaluations, krylov.cost.sensitivity_evaluations,
                capfit::ToString(measured.status), measured.membrane_intervals,
                measured.wall_seconds, measured.operator_evaluations,
                measured.cost.sensitivity_evaluations, std::abs(krylov.Lx - measured.Lx));
  }
}

void NewtonAgainstExplicit() {
  const CapsuleParameters p = Make(capfit::SkalakLaw{1.0}, 0.025, 0.8, 0.03);
  std::printf("Sk C=1, alpha 2.5%%, a/R 0.8, eps 0.03, from the inflated sphere\n\n"
              "| preset | method | velocity tolerance | status | final residual | iterations | "
              "operator evaluations | s | Lx | dp vs explicit | explicit/newton evaluations |\n"
              "|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const char* preset : {"fast", "standard"}) {
    CapsuleSolverOptions o;
    capfit::ApplyPreset(preset, &o, nullptr);
    o.method = capfit::SteadyMethod::kExplicit;
    const CapsuleSolution e = CapsuleSolver(o).Solve(p);
    if (e.status != capfit::SolveStatus::kSteady) {
      std::printf("| %s | explicit | | %s | | | | | | | |\n", preset, e.message.c_str());
      continue;
    }
    PrintRow(preset, "explicit", e.residual, e, e);
    o.method = capfit::SteadyMethod::kNewton;
    for (double tolerance : {e.residual, o.newton.velocity_tolerance}) {
      CapsuleSolverOptions on = o;
      on.newton.velocity_tolerance = tolerance;
      PrintRow(preset, "newton", tolerance, CapsuleSolver(on).Solve(p), e);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::strcmp(argv[1], "--krylov") == 0) {
    KrylovAgainstMeasured();
    return 0;
  }
  if (argc > 1 && std::strcmp(argv[1], "--methods") == 0) {
    NewtonAgainstExplicit();
    DirectAgainstContinuation();
    return 0;
  }
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  std::vector<Case> cases = {
      {"Sk C=1, alpha 2.5%, a/R 0.8, eps 0.03 (slug)", Make(capfit::SkalakLaw{1.0}, 0.025, 0.8, 0.03)},
      {"Sk C=1, alpha 2.5%, a/R 0.8, eps 0.06 (parachute)", Make(capfit::SkalakLaw{1.0}, 0.025, 0.8, 0.06)},
      {"Sk C=1, alpha 2.5%, a/R 0.9, eps 0.03", Make(capfit::SkalakLaw{1.0}, 0.025, 0.9, 0.03)},
      {"NH, alpha 3%, a/R 0.83, eps 0.07", Make(capfit::MooneyRivlinLaw{1.0}, 0.03, 0.83, 0.07)},
  };
  if (quick) cases.resize(1);
  std::printf("| case | preset | N | status | Lx | err Lx | Cr | err Cr | err Lfr | err T1max | err dp | "
              "s from sphere | s from eps-0.005 |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Case& c : cases) {
    CapsuleSolution ref;
    if (!quick) {
      CapsuleSolverOptions o;
      o.resolution.membrane_intervals = 96;
      o.tube.wall_h = 0.025;
      o.tube.wall_h_max = 0.25;
      CapsuleSolver solver(o);
      ref = solver.Solve(c.p);
      std::printf("| %s | reference | 96 | %s | %.6f | | %.5f | | | | | %.1f | |\n", c.name,
                  capfit::ToString(ref.status), ref.Lx, ref.Cr, ref.wall_seconds);
    }
    for (const std::string& preset : capfit::PresetNames()) {
      if (quick && preset != "fast") continue;
      CapsuleSolverOptions o;
      capfit::ApplyPreset(preset, &o, nullptr);
      CapsuleSolver solver(o);
      CapsuleParameters near = c.p;
      near.eps -= 0.005;
      const CapsuleSolution start = solver.Solve(near);
      const CapsuleSolution s = solver.Solve(c.p);
      const CapsuleSolution warm = solver.Solve(c.p, start);
      auto err = [&](double v, double r) {
        return (quick || ref.status != capfit::SolveStatus::kSteady) ? 0.0 : std::abs(v - r);
      };
      if (s.status != capfit::SolveStatus::kSteady) {
        std::printf("| %s | %s | %d | %s | - | - | - | - | - | - | - | %.2f | %.2f |\n", c.name,
                    preset.c_str(), o.resolution.membrane_intervals, capfit::ToString(s.status),
                    s.wall_seconds, warm.wall_seconds);
        continue;
      }
      std::printf(
          "| %s | %s | %d | %s | %.6f | %.1e | %.5f | %.1e | %.1e | %.1e | %.1e | %.2f | %.2f |\n",
          c.name, preset.c_str(), o.resolution.membrane_intervals, capfit::ToString(s.status), s.Lx,
          err(s.Lx, ref.Lx), s.Cr, err(s.Cr, ref.Cr), err(s.Lfr, ref.Lfr), err(s.T1max, ref.T1max),
          err(s.dp, ref.dp) / (ref.dp > 0 ? ref.dp : 1.0), s.wall_seconds, warm.wall_seconds);
    }
  }
  return 0;
}
