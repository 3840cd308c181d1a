#include "data/sweep_io.h"

#include <H5Cpp.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <utility>

#include "data/units.h"

namespace capfit {
namespace {

std::vector<CapsuleSolution> Rows() {
  CapsuleSolution a;
  a.status = SolveStatus::kSteady;
  a.parameters.law = SkalakLaw{1.0};
  a.parameters.alpha = 0.025;
  a.parameters.eps = 0.05;
  a.Lx = 1.5;
  a.Cr = -0.25;
  a.nodes = Eigen::Matrix2Xd::Zero(2, 3);
  a.nodes << 0.8, 0.0, -0.8, 0.0, 0.8, 0.0;
  CapsuleSolution b = a;
  b.status = SolveStatus::kNoSteadyState;
  b.parameters.law = MooneyRivlinLaw{1.0};
  b.nodes.resize(2, 0);
  return {a, b};
}

std::string TempDir() {
  char dir[] = "/tmp/capfit_sweep_XXXXXX";
  return mkdtemp(dir);
}

// The HDF5 file reads back with the documented layout: units attribute, parameter and descriptor
// tables, UTF-8 law and status strings, profiles with NaN where not steady.
TEST(SweepIo, Hdf5RoundTrip) {
  const std::string path = TempDir() + "/sweep.h5";
  std::string error;
  ASSERT_TRUE(WriteSweepHdf5(path, Rows(), "test", &error)) << error;
  H5::H5File f(path, H5F_ACC_RDONLY);
  std::string units;
  H5::Attribute ua = f.openAttribute("units");
  ua.read(ua.getStrType(), units);
  EXPECT_EQ(units, kUnitsNote);
  H5::DataSet d = f.openDataSet("descriptors");
  hsize_t dims[2];
  d.getSpace().getSimpleExtentDims(dims);
  ASSERT_EQ(dims[0], 2u);
  ASSERT_EQ(dims[1], DescriptorNames().size());
  std::vector<double> desc(dims[0] * dims[1]);
  d.read(desc.data(), H5::PredType::NATIVE_DOUBLE);
  EXPECT_DOUBLE_EQ(desc[0], 1.5);                // Lx of the steady row
  EXPECT_DOUBLE_EQ(desc[5], -0.25);              // Cr
  EXPECT_TRUE(std::isnan(desc[dims[1]]));         // nothing for the non-steady row
  H5::DataSet p = f.openDataSet("profiles");
  hsize_t pdims[3];
  p.getSpace().getSimpleExtentDims(pdims);
  EXPECT_EQ(pdims[1], 3u);
  std::vector<double> prof(pdims[0] * pdims[1] * pdims[2]);
  p.read(prof.data(), H5::PredType::NATIVE_DOUBLE);
  EXPECT_DOUBLE_EQ(prof[0], 0.8);
  EXPECT_TRUE(std::isnan(prof[6]));
  H5::DataSet s = f.openDataSet("status");
  std::vector<char*> status(2);
  s.read(status.data(), s.getStrType());
  EXPECT_STREQ(status[1], "no_steady_state");
  H5::DataSet::vlenReclaim(status.data(), s.getStrType(), s.getSpace());
}

TEST(SweepIo, CsvHasUnitsAndEmptyDescriptorsWhenNotSteady) {
  const std::string path = TempDir() + "/sweep.csv";
  std::string error;
  ASSERT_TRUE(WriteSweepCsv(path, Rows(), &error)) << error;
  std::ifstream in(path);
  std::string line, all;
  std::vector<std::string> lines;
  while (std::getline(in, line)) lines.push_back(line);
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_NE(lines[1].find(kUnitsNote), std::string::npos);
  EXPECT_EQ(lines[3].rfind("Sk(C=1),", 0), 0u);
  EXPECT_NE(lines[4].find("no_steady_state,,,"), std::string::npos);
}

// A branch's state reads back exactly (the fields the sweep files use, and the fingerprint), so
// that a resumed sweep writes the same bytes; a truncated file or another format is an error
// naming the path.
TEST(SweepIo, BranchStateRoundTripsAndRejectsTruncation) {
  const std::string dir = TempDir(), path = dir + "/0.json";
  std::vector<CapsuleSolution> rows = Rows();
  rows[0].Lx = 1.0 / 3.0;  // not exact in decimal to 15 digits
  rows[0].dp = std::numeric_limits<double>::quiet_NaN();
  std::string error;
  ASSERT_TRUE(WriteSweepBranch(path, rows, "key 1", &error)) << error;
  std::vector<CapsuleSolution> back;
  std::string fingerprint;
  ASSERT_TRUE(ReadSweepBranch(path, &back, &fingerprint, &error)) << error;
  EXPECT_EQ(fingerprint, "key 1");
  ASSERT_EQ(back.size(), rows.size());
  std::string csv_a, csv_b;
  ASSERT_TRUE(WriteSweepCsv(dir + "/a.csv", rows, &error) &&
              WriteSweepCsv(dir + "/b.csv", back, &error))
      << error;
  for (auto [name, text] : {std::pair{"/a.csv", &csv_a}, std::pair{"/b.csv", &csv_b}}) {
    std::ifstream in(dir + name);
    std::stringstream ss;
    ss << in.rdbuf();
    *text = ss.str();
  }
  EXPECT_EQ(csv_a, csv_b);
  EXPECT_EQ(back[0].Lx, rows[0].Lx);
  EXPECT_TRUE(std::isnan(back[0].dp));
  EXPECT_EQ(back[0].nodes, rows[0].nodes);
  EXPECT_EQ(back[1].status, SolveStatus::kNoSteadyState);
  EXPECT_EQ(back[1].nodes.cols(), 0);

  std::string text;
  {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    text = ss.str();
  }
  std::ofstream(path, std::ios::trunc) << text.substr(0, text.size() / 2);
  EXPECT_FALSE(ReadSweepBranch(path, &back, &fingerprint, &error));
  EXPECT_NE(error.find(path), std::string::npos) << error;
  std::ofstream(path, std::ios::trunc) << "{\"format\": \"capfit fit state\"}";
  EXPECT_FALSE(ReadSweepBranch(path, &back, &fingerprint, &error));
}

}  // namespace
}  // namespace capfit
