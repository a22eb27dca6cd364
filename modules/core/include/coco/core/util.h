// Small shared utilities: time, logging set-up, seeded randomness.
#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace coco::core {

/// Microseconds since the Unix epoch (wall clock), for message utime fields.
int64_t NowUtime();
/// Monotonic seconds, for measuring durations.
double MonotonicSeconds();

/// Sets up spdlog for a process: "[time] [name] [level] message" on stderr.
/// `level`: trace, debug, info, warn, error.
void InitLogging(const std::string& process_name, const std::string& level = "info");

/// The one random engine type; always constructed from a seed in config.
using Rng = std::mt19937_64;
/// Derives an independent seed from a base seed and a label (stable across platforms).
uint64_t DeriveSeed(uint64_t base, const std::string& label);

/// Writes `contents` to `path` atomically (temp file + fsync + rename + fsync of the folder).
/// Throws std::runtime_error naming the file and errno on failure (ENOSPC, EFBIG, ...); then
/// `path` is untouched (the old contents, or no file) and the temporary file is removed.
void WriteFileAtomic(const std::string& path, const std::string& contents);
/// Reads a whole file; returns false if it cannot be opened.
bool ReadFile(const std::string& path, std::string* contents);

/// "a,b,,c" -> {"a", "b", "c"} (empty items dropped): comma lists of CLI flags.
std::vector<std::string> SplitList(const std::string& text, char separator = ',');

}  // namespace coco::core
