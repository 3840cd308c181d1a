#include "apps/shard_option.h"

#include <charconv>
#include <cstdlib>

namespace {

// A non-negative decimal integer, all of text.
bool ParseCount(const std::string& text, int* value) {
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, *value);
  return !text.empty() && text[0] != '-' && ec == std::errc() && ptr == end;
}

}  // namespace

CLI::Option* AddShardOption(CLI::App* cmd, std::string* flag, const std::string& tasks) {
  return cmd->add_option(
      "--shard", *flag,
      "K/N: run only shard K of N (K 0-based, 0 <= K < N), the " + tasks +
          " k with k mod N = K, into OUT/shard-K-of-N/ (combine with capfit merge). Default: "
          "SLURM_ARRAY_TASK_ID/SLURM_ARRAY_TASK_COUNT when set (sbatch --array=0-<N-1>)");
}

bool ResolveShard(bool given, const std::string& flag, std::optional<capfit::Shard>* shard,
                  std::string* error) {
  capfit::Shard s;
  if (given) {
    const std::size_t slash = flag.find('/');
    if (slash == std::string::npos || !ParseCount(flag.substr(0, slash), &s.index) ||
        !ParseCount(flag.substr(slash + 1), &s.count) || !s.IsValid(nullptr)) {
      *error = "--shard '" + flag + "': expected K/N with 0 <= K < N (K is 0-based), e.g. 0/4";
      return false;
    }
    *shard = s;
    return true;
  }
  const char* id = std::getenv("SLURM_ARRAY_TASK_ID");
  const char* count = std::getenv("SLURM_ARRAY_TASK_COUNT");
  if (!id && !count) {
    shard->reset();
    return true;
  }
  if (!id || !count) {
    *error = std::string(id ? "SLURM_ARRAY_TASK_ID" : "SLURM_ARRAY_TASK_COUNT") + " is set but " +
             (id ? "SLURM_ARRAY_TASK_COUNT" : "SLURM_ARRAY_TASK_ID") +
             " is not: both or neither (or give --shard K/N)";
    return false;
  }
  if (!ParseCount(id, &s.index)) {
    *error = std::string("SLURM_ARRAY_TASK_ID '") + id + "': expected a non-negative integer";
    return false;
  }
  if (!ParseCount(count, &s.count) || s.count < 1) {
    *error = std::string("SLURM_ARRAY_TASK_COUNT '") + count + "': expected a positive integer";
    return false;
  }
  if (!s.IsValid(nullptr)) {
    *error = std::string("SLURM_ARRAY_TASK_ID ") + id + " is not below SLURM_ARRAY_TASK_COUNT " +
             count + ": the shard index is 0-based, submit with --array=0-" +
             std::to_string(s.count - 1) + " (or give --shard K/N)";
    return false;
  }
  *shard = s;
  return true;
}
