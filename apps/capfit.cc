// capfit: steady capsules in a tube, and the inverse analysis of their profiles.
//
// Sample runs:
//   capfit solve --law rigid --size 0.8 --json
//   capfit solve --law rigid --size 0.5 --preset fine --profile-out sphere.csv
//
// Description:
//   solve   one forward solve; prints the result (JSON with --json), exit code says how it went.
//
// Exit codes: 0 success, 2 invalid command line or parameter, 3 solver did not converge,
// 4 output file could not be written.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>

#include "data/atomic_file.h"
#include "data/result_io.h"
#include "data/units.h"
#include "forward/presets.h"
#include "forward/rigid_sphere.h"

namespace {

enum ExitCode { kOk = 0, kUsage = 2, kNotConverged = 3, kIoError = 4 };

struct SolveArgs {
  std::string law = "rigid";
  double size = 0.0;
  std::string preset = "standard";
  double end_gap = 4.0;
  bool json = false;
  std::string profile_out;
};

int RunSolve(const SolveArgs& args) {
  capfit::RigidSphereOptions options;
  options.size = args.size;
  options.tube.end_gap = args.end_gap;
  std::string error;
  if (!capfit::ApplyPreset(args.preset, &options, &error) || !options.IsValid(&error)) {
    std::cerr << "capfit solve: " << error << "\n";
    return kUsage;
  }
  const auto start = std::chrono::steady_clock::now();
  const capfit::RigidSphereResult r = capfit::SolveRigidSphereInTube(options);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (args.json) {
    nlohmann::json j = capfit::ToJson(r);
    j["size"] = args.size;
    j["preset"] = args.preset;
    j["wall_seconds"] = seconds;
    std::cout << j.dump(2) << "\n";
  } else if (r.status == capfit::SolveStatus::kSteady) {
    std::printf("status %s\nU/V    %.10f\ndp     %.10f  (reciprocal identity: %.10f)\n",
                capfit::ToString(r.status), r.U, r.dp, r.dp_reciprocal);
    std::printf("units: %s\n", capfit::kUnitsNote);
  } else {
    std::printf("status %s: %s\n", capfit::ToString(r.status), r.message.c_str());
  }
  if (r.status != capfit::SolveStatus::kSteady) return kNotConverged;
  if (!args.profile_out.empty() &&
      !capfit::WriteFileAtomically(args.profile_out, capfit::RigidSphereTractionCsv(r), &error)) {
    std::cerr << "capfit solve: " << error << "\n";
    return kIoError;
  }
  return kOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"capfit: steady capsules in a tube and the inverse analysis of their profiles"};
  app.require_subcommand(1);

  SolveArgs solve;
  CLI::App* cmd = app.add_subcommand("solve", "One forward solve of an object in the tube");
  cmd->add_option("--law", solve.law, "Membrane law (this version: rigid)")
      ->check(CLI::IsMember({"rigid"}));
  cmd->add_option("--size", solve.size, "a/R, the (inflated) radius over the tube radius")
      ->required();
  cmd->add_option("--preset", solve.preset, "Resolution preset: fast, standard, fine")
      ->check(CLI::IsMember(capfit::PresetNames()));
  cmd->add_option("--end-gap", solve.end_gap, "Tube length beyond the object on each side, in R");
  cmd->add_flag("--json", solve.json, "Print one JSON object");
  cmd->add_option("--profile-out", solve.profile_out, "Write the nodes and tractions as CSV");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kOk : kUsage;
  }
  if (cmd->parsed()) return RunSolve(solve);
  return kUsage;
}
