// Named resolution presets: every setting that trades time for accuracy, under one name. Their
// measured error and cost are in docs/numerics.md (bench/numerics_tables, the rigid sphere) and
// docs/accuracy.md (bench/capsule_accuracy, the capsule). `extra` starts at N = 96, for the
// sharpest parachute rims (eps = 0.6 at a/R = 0.8), which the others reach only by refining; fast
// refines up to N = 48, the others up to 160.
#ifndef CAPFIT_FORWARD_PRESETS_H_
#define CAPFIT_FORWARD_PRESETS_H_

#include <string>
#include <vector>

#include "forward/capsule.h"
#include "forward/rigid_sphere.h"

namespace capfit {

const std::vector<std::string>& PresetNames();  // fast, standard, fine, extra

// Sets the resolution fields of *options (and, for a capsule, whether the stiffer-bending route
// is tried: CapsuleRouteOptions::bending); false (with *error) for an unknown name.
bool ApplyPreset(const std::string& name, RigidSphereOptions* options, std::string* error);
bool ApplyPreset(const std::string& name, CapsuleSolverOptions* options, std::string* error);

}  // namespace capfit

#endif  // CAPFIT_FORWARD_PRESETS_H_
