#include "data/profile_reader.h"

#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <sstream>
#include <string>

namespace capfit {
namespace {

const std::string kDir = CAPFIT_TEST_DATA_DIR "/profiles/";

ProfileReadResult Read(const std::string& name, ProfileFormat format = ProfileFormat::kAuto) {
  ProfileReadOptions options;
  options.format = format;
  return ReadProfile(kDir + name, options);
}

// The k-th point (0-based) of the only contour, with its source line.
void ExpectPoint(const ProfileReadResult& r, int k, double x, double y, int line,
                 std::size_t contour = 0) {
  ASSERT_TRUE(r.ok) << r.error.ToString();
  ASSERT_LT(contour, r.contours.size());
  const RawContour& c = r.contours[contour];
  ASSERT_LT(k, c.points.cols());
  EXPECT_DOUBLE_EQ(c.points(0, k), x);
  EXPECT_DOUBLE_EQ(c.points(1, k), y);
  EXPECT_EQ(c.lines[k], line);
}

void ExpectError(const ProfileReadResult& r, const std::string& file, int line,
                 const std::string& phrase) {
  ASSERT_FALSE(r.ok);
  EXPECT_TRUE(r.contours.empty());
  EXPECT_EQ(r.error.file, kDir + file);
  EXPECT_EQ(r.error.line, line) << r.error.ToString();
  EXPECT_NE(r.error.what.find(phrase), std::string::npos) << r.error.ToString();
}

TEST(ProfileReader, BomAndCrlfWithHeader) {
  const ProfileReadResult r = Read("bom_crlf.csv");
  EXPECT_EQ(r.format, ProfileFormat::kDelimited);
  ExpectPoint(r, 2, 12.5, 22.75, 4);
  EXPECT_EQ(r.contours[0].points.cols(), 4);
  EXPECT_EQ(r.contours[0].name, "bom_crlf");
}

TEST(ProfileReader, SemicolonWithDecimalComma) {
  const ProfileReadResult r = Read("semicolon_decimal_comma.csv");
  ExpectPoint(r, 2, 2.125, -0.35, 4);
  EXPECT_NE(r.layout.find("decimal comma"), std::string::npos) << r.layout;
}

TEST(ProfileReader, DecimalCommaOnlyWithSemicolons) {
  // With ',' separators "1,5,2,5" is four fields, not two numbers.
  const ProfileReadResult r = ParseProfile("1,5,2,5\n1,6,2,6\n1,7,2,7\n", "comma.csv");
  ASSERT_FALSE(r.ok);
  EXPECT_EQ(r.error.line, 1);
  EXPECT_NE(r.error.what.find("expected a header row naming the X and Y columns"),
            std::string::npos)
      << r.error.ToString();
}

TEST(ProfileReader, PandasIndexColumn) {
  const ProfileReadResult r = Read("pandas_index.csv");
  ExpectPoint(r, 2, 2.0, 3.25, 4);
  EXPECT_NE(r.layout.find("fields 2 and 3"), std::string::npos) << r.layout;
}

TEST(ProfileReader, IndexColumnWithoutHeaderMustCount) {
  ExpectPoint(ParseProfile("1,10,20\n2,11,21\n3,12,22\n", "i.csv"), 2, 12, 22, 3);
  const ProfileReadResult r = ParseProfile("1,10,20\n2,11,21\n7,12,22\n", "i.csv");
  ASSERT_FALSE(r.ok);
  EXPECT_EQ(r.error.line, 3);
  EXPECT_NE(r.error.what.find("index column counting up by 1"), std::string::npos);
}

TEST(ProfileReader, ImageJXYCoordinates) {
  const ProfileReadResult r = Read("imagej_xy.txt");
  ExpectPoint(r, 2, 315, 143, 3);
  EXPECT_EQ(r.contours[0].points.cols(), 5);
  EXPECT_NE(r.layout.find("tabs"), std::string::npos);
}

TEST(ProfileReader, ImageJTableChoosesXAndYByName) {
  const ProfileReadResult r = Read("imagej_table.csv");
  ExpectPoint(r, 2, 103.75, 52.5, 4);
  EXPECT_NE(r.layout.find("fields 4 and 5"), std::string::npos) << r.layout;
  ExpectPoint(Read("imagej_table.tsv"), 2, 9, 10.5, 4);
}

TEST(ProfileReader, WpdAllDatasetsRagged) {
  const ProfileReadResult r = Read("wpd_all_ragged.csv");
  EXPECT_EQ(r.format, ProfileFormat::kWpdCsv);
  ASSERT_EQ(r.contours.size(), 2u);
  EXPECT_EQ(r.contours[0].name, "Front");
  EXPECT_EQ(r.contours[1].name, "Rear");
  EXPECT_EQ(r.contours[0].points.cols(), 5);
  EXPECT_EQ(r.contours[1].points.cols(), 3);
  ExpectPoint(r, 2, 0.5, 0.6, 5, 0);
  ExpectPoint(r, 2, 1.5, 1.6, 5, 1);
}

TEST(ProfileReader, WpdSingleDataset) {
  const ProfileReadResult r = Read("wpd_single.csv");
  EXPECT_EQ(r.format, ProfileFormat::kDelimited);
  ExpectPoint(r, 2, 2.25, 3.125, 3);
}

TEST(ProfileReader, WpdProjectJsonSkipsEmptyDatasets) {
  const ProfileReadResult r = Read("wpd_project.json");
  EXPECT_EQ(r.format, ProfileFormat::kWpdJson);
  ASSERT_EQ(r.contours.size(), 1u);
  EXPECT_EQ(r.contours[0].name, "capsule outline");
  ExpectPoint(r, 2, 0.0, 0.625, 0);
}

TEST(ProfileReader, WhitespaceWithExponents) {
  const ProfileReadResult r = Read("whitespace_exponent.dat");
  ExpectPoint(r, 0, -1.0e-3, 25.0, 2);
  ExpectPoint(r, 2, 1.5, 30.0, 4);
  EXPECT_NE(r.layout.find("whitespace"), std::string::npos);
}

TEST(ProfileReader, TwoHeaderRows) {
  const ProfileReadResult r = Read("two_header_rows.csv");
  ExpectPoint(r, 2, 5, 6, 5);
  EXPECT_NE(r.layout.find("2 header rows"), std::string::npos) << r.layout;
}

TEST(ProfileReader, CommentedRowColHeaderMapsRowToY) {
  ExpectPoint(Read("comment_row_col.csv"), 2, 23, 12, 4);
}

TEST(ProfileReader, ExplicitFormatOverridesDetection) {
  // Read as plain text, a WebPlotDigitizer export has two X columns: refused, not misread.
  ExpectError(Read("wpd_all_ragged.csv", ProfileFormat::kDelimited), "wpd_all_ragged.csv", 2,
              "expected one column named x");
  ExpectError(Read("pandas_index.csv", ProfileFormat::kWpdCsv), "pandas_index.csv", 1,
              "expected dataset names each followed by an empty cell");
}

TEST(ProfileReader, EmptyFile) { ExpectError(Read("empty.csv"), "empty.csv", 0, "empty file"); }

TEST(ProfileReader, BinaryGarbage) {
  ExpectError(Read("garbage.bin"), "garbage.bin", 2, "expected a text file");
}

TEST(ProfileReader, NaNIsRefused) {
  ExpectError(Read("nan.csv"), "nan.csv", 3, "expected two finite numbers (x, y) separated by ','");
}

TEST(ProfileReader, SinglePoint) {
  ExpectError(Read("single_point.csv"), "single_point.csv", 2, "expected at least 3 points");
}

TEST(ProfileReader, RaggedRow) {
  ExpectError(Read("ragged_row.csv"), "ragged_row.csv", 4,
              "expected two numbers (x, y) separated by ',', found '5,6,7'");
}

TEST(ProfileReader, TextInsteadOfNumbers) {
  ExpectError(Read("bad_number.csv"), "bad_number.csv", 3,
              "expected two numbers (x, y) separated by ',', found 'abc'");
}

TEST(ProfileReader, WpdHalfPair) {
  ExpectError(Read("wpd_half_pair.csv"), "wpd_half_pair.csv", 4,
              "expected both x and y of dataset 'B' or neither");
}

TEST(ProfileReader, WpdJsonErrorsNamePathOrLine) {
  ExpectError(Read("wpd_bad_value.json"), "wpd_bad_value.json", 0,
              "datasetColl[0].data[1].value: expected [x, y]");
  ExpectError(Read("wpd_broken.json"), "wpd_broken.json", 3, "expected a WebPlotDigitizer project");
}

TEST(ProfileReader, MissingFileIsAnIoError) {
  const ProfileReadResult r = Read("no_such_file.csv");
  ASSERT_FALSE(r.ok);
  EXPECT_TRUE(r.error.io);
  EXPECT_NE(r.error.ToString().find("no_such_file.csv"), std::string::npos);
}

TEST(ProfileReader, MoreThanTwoHeaderRows) {
  const ProfileReadResult r = ParseProfile("a,b\nc,d\ne,f\n1,2\n", "h.csv");
  ASSERT_FALSE(r.ok);
  EXPECT_EQ(r.error.ToString(),
            "h.csv:3: expected numbers (x, y) after at most two header rows, "
            "found 'e,f'");
}

TEST(ProfileReader, ParsesFromStringAndRejectsInfinity) {
  ExpectPoint(ParseProfile("+1 2\n3 4\n5 6\n", "s.txt"), 0, 1, 2, 1);
  const ProfileReadResult r = ParseProfile("1 2\ninf 4\n5 6\n", "s.txt");
  ASSERT_FALSE(r.ok);
  EXPECT_EQ(r.error.line, 2);
  EXPECT_NE(r.error.what.find("finite"), std::string::npos);
}

// The limits that bound a file's cost: bytes before reading, points once counted (across the
// datasets of a WebPlotDigitizer file), each refusal naming what was expected.
TEST(ProfileReader, RefusesFilesBeyondTheLimits) {
  ProfileReadOptions o;
  o.max_points = 4;
  ASSERT_TRUE(ParseProfile("1 2\n3 4\n5 6\n7 8\n", "s.txt", o).ok);
  ProfileReadResult r = ParseProfile("# four\n1 2\n3 4\n5 6\n7 8\n9 10\n", "s.txt", o);
  ASSERT_FALSE(r.ok);
  EXPECT_EQ(r.error.ToString(),
            "s.txt:6: more than 4 points: expected at most 4 per file (thin the contour out)");
  r = ParseProfile("A,,B,\nX,Y,X,Y\n1,2,5,6\n3,4,7,8\n5,6,9,1\n", "w.csv", o);
  ASSERT_FALSE(r.ok);
  EXPECT_EQ(r.error.line, 4);  // the fifth point: B's second
  o.max_bytes = 10;
  r = ParseProfile("1 2\n3 4\n5 6\n", "s.txt", o);
  ASSERT_FALSE(r.ok);
  EXPECT_EQ(r.error.what, "file of 12 bytes: expected at most 10 bytes");
  o.max_points = 2;
  EXPECT_FALSE(o.IsValid(&r.error.what));  // fewer than min_points
}

TEST(ProfileReader, FormatNamesRoundTrip) {
  for (ProfileFormat f : {ProfileFormat::kAuto, ProfileFormat::kDelimited, ProfileFormat::kWpdCsv,
                          ProfileFormat::kWpdJson}) {
    ProfileFormat back = ProfileFormat::kAuto;
    EXPECT_TRUE(ParseProfileFormat(ToString(f), &back));
    EXPECT_EQ(back, f);
  }
  ProfileFormat f;
  EXPECT_FALSE(ParseProfileFormat("xlsx", &f));
}

// Mutated sample files (bytes replaced, inserted, cut): the parser answers, it never throws or
// crashes, and a refusal always says why.
TEST(ProfileReader, MutatedInputNeverThrows) {
  std::mt19937 rng(5);
  for (const char* name : {"bom_crlf.csv", "semicolon_decimal_comma.csv", "imagej_table.csv",
                           "wpd_all_ragged.csv", "wpd_project.json", "whitespace_exponent.dat"}) {
    std::ifstream in(kDir + name, std::ios::binary);
    std::stringstream buffer;
    buffer << in.rdbuf();
    const std::string original = buffer.str();
    for (int trial = 0; trial < 300; ++trial) {
      std::string text = original;
      for (int edit = 0; edit < 1 + trial % 4 && !text.empty(); ++edit) {
        const std::size_t at = rng() % text.size();
        const char byte = static_cast<char>(rng() % 256);
        switch (rng() % 3) {
          case 0:
            text[at] = byte;
            break;
          case 1:
            text.insert(text.begin() + at, byte);
            break;
          default:
            text.erase(at, 1 + rng() % 8);
            break;
        }
      }
      ProfileReadResult r;
      EXPECT_NO_THROW(r = ParseProfile(text, name));
      EXPECT_TRUE(r.ok || !r.error.what.empty()) << name;
      for (const RawContour& c : r.contours) EXPECT_GE(c.points.cols(), 3);
    }
  }
}

}  // namespace
}  // namespace capfit
