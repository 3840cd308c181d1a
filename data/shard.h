// Sharding a batch over independent processes (a Slurm job array, or any N runs): the batch is a
// deterministic task list 0..T-1, and shard K of N (K 0-based, 0 <= K < N) owns the tasks k with
// k mod N = K. Round robin rather than blocks: neighbouring tasks of a grid tend to cost alike,
// and round robin gives every shard its share of a costly region. Each shard writes its own
// files (under ShardName()); a merge checks that the shards found are exactly 0..N-1 of one
// batch, each complete. Used by capfit sweep and capfit merge; the command-line side (--shard,
// the SLURM variables) is apps/shard_option.h.
#ifndef CAPFIT_DATA_SHARD_H_
#define CAPFIT_DATA_SHARD_H_

#include <cstddef>
#include <string>
#include <vector>

namespace capfit {

struct Shard {
  int index = 0;  // K, 0-based
  int count = 1;  // N

  bool IsValid(std::string* error) const;
};

// The tasks of the list 0..tasks-1 that the shard owns (k mod N = K), in increasing order.
std::vector<std::size_t> ShardTasks(const Shard& shard, std::size_t tasks);

// "shard-K-of-N", the name of the shard's own folder.
std::string ShardName(const Shard& shard);
// Whether a folder's name is of that form ("shard-", then "-of-"): where a merge looks for shards.
bool IsShardName(const std::string& name);

}  // namespace capfit

#endif  // CAPFIT_DATA_SHARD_H_
