// `capfit merge OUT [INPUT...]`: a sharded run's shards (default: OUT's shard-K-of-N/ folders)
// checked and combined into OUT, equal to the files of the run whole. Fit shards (capfit fit
// --shard; each INPUT a shard's folder or a folder of them) go to MergeFitShards
// (inverse/fit_merge.h), sweep and atlas shards (each INPUT a shard's sweep.h5 or a folder of
// shard folders) to MergeSweepFolders (inverse/sweep_batch.h).
#ifndef CAPFIT_APPS_MERGE_COMMAND_H_
#define CAPFIT_APPS_MERGE_COMMAND_H_

#include <string>
#include <vector>

int Merge(const std::string& out, std::vector<std::string> inputs);

#endif  // CAPFIT_APPS_MERGE_COMMAND_H_
