#include "forward/presets.h"

namespace capfit {

const std::vector<std::string>& PresetNames() {
  static const std::vector<std::string> names{"fast", "standard", "fine"};
  return names;
}

bool ApplyPreset(const std::string& name, RigidSphereOptions* o, std::string* error) {
  struct Resolution {
    int sphere_elements;
    double wall_h, wall_h_max;
  };
  Resolution r;
  if (name == "fast") {
    r = {8, 0.2, 0.6};
  } else if (name == "standard") {
    r = {16, 0.1, 0.5};
  } else if (name == "fine") {
    r = {32, 0.05, 0.25};
  } else {
    if (error) *error = "unknown preset '" + name + "' (expected fast, standard or fine)";
    return false;
  }
  o->sphere_elements = r.sphere_elements;
  o->tube.wall_h = r.wall_h;
  o->tube.wall_h_max = r.wall_h_max;
  return true;
}

}  // namespace capfit
