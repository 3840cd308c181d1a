#include "forward/presets.h"

namespace capfit {

const std::vector<std::string>& PresetNames() {
  static const std::vector<std::string> names{"fast", "standard", "fine", "extra"};
  return names;
}

namespace {
struct Resolution {
  int sphere_elements;    // rigid sphere, uniform in polar angle
  int membrane_intervals; // capsule: N + 1 material nodes
  int max_membrane_intervals;  // where an under-resolved shape may be refined to
  double wall_h, wall_h_max;
  // The film at the wall (CapsuleResolutionOptions): wall elements of at most this many film
  // thicknesses, refined down to min_wall_h.
  double max_wall_to_film, min_wall_h;
  // CapsuleRouteOptions::bending, the stiffer-bending route's B (0: not tried). It costs a
  // failing solve at large N a minute or two (capsule.h), so fast does without it.
  double bending_route;
};

bool Lookup(const std::string& name, Resolution* r, std::string* error) {
  if (name == "fast") {
    *r = {8, 32, 48, 0.2, 0.6, 6.0, 0.1, 0.0};
  } else if (name == "standard") {
    *r = {16, 48, 160, 0.1, 0.5, 3.0, 0.025, 1e-3};
  } else if (name == "fine") {
    *r = {32, 64, 160, 0.05, 0.25, 2.0, 0.0125, 1e-3};
  } else if (name == "extra") {
    *r = {48, 96, 160, 0.05, 0.25, 2.0, 0.0125, 1e-3};
  } else {
    if (error) *error = "unknown preset '" + name + "' (expected fast, standard, fine or extra)";
    return false;
  }
  return true;
}
}  // namespace

bool ApplyPreset(const std::string& name, RigidSphereOptions* o, std::string* error) {
  Resolution r;
  if (!Lookup(name, &r, error)) return false;
  o->sphere_elements = r.sphere_elements;
  o->tube.wall_h = r.wall_h;
  o->tube.wall_h_max = r.wall_h_max;
  return true;
}

bool ApplyPreset(const std::string& name, CapsuleSolverOptions* o, std::string* error) {
  Resolution r;
  if (!Lookup(name, &r, error)) return false;
  o->resolution.membrane_intervals = r.membrane_intervals;
  o->resolution.max_membrane_intervals = r.max_membrane_intervals;
  o->resolution.max_wall_to_film = r.max_wall_to_film;
  o->resolution.min_wall_h = r.min_wall_h;
  o->tube.wall_h = r.wall_h;
  o->tube.wall_h_max = r.wall_h_max;
  o->routes.bending = r.bending_route;
  return true;
}

}  // namespace capfit
