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
#include "forward/presets.h"
#include "forward/rigid_sphere.h"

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

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  PresetTable(quick);
  if (quick) return 0;
  ConvergenceTable("Sphere in a spherical container, l = 0.5, p = 2 nodes per element: drag error",
                   capfit::SphericalContainerConvergence({4, 8, 16, 32, 64}, 2));
  ConvergenceTable("Sphere in a spherical container, l = 0.5, p = 3 nodes per element: drag error",
                   capfit::SphericalContainerConvergence({4, 8, 16, 32}, 3));
  ConvergenceTable("Free sphere a/R = 0.8 in the tube, sphere refined (wall h = 0.025): U error",
                   capfit::TubeSphereConvergence({4, 8, 16, 32}));
  ConvergenceTable("Free sphere a/R = 0.8 in the tube, wall refined (48 sphere elements): U error",
                   capfit::TubeWallConvergence({0.4, 0.2, 0.1, 0.05}));
  return 0;
}
