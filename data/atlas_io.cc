#include "data/atlas_io.h"

#include <cmath>
#include <filesystem>

#include "data/sweep_io.h"

namespace capfit {

bool ReadAtlas(const std::string& path, Atlas* atlas, std::string* error) {
  std::error_code ec;
  const std::string file =
      std::filesystem::is_directory(path, ec) ? path + "/sweep.h5" : path;
  const auto fail = [&](const std::string& why) {
    if (error) *error = file + ": " + why;
    return false;
  };
  SweepTable t;
  if (!ReadSweepHdf5(file, &t, error)) return false;
  const SweepTable::AtlasPart& part = t.atlas;
  if (part.curve_points <= 0)
    return fail("a sweep file without an atlas's curves (make one with capfit atlas build)");
  if (t.shard.count != 1)
    return fail("shard " + std::to_string(t.shard.index) + " of " +
                std::to_string(t.shard.count) + " only (combine the shards with capfit merge)");
  Atlas a;
  a.source = file;
  a.law = part.law;
  a.points = part.curve_points;
  if (t.rows() > 0) a.bending = t.parameters[4];  // the grid's: capfit sweep has one --bending
  std::size_t nodes = 1;
  for (int k = 0; k < kAtlasAxes; ++k) {
    a.axes[k] = part.grid[k];
    nodes *= a.axes[k].size();
  }
  if (t.rows() != nodes)
    return fail(std::to_string(t.rows()) + " rows for a grid of " + std::to_string(nodes) +
                " nodes (an interrupted build? rerun it)");
  const std::size_t per_curve = 2 * static_cast<std::size_t>(a.points);
  for (std::size_t i = 0; i < nodes; ++i) {
    const Eigen::Map<const Eigen::Matrix2Xd> c(t.curves.data() + i * per_curve, 2, a.points);
    a.curves.push_back(t.status[i] == "steady" && c.allFinite() ? Eigen::Matrix2Xd(c)
                                                                 : Eigen::Matrix2Xd());
  }
  if (!a.IsValid(error)) return false;
  *atlas = std::move(a);
  return true;
}

}  // namespace capfit
