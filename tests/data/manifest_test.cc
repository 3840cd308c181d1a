#include "data/manifest.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

namespace capfit {
namespace {

const std::string kData = CAPFIT_TEST_DATA_DIR;
const std::string kManifests = kData + "/manifests/";

std::string Messages(const std::vector<ReadError>& errors) {
  std::string out;
  for (const ReadError& e : errors) out += e.ToString() + "\n";
  return out;
}

// Exactly one error, in `file` on `line`, containing `phrase`.
void ExpectOneError(const std::vector<ReadError>& errors, const std::string& file, int line,
                    const std::string& phrase) {
  ASSERT_EQ(errors.size(), 1u) << Messages(errors);
  EXPECT_EQ(errors[0].file, file);
  EXPECT_EQ(errors[0].line, line) << errors[0].ToString();
  EXPECT_NE(errors[0].what.find(phrase), std::string::npos) << errors[0].ToString();
}

void ExpectVariant(const std::string& name, int line, const std::string& phrase) {
  const ManifestResult r = LoadManifest(kManifests + name);
  EXPECT_FALSE(r.ok);
  ExpectOneError(r.errors, kManifests + name, line, phrase);
}

// A manifest written in the test, resolved against tests/data/manifests (where outline.csv is).
ManifestResult Parse(const std::string& text) {
  return ParseManifest(text, kManifests + "inline.toml");
}

const std::string kHead =
    "id = \"m\"\nunits = \"um\"\nflow_direction = \"+x\"\n[tube]\nR = 50\naxis = 0\n";
const std::string kProfile = "[[profile]]\nfile = \"outline.csv\"\noutline = \"full\"\n";

TEST(Manifest, Valid) {
  const ManifestResult r = LoadManifest(kManifests + "valid.toml");
  ASSERT_TRUE(r.ok) << Messages(r.errors);
  const CapsuleManifest& m = r.manifest;
  EXPECT_EQ(m.id, "m1");
  EXPECT_EQ(m.units, LengthUnit::kMicrometre);
  EXPECT_FALSE(m.image_y_down);  // the default for physical units
  EXPECT_EQ(m.flow_direction, -1);
  EXPECT_EQ(m.R, 50);
  EXPECT_EQ(m.axis, 0);
  EXPECT_DOUBLE_EQ(m.RadiusInMetres(), 50e-6);
  ASSERT_EQ(m.profiles.size(), 1u);
  EXPECT_EQ(m.profiles[0].outline, Outline::kHalf);
  EXPECT_EQ(m.profiles[0].format, ProfileFormat::kAuto);
  EXPECT_EQ(m.profiles[0].eps, 0.1);
  EXPECT_EQ(m.profiles[0].line, 9);
  EXPECT_EQ(m.profiles[0].path, kManifests + "outline.csv");
  std::string error;
  EXPECT_TRUE(m.IsValid(&error)) << error;
}

TEST(Manifest, MissingTube) {
  ExpectVariant("missing_tube.toml", 0, "tube: missing key: expected a [tube] table");
}
TEST(Manifest, ContradictoryFlowConditions) {
  ExpectVariant("eps_and_Q.toml", 9, "profile[1]: expected one flow condition, found eps and Q");
}
TEST(Manifest, WrongType) {
  ExpectVariant("wrong_type.toml", 12,
                "profile[1].eps: expected a positive capillary number, found a string");
}
TEST(Manifest, UnknownKeyIsAnError) {
  ExpectVariant("unknown_key.toml", 13, "profile[1].sigme: unknown key");
}
TEST(Manifest, MissingProfileFile) {
  ExpectVariant("missing_file.toml", 10, "profile[1].file: no such file");
}
TEST(Manifest, UnknownUnits) {
  ExpectVariant("bad_units.toml", 2, "units: expected one of 'px', 'um', 'mm', 'R', found 'cm'");
}
TEST(Manifest, TomlSyntaxError) { ExpectVariant("bad_syntax.toml", 12, "invalid TOML"); }
// Inputs on which the fuzzer found toml++ 3.3.0 misbehave where it is compiled with assertions or
// UBSan (docs/reliability.md): a table header with three brackets, and a non-ASCII character
// where toml++ looks for whitespace (an unquoted micro sign; U+FEFB where '=' belongs). The
// library capfit links reports each as a TOML error on its line.
TEST(Manifest, TomlFuzzerFindingsAreSyntaxErrors) {
  const std::string file = kManifests + "inline.toml";
  const std::string micro_sign = "\xC2\xB5", u_fefb = "\xEF\xBB\xBB";
  ExpectOneError(Parse(kHead + "[[[profile]]\nfile = \"outline.csv\"\n").errors, file, 7,
                 "invalid TOML");
  ExpectOneError(Parse("pixel_size = { value = 0.5, unit = " + micro_sign + "m }\n" + kHead).errors,
                 file, 1, "invalid TOML");
  ExpectOneError(Parse(kHead + "value" + u_fefb + "2,2\n").errors, file, 7, "invalid TOML");
}

TEST(Manifest, CaNeedsKsOverGs) {
  ExpectVariant("ca_without_ks.toml", 12, "profile[1].Ca: expected the capsule-level Ks_over_Gs");
}

TEST(Manifest, WallsGiveRadiusAndAxis) {
  const ManifestResult r =
      Parse("id = \"w\"\nunits = \"px\"\nflow_direction = \"+x\"\n[tube]\nwall_y = [220, 20]\n" +
            kProfile + "eps = 0.1\n");
  ASSERT_TRUE(r.ok) << Messages(r.errors);
  EXPECT_EQ(r.manifest.R, 100);
  EXPECT_EQ(r.manifest.axis, 120);
  EXPECT_TRUE(r.manifest.image_y_down);
  EXPECT_TRUE(std::isnan(r.manifest.RadiusInMetres()));  // px without pixel_size
}

TEST(Manifest, WallsAndRadiusContradict) {
  const ManifestResult r = Parse(
      "id = \"w\"\nunits = \"px\"\nflow_direction = \"+x\"\n[tube]\nR = 100\nwall_y = [220, 20]\n" +
      kProfile + "eps = 0.1\n");
  ExpectOneError(r.errors, kManifests + "inline.toml", 6,
                 "tube: expected either wall_y or R with axis, found both");
}

TEST(Manifest, BadWallsGiveOneError) {
  const std::string head = "id = \"w\"\nunits = \"px\"\nflow_direction = \"+x\"\n[tube]\n";
  ExpectOneError(Parse(head + "wall_y = [1, 2, 3]\n" + kProfile + "eps = 0.1\n").errors,
                 kManifests + "inline.toml", 5,
                 "tube.wall_y: expected the two walls' y, [y1, y2], found 3");
  ExpectOneError(Parse(head + "wall_y = [1, \"2\"]\n" + kProfile + "eps = 0.1\n").errors,
                 kManifests + "inline.toml", 5,
                 "tube.wall_y: expected numbers [y1, y2], found a string");
}

TEST(Manifest, FlowRateQuantitiesInSi) {
  const ManifestResult r = Parse(kHead + kProfile +
                                 "Q = { value = 6, unit = \"uL/min\" }\n"
                                 "mu = { value = 1.2, unit = \"mPa·s\" }\n");
  ASSERT_TRUE(r.ok) << Messages(r.errors);
  const ProfileEntry& p = r.manifest.profiles[0];
  EXPECT_DOUBLE_EQ(p.Q.si, 1e-10);
  EXPECT_DOUBLE_EQ(p.mu.si, 1.2e-3);
  EXPECT_EQ(p.Q.unit, "uL/min");
  ASSERT_EQ(p.FlowConditions().size(), 1u);
  EXPECT_EQ(p.FlowConditions()[0], FlowCondition::kFlowRate);
}

TEST(Manifest, FlowRateNeedsPhysicalLengths) {
  const ManifestResult r =
      Parse("id = \"m\"\nunits = \"px\"\nflow_direction = \"+x\"\n[tube]\nR = 50\naxis = 0\n" +
            kProfile + "Q = { value = 6, unit = \"uL/min\" }\nmu = { value = 1, unit = \"cP\" }\n");
  ExpectOneError(r.errors, kManifests + "inline.toml", 10, "profile[1].Q: a flow rate needs");
}

TEST(Manifest, UnknownFlowRateUnitAndMissingViscosity) {
  const ManifestResult r = Parse(kHead + kProfile + "Q = { value = 6, unit = \"gal/min\" }\n");
  ASSERT_EQ(r.errors.size(), 1u) << Messages(r.errors);  // Q is unusable: nothing else to say
  EXPECT_EQ(r.errors[0].line, 10);
  EXPECT_NE(r.errors[0].what.find("profile[1].Q.unit: expected one of m3/s"), std::string::npos);
  const ManifestResult no_mu = Parse(kHead + kProfile + "Q = { value = 6, unit = \"uL/s\" }\n");
  ExpectOneError(no_mu.errors, kManifests + "inline.toml", 7,
                 "profile[1].mu: expected both the flow rate Q and the viscosity mu");
}

TEST(Manifest, NanAndMissingKeys) {
  const ManifestResult r =
      Parse("units = \"R\"\n[tube]\nR = 1\naxis = nan\n" + kProfile + "eps = 0.1\n");
  EXPECT_EQ(Messages(r.errors),
            kManifests + "inline.toml: id: missing key: expected the capsule id (a string)\n" +
                kManifests +
                "inline.toml: flow_direction: missing key: expected one of '+x', '-x'\n" +
                kManifests +
                "inline.toml:4: tube.axis: expected the y of the tube axis (file units), "
                "found nan or inf\n");
}

TEST(Manifest, UnitsOfTubeRadiiNeedRadiusOne) {
  const ManifestResult r = Parse(
      "id = \"m\"\nunits = \"R\"\nflow_direction = \"+x\"\n[tube]\n"
      "R = 2\naxis = 0\n" +
      kProfile + "eps = 0.1\n");
  ExpectOneError(r.errors, kManifests + "inline.toml", 5, "tube.R: expected 1");
}

TEST(Manifest, PixelSizeOnlyWithPixels) {
  const ManifestResult r =
      Parse("pixel_size = { value = 1, unit = \"um\" }\n" + kHead + kProfile + "eps = 0.1\n");
  ExpectOneError(r.errors, kManifests + "inline.toml", 1,
                 "pixel_size: expected only with units = 'px'");
}

TEST(Manifest, NoProfiles) {
  ExpectOneError(Parse(kHead).errors, kManifests + "inline.toml", 0,
                 "profile: expected at least one [[profile]] table");
}

TEST(Manifest, ProfileMustBeArrayOfTables) {
  ExpectOneError(Parse("profile = 3\n" + kHead).errors, kManifests + "inline.toml", 1,
                 "profile: expected [[profile]] tables, found an integer");
}

TEST(Manifest, IsValidOnAHandMadeManifest) {
  CapsuleManifest m;
  m.id = "x";
  m.R = 1;
  m.axis = 0;
  ProfileEntry p;
  p.file = "a.csv";
  m.profiles.push_back(p);
  std::string error;
  EXPECT_FALSE(m.IsValid(&error));
  EXPECT_EQ(error,
            "profile[1]: expected a flow condition: eps, or Ca (with Ks_over_Gs), or Q with mu");
  m.profiles[0].eps = 0.05;
  EXPECT_TRUE(m.IsValid(&error)) << error;
}

TEST(Manifest, UnreadableManifestIsAnIoError) {
  const ManifestResult r = LoadManifest(kManifests + "no_such.toml");
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_TRUE(r.errors[0].io);
}

TEST(CapsuleFolder, GoodFolder) {
  const CapsuleFolder f = LoadCapsuleFolder(kData + "/capsules/good");
  ASSERT_TRUE(f.ok) << Messages(f.errors);
  EXPECT_EQ(f.manifest.id, "good-sample");
  EXPECT_EQ(f.manifest.R, 100);
  EXPECT_EQ(f.manifest.axis, 120);
  EXPECT_DOUBLE_EQ(f.manifest.RadiusInMetres(), 50e-6);
  EXPECT_EQ(f.manifest.Ks_over_Gs, 3.0);
  ASSERT_EQ(f.profiles.size(), 3u);
  EXPECT_EQ(f.profiles[0].format, ProfileFormat::kDelimited);
  EXPECT_EQ(f.profiles[1].format, ProfileFormat::kWpdJson);
  EXPECT_EQ(f.profiles[1].contours[0].points(1, 1), 62.5);
  EXPECT_EQ(f.profiles[2].contours[0].points.cols(), 8);
  EXPECT_EQ(f.manifest.profiles[2].Ca, 0.02);
}

TEST(CapsuleFolder, BadFolderCollectsErrorsPerFile) {
  const std::string dir = kData + "/capsules/bad/";
  const CapsuleFolder f = LoadCapsuleFolder(dir);
  EXPECT_FALSE(f.ok);
  ASSERT_EQ(f.errors.size(), 4u) << Messages(f.errors);
  EXPECT_EQ(f.errors[0].line, 14);
  EXPECT_NE(f.errors[0].what.find("profile[2]: expected one flow condition, found eps and Q"),
            std::string::npos);
  EXPECT_EQ(f.errors[1].line, 15);
  EXPECT_NE(f.errors[1].what.find("profile[2].file: no such file"), std::string::npos);
  EXPECT_EQ(f.errors[2].line, 18);
  EXPECT_NE(f.errors[2].what.find("profile[2].Q: a flow rate needs the tube radius in metres"),
            std::string::npos);
  EXPECT_EQ(f.errors[3].file, dir + "frame010.csv");
  EXPECT_EQ(f.errors[3].line, 3);
  EXPECT_NE(f.errors[3].what.find("expected two numbers (x, y) separated by ','"),
            std::string::npos);
  ASSERT_EQ(f.profiles.size(), 2u);
  EXPECT_FALSE(f.profiles[1].ok);  // not read: the manifest entry names no existing file
}

TEST(CapsuleFolder, MissingManifest) {
  const CapsuleFolder f = LoadCapsuleFolder(kData + "/profiles");
  ASSERT_EQ(f.errors.size(), 1u);
  EXPECT_TRUE(f.errors[0].io);
  EXPECT_NE(f.errors[0].file.find("capsule.toml"), std::string::npos);
}

TEST(Manifest, MutatedManifestNeverThrows) {
  std::ifstream in(kData + "/capsules/good/capsule.toml", std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::mt19937 rng(7);
  const std::string pieces[] = {"=", "[",           "]",  "\"", "nan", "{",
                                "}", "[[profile]]", "\n", "x",  "-1"};
  for (int trial = 0; trial < 400; ++trial) {
    std::string text = buffer.str();
    for (int edit = 0; edit < 1 + trial % 3; ++edit) {
      const std::size_t at = rng() % text.size();
      if (rng() % 2)
        text.insert(at, pieces[rng() % std::size(pieces)]);
      else
        text.erase(at, 1 + rng() % 6);
    }
    ManifestResult r;
    EXPECT_NO_THROW(r = ParseManifest(text, kData + "/capsules/good/capsule.toml"));
    EXPECT_EQ(r.ok, r.errors.empty());
    for (const ReadError& e : r.errors) EXPECT_FALSE(e.what.empty());
  }
}

}  // namespace
}  // namespace capfit
