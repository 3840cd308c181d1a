// What the subcommands share: the capsule flags (SolveArgs) and their mapping onto the solver
// options and capsule parameters, list parsing, and error reporting under the subcommand's name.
#ifndef CAPFIT_APPS_COMMAND_ARGS_H_
#define CAPFIT_APPS_COMMAND_ARGS_H_

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "forward/capsule.h"

struct SolveArgs {
  std::string law = "sk";
  double C = 1.0, A = 3.0, psi = 0.0;
  double alpha = 0.0, size = 0.0, eps = 0.0, bending = 1e-5;
  std::string preset = "standard";
  std::string method = "newton";
  double end_gap = 4.0;
  int intervals = 0;    // > 0: the preset's membrane intervals N overridden
  double wall_h = 0.0;  // > 0: the preset's wall element length overridden
  bool json = false;
  std::string profile_out;
};

// The subcommand being run ("capfit sweep"), for error messages.
extern std::string g_command;

// Prints "g_command: what" on stderr; returns code.
int Fail(const std::string& what, int code);
// Writes content to path atomically (nothing when path is empty); kOk or kIoError.
int WriteOut(const std::string& path, const std::string& content);
// --wall-h in place of the preset's wall element length (the graded part grows from it). For a
// resolution study that wall is kept as given: a capsule's film check is off (no refinement).
void OverrideWallH(const SolveArgs& args, capfit::TubeOptions* tube,
                   capfit::CapsuleResolutionOptions* resolution = nullptr);
capfit::MembraneLaw MakeLaw(const SolveArgs& a);
// Maps the flags onto the solver options, validated.
bool SolverSetup(const SolveArgs& args, capfit::CapsuleSolverOptions* options, std::string* error);
// Maps the flags onto the solver options and the capsule parameters, both validated.
bool CapsuleSetup(const SolveArgs& args, double eps, capfit::CapsuleSolverOptions* options,
                  capfit::CapsuleParameters* p, std::string* error);
// "a,b,c" or "start:stop:step" (inclusive) -> values; false on a malformed list.
bool ParseList(const std::string& text, std::vector<double>* out);
// The capsule flags of solve, critical (laws: the --law choices).
void AddCapsuleOptions(CLI::App* cmd, SolveArgs& a, const std::vector<std::string>& laws);

#endif  // CAPFIT_APPS_COMMAND_ARGS_H_
