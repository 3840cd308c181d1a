// The command-line side of sharding (data/shard.h): the --shard K/N flag, and its defaults from
// a Slurm job array (SLURM_ARRAY_TASK_ID, SLURM_ARRAY_TASK_COUNT), so that `sbatch --array=0-3`
// runs a batch command unchanged as 4 shards. Shared by the batch subcommands (capfit sweep).
#ifndef CAPFIT_APPS_SHARD_OPTION_H_
#define CAPFIT_APPS_SHARD_OPTION_H_

#include <CLI/CLI.hpp>
#include <optional>
#include <string>

#include "data/shard.h"

// Registers --shard on cmd, into *flag; `tasks` names what is sharded ("branches").
CLI::Option* AddShardOption(CLI::App* cmd, std::string* flag, const std::string& tasks);

// The shard this run is: from --shard when it was given (`given`; the SLURM variables are then
// ignored), else from SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT when either is set, else
// none (the whole batch). False, with *error naming the flag or variable and what was expected,
// on a malformed or out-of-range value or when only one of the two variables is set.
bool ResolveShard(bool given, const std::string& flag, std::optional<capfit::Shard>* shard,
                  std::string* error);

#endif  // CAPFIT_APPS_SHARD_OPTION_H_
