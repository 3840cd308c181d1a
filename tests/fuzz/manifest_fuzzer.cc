// libFuzzer target: the capsule manifest (capsule.toml, toml++ and the loader's keys and rules),
// parsed as the manifest of tests/data/capsules/good so that the profile files named exist. Beyond
// the sanitizers: every error names the manifest and a line inside it, and a manifest accepted
// without errors passes the cross-field rules on its own (CapsuleManifest::IsValid).
#include "data/manifest.h"
#include "tests/fuzz/fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text = capfit::fuzz::AsText(data, size);
  const std::string file = std::string(CAPFIT_FUZZ_FOLDER) + "/" + capfit::kManifestName;
  const capfit::ManifestResult r = capfit::ParseManifest(text, file);
  for (const capfit::ReadError& e : r.errors) capfit::fuzz::CheckError(e, file, text, true);
  if (r.ok) {
    std::string why;
    CAPFIT_FUZZ_REQUIRE(r.manifest.IsValid(&why));
    CAPFIT_FUZZ_REQUIRE(r.manifest.profiles.size() >= 1);
  }
  return 0;
}
