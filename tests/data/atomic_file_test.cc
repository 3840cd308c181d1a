// Atomic output (atomic_file.h): what a killed writer leaves behind is recognised and removed on
// the next run, and nothing else is.
#include "data/atomic_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

#include "tests/temp_dir.h"

namespace capfit {
namespace {

TEST(AtomicFile, RemovesOnlyStaleTemporaries) {
  const ScopedTempDir temp("capfit_atomic");
  const std::filesystem::path dir = temp.path();
  // Left by a kill: a mkstemp file of WriteFileAtomically and WriteHdf5Atomically's file.
  for (const char* name : {"results.json.tmp.Ab3xZ9", "results.h5.tmp"})
    std::ofstream(dir / name) << "partial";
  // Not ours: kept.
  for (const char* name : {"results.json", "notes.tmp.txt", ".tmp", "data.tmpl", "x.tmp.abc"})
    std::ofstream(dir / name) << "keep";
  std::string error;
  ASSERT_TRUE(WriteFileAtomically((dir / "a.csv").string(), "1\n", &error)) << error;
  EXPECT_EQ(RemoveStaleTemporaries(dir.string()), 2);
  std::set<std::string> left;
  for (const auto& e : std::filesystem::directory_iterator(dir)) left.insert(e.path().filename());
  EXPECT_EQ(left, (std::set<std::string>{"a.csv", "results.json", "notes.tmp.txt", ".tmp",
                                         "data.tmpl", "x.tmp.abc"}));
}

}  // namespace
}  // namespace capfit
