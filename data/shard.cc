#include "data/shard.h"

namespace capfit {

bool Shard::IsValid(std::string* error) const {
  if (count >= 1 && index >= 0 && index < count) return true;
  if (error)
    *error = "shard " + std::to_string(index) + " of " + std::to_string(count) +
             ": expected 0 <= K < N (K is 0-based)";
  return false;
}

std::vector<std::size_t> ShardTasks(const Shard& shard, std::size_t tasks) {
  std::vector<std::size_t> mine;
  for (std::size_t k = static_cast<std::size_t>(shard.index); k < tasks;
       k += static_cast<std::size_t>(shard.count))
    mine.push_back(k);
  return mine;
}

std::string ShardName(const Shard& shard) {
  return "shard-" + std::to_string(shard.index) + "-of-" + std::to_string(shard.count);
}

bool IsShardName(const std::string& name) {
  return name.rfind("shard-", 0) == 0 && name.find("-of-") != std::string::npos;
}

}  // namespace capfit
