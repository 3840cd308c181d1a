// Cost of the tube boundary-integral building blocks at the standard preset (a/R = 0.8).
// Run: build/bench/bim_benchmark --benchmark_repetitions=3
#include <benchmark/benchmark.h>
#include <gsl/gsl_sf_ellint.h>

#include <string>

#include "forward/capsule.h"
#include "forward/elliptic.h"
#include "forward/presets.h"
#include "forward/rigid_sphere.h"
#include "forward/ring_kernel.h"

namespace capfit {
namespace {

RigidSphereOptions Standard() {
  RigidSphereOptions o;
  o.size = 0.8;
  ApplyPreset("standard", &o, nullptr);
  return o;
}

// One complete elliptic set, the fast evaluation against GSL's Carlson forms.
template <CompleteElliptic (*Evaluate)(double, double)>
void BM_Elliptic(benchmark::State& state) {
  double m = 0.3;
  for (auto _ : state) {
    benchmark::DoNotOptimize(Evaluate(m, 1.0 - m));
    m = m < 0.9 ? m + 1e-3 : 0.3;
  }
}
BENCHMARK_TEMPLATE(BM_Elliptic, EvaluateCompleteElliptic);
BENCHMARK_TEMPLATE(BM_Elliptic, EvaluateCompleteEllipticGsl);

void BM_RingStokeslet(benchmark::State& state) {
  Eigen::Vector2d field(0.1, 0.9), src(0.3, 0.5);
  for (auto _ : state) {
    benchmark::DoNotOptimize(RingStokeslet(field, src));
    src.x() += 1e-6;
  }
}
BENCHMARK(BM_RingStokeslet);

// The same kernel on a batch of 64 sources (the far samples of an assembly row), per source.
void BM_RingStokesletBatch(benchmark::State& state) {
  const Eigen::Vector2d field(0.1, 0.9);
  RingSources sources;
  sources.x = Eigen::ArrayXd::LinSpaced(64, -2.0, 2.0);
  sources.sigma = Eigen::ArrayXd::LinSpaced(64, 0.05, 0.7);
  sources.weight = Eigen::ArrayXd::Ones(64);
  RingStokeslets out;
  for (auto _ : state) {
    EvaluateRingStokeslets(field, sources, &out);
    benchmark::DoNotOptimize(out.xx.data());
  }
  state.SetItemsProcessed(state.iterations() * sources.x.size());
}
BENCHMARK(BM_RingStokesletBatch);

// Assembly of the container-container single layer (the block factored once per solve setup).
void BM_AssembleContainer(benchmark::State& state) {
  const RigidSphereOptions o = Standard();
  const TubeContainer c = MakeTubeContainer(-o.size, o.size, o.tube);
  const std::vector<Target> t = NodeTargets(c.boundary);
  for (auto _ : state) benchmark::DoNotOptimize(AssembleSingleLayer(t, c.boundary, o.quadrature));
  state.counters["unknowns"] = 2.0 * c.boundary.num_nodes();
}
BENCHMARK(BM_AssembleContainer)->Unit(benchmark::kMillisecond);

// Assembly plus LU factorisation of the bordered container system.
void BM_FactorContainer(benchmark::State& state) {
  const RigidSphereOptions o = Standard();
  const TubeContainer c = MakeTubeContainer(-o.size, o.size, o.tube);
  for (auto _ : state) ContainerSolver solver(c, o.quadrature);
}
BENCHMARK(BM_FactorContainer)->Unit(benchmark::kMillisecond);

// The object operator G through the factored container (what a capsule iteration will redo).
void BM_ObjectOperator(benchmark::State& state) {
  const RigidSphereOptions o = Standard();
  const ContainerSolver solver(MakeTubeContainer(-o.size, o.size, o.tube), o.quadrature);
  const Boundary sphere = MakeSphere(o.size, 0.0, o.sphere_elements, o.tube.nodes_per_element);
  for (auto _ : state) benchmark::DoNotOptimize(MakeObjectOperator(solver, sphere));
}
BENCHMARK(BM_ObjectOperator)->Unit(benchmark::kMillisecond);

// A whole rigid-sphere solve from scratch.
void BM_RigidSphereSolve(benchmark::State& state) {
  const RigidSphereOptions o = Standard();
  for (auto _ : state) benchmark::DoNotOptimize(SolveRigidSphereInTube(o));
}
BENCHMARK(BM_RigidSphereSolve)->Unit(benchmark::kMillisecond);

// The reference case: Sk C = 1, alpha = 2.5%, a/R = 0.8, eps = 0.06, standard preset,
// from the inflated sphere and from the steady shape at eps = 0.055.
CapsuleParameters ReferenceCapsule(double eps) {
  CapsuleParameters p;
  p.law = SkalakLaw{1.0};
  p.alpha = 0.025;
  p.size = 0.8;
  p.eps = eps;
  return p;
}

// The counters of a capsule solve: its iterations and operator evaluations, and each component's
// share of its wall time (forward/solve_cost.h), in percent.
void CountSolve(const CapsuleSolution& s, benchmark::State* state) {
  state->counters["iterations"] = s.iterations;
  state->counters["operator_evaluations"] = s.operator_evaluations;
  state->counters["sensitivity_evaluations"] = s.cost.sensitivity_evaluations;
  const double total = s.cost.Total();
  for (int c = 0; c < kSolveComponents; ++c)
    state->counters[std::string("%") + ToString(static_cast<SolveComponent>(c))] =
        100.0 * s.cost.seconds[c] / total;
}

void BM_CapsuleFromSphere(benchmark::State& state) {
  CapsuleSolverOptions o;
  ApplyPreset("standard", &o, nullptr);
  for (auto _ : state) {
    CapsuleSolver solver(o);
    CountSolve(solver.Solve(ReferenceCapsule(0.06)), &state);
  }
}
BENCHMARK(BM_CapsuleFromSphere)->Unit(benchmark::kSecond)->Iterations(1);

void BM_CapsuleFromNeighbour(benchmark::State& state) {
  CapsuleSolverOptions o;
  ApplyPreset("standard", &o, nullptr);
  CapsuleSolver solver(o);
  const CapsuleSolution start = solver.Solve(ReferenceCapsule(0.055));
  for (auto _ : state) {
    CountSolve(solver.Solve(ReferenceCapsule(0.06), start), &state);
  }
}
BENCHMARK(BM_CapsuleFromNeighbour)->Unit(benchmark::kSecond)->Iterations(3);

}  // namespace
}  // namespace capfit
