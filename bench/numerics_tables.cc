// Prints the tables of docs/numerics.md: error and cost of each resolution preset for the free
// rigid sphere against a converged reference, and the mesh-convergence study with its observed
// orders. Every number in those tables comes from this program.
//
// Sample runs:
//   build/bench/numerics_tables            # full tables (about a minute)
//   build/bench/numerics_tables --quick    # one preset row, the CTest smoke run
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "forward/convergence.h"
#include "forward/membrane.h"
#include "forward/presets.h"
#include "forward/rigid_sphere.h"
#include "forward/validation.h"

namespace {

using capfit::RigidSphereOptions;
using capfit::RigidSphereResult;

RigidSphereResult Timed(const RigidSphereOptions& o, double* seconds) {
  const auto t0 = std::chrono::steady_clock::now();
  RigidSphereResult r = capfit::SolveRigidSphereInTube(o);
  *seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

void PresetTable(bool quick) {
  std::printf("| a/R | preset | unknowns | U/V | rel. error U | dp | rel. error dp | seconds |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  for (double size : quick ? std::vector<double>{0.5} : std::vector<double>{0.5, 0.8, 0.95}) {
    RigidSphereOptions ref;
    ref.size = size;
    ref.sphere_elements = 96;
    ref.tube.wall_h = 0.0125;
    ref.tube.wall_h_max = 0.1;
    double t = 0.0;
    const RigidSphereResult r_ref = quick ? RigidSphereResult{} : Timed(ref, &t);
    for (const std::string& name : capfit::PresetNames()) {
      if (quick && name != "fast") continue;
      RigidSphereOptions o;
      o.size = size;
      capfit::ApplyPreset(name, &o, nullptr);
      const RigidSphereResult r = Timed(o, &t);
      std::printf("| %.2f | %s | %d | %.10f | %.1e | %.8f | %.1e | %.3f |\n", size, name.c_str(),
                  r.unknowns, r.U, quick ? 0.0 : std::abs(r.U / r_ref.U - 1.0), r.dp,
                  quick ? 0.0 : std::abs(r.dp / r_ref.dp - 1.0), t);
    }
  }
}

RigidSphereResult Standard(double size) {
  RigidSphereOptions o;
  o.size = size;
  capfit::ApplyPreset("standard", &o, nullptr);
  return capfit::SolveRigidSphereInTube(o);
}

// The measured side of every row of the validation table (standard resolution).
void ValidationTable() {
  std::printf("| case | reference | measured |\n|---|---|---|\n");
  const capfit::UnboundedSphereCheck u = capfit::TranslatingSphereUnbounded(16, 3);
  std::printf("| sphere translating, unbounded | traction -3 mu U/(2a), drag 6 pi mu a U | "
              "traction rel. error %.1e, drag %.1e |\n", u.traction_error, u.drag_error);
  std::printf("| sphere in spherical container, l = 0.5 | Happel & Brenner K(l) = %.6f | "
              "rel. error %.1e |\n", capfit::HappelBrennerDragFactor(0.5),
              capfit::SphericalContainerDragError(0.5, 16, 3));
  const capfit::PoiseuilleCheck p = capfit::EmptyTubePoiseuille(capfit::TubeOptions{});
  std::printf("| empty tube, total flow | wall shear 4, dp/dx = -8 | shear rel. error %.1e, "
              "dp/dx %.8f, disc drop rel. error %.1e |\n", p.wall_shear_error, p.pressure_gradient,
              std::abs(p.disc_pressure_drop / (8.0 * p.tube_length) - 1.0));
  for (double l : {0.1, 0.2, 0.3}) {
    const double hs = 2.0 * (1 - 2 * l * l / 3 - 0.20217 * std::pow(l, 5)) /
                      (1 - 0.75857 * std::pow(l, 5));
    const RigidSphereResult r = Standard(l);
    std::printf("| free sphere l = %.1f | Haberman & Sayre U/V = %.6f | U/V = %.6f, rel. diff. "
                "%.1e; dp/(16 l^5) = %.6f |\n", l, hs, r.U, std::abs(r.U / hs - 1.0),
                r.dp / (16.0 * std::pow(l, 5)));
  }
  for (double l : {0.9, 0.95, 0.98}) {
    RigidSphereOptions o;
    o.size = l;
    o.sphere_elements = 48;
    o.tube.wall_h = 0.03;
    const RigidSphereResult r = capfit::SolveRigidSphereInTube(o);
    std::printf("| near-filling sphere l = %.2f (48 elements, wall h 0.03) | lubrication "
                "U/V -> 1 + (4/3)(1 - l) = %.6f | U/V = %.6f, ratio of excesses %.4f |\n",
                l, 1.0 + 4.0 / 3.0 * (1.0 - l), r.U, (r.U - 1.0) / (4.0 / 3.0 * (1.0 - l)));
  }
  for (double l : {0.3, 0.5, 0.8}) {
    const RigidSphereResult r = Standard(l);
    std::printf("| reciprocal identity, l = %.1f | dp (discs) = %.10f | (1/Q) int u_P . f dS = "
                "%.10f, rel. diff. %.1e |\n", l, r.dp, r.dp_reciprocal,
                std::abs(r.dp_reciprocal / r.dp - 1.0));
  }
  RigidSphereOptions o;
  o.size = 0.8;
  capfit::ApplyPreset("standard", &o, nullptr);
  o.tube.end_gap = 6.0;
  const RigidSphereResult far = capfit::SolveRigidSphereInTube(o);
  for (double gap : {3.0, 4.0}) {
    o.tube.end_gap = gap;
    const RigidSphereResult r = capfit::SolveRigidSphereInTube(o);
    std::printf("| truncation, l = 0.8, end gap %.0f R | end gap 6 R | U rel. diff. %.1e, dp "
                "rel. diff. %.1e |\n", gap, std::abs(r.U / far.U - 1.0),
                std::abs(r.dp / far.dp - 1.0));
  }
}

void ConvergenceTable(const char* title, const std::vector<capfit::ConvergencePoint>& pts) {
  const std::vector<double> orders = capfit::ObservedOrders(pts);
  std::printf("\n%s\n\n| h | unknowns | error | observed order |\n|---|---|---|---|\n", title);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (i == 0)
      std::printf("| %.4f | %d | %.3e | |\n", pts[i].h, pts[i].unknowns, pts[i].error);
    else
      std::printf("| %.4f | %d | %.3e | %.2f |\n", pts[i].h, pts[i].unknowns, pts[i].error,
                  orders[i - 1]);
  }
}

// Membrane load on the concave-rear shape x = 0.85 (cos t + 0.35 cos 2t), r = 0.85 sin t
// (a0 = 0.8, Sk C = 1, B = 0.01) against N = 256: spectral convergence with N.
void MembraneTable() {
  const auto shape = capfit::ConcaveRearNodes;
  const capfit::MembraneModel model{capfit::SkalakLaw{1.0}, 0.8, 0.01};
  const int n_ref = 256;
  const capfit::MeridianSpectral sp_ref(n_ref);
  capfit::MembraneState ref, s;
  capfit::ComputeMembraneState(shape(sp_ref), model, sp_ref, &ref, nullptr);
  std::printf("\n| N | max load error (nodes of N = 16) | seconds per state |\n|---|---|---|\n");
  for (int n : {16, 32, 64, 128}) {
    const capfit::MeridianSpectral sp(n);
    const auto t0 = std::chrono::steady_clock::now();
    const int reps = 20;
    for (int k = 0; k < reps; ++k) capfit::ComputeMembraneState(shape(sp), model, sp, &s, nullptr);
    const double sec =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / reps;
    double err = 0.0;
    for (int j = 0; j <= 16; ++j)
      err = std::max(err, (s.load.col(j * n / 16) - ref.load.col(j * n_ref / 16)).norm());
    std::printf("| %d | %.2e | %.1e |\n", n, err, sec);
  }
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  PresetTable(quick);
  if (quick) return 0;
  std::printf("\n");
  ValidationTable();
  ConvergenceTable("Sphere in a spherical container, l = 0.5, p = 2 nodes per element: drag error",
                   capfit::SphericalContainerConvergence({4, 8, 16, 32, 64}, 2));
  ConvergenceTable("Sphere in a spherical container, l = 0.5, p = 3 nodes per element: drag error",
                   capfit::SphericalContainerConvergence({4, 8, 16, 32}, 3));
  ConvergenceTable("Free sphere a/R = 0.8 in the tube, sphere refined (wall h = 0.025): U error",
                   capfit::TubeSphereConvergence({4, 8, 16, 32}));
  MembraneTable();
  ConvergenceTable("Free sphere a/R = 0.8 in the tube, wall refined (48 sphere elements): U error",
                   capfit::TubeWallConvergence({0.4, 0.2, 0.1, 0.05}));
  return 0;
}
