// `moldfill ensemble CASE --seeds N [--first-seed S] -o DIR [--set key=value ...]` (docs/method.md
// "Ensembles"): one resolved case per seed (DIR/cases/seed-0001.yaml, ...) and a Snakemake 7.x
// workflow (DIR/Snakefile) that runs each seed into DIR/seed-0001/ ..., continuing an interrupted
// seed from its latest checkpoint and never rerunning a finished one.
//
// Seeds. Member k of an ensemble (k = S, ..., S + N - 1; its files are named seed-%04d) takes its
// particles.injection.seed and particles.random.seed from two streams of one SplitMix64 sequence
// (Steele, Lea & Flood 2014: state x_i = i * 0x9E3779B97F4A7C15 mod 2^64, output = mix(x_i)):
//   injection seed of k = upper 32 bits of output i = k,
//   random seed of k    = upper 32 bits of output i = 2^62 + k,
// i.e. draws k of two disjoint parts of the sequence, 2^62 draws apart, so that the streams never
// share a draw. Member k's seeds depend on k only: --first-seed S continues an ensemble (the seeds
// of k = S, S + 1, ... are the ones a larger --seeds would have given).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace moldfill::app {

enum class SeedStream { injection = 0, random = 1 };

/// The SplitMix64 output for state x (its finalizer: a bijection of the 64-bit integers).
std::uint64_t splitmix64_mix(std::uint64_t x);

/// The seed of stream s for ensemble member k (k >= 1), as in the file comment.
std::uint32_t member_seed(SeedStream s, std::uint64_t k);

/// "seed-0001" for k = 1 (at least four digits).
std::string member_name(long k);

/// The first (up to three) keys whose values differ between two YAML texts (io::flat_keys), those
/// under the `ignore` prefixes aside: "KEY is A <in_a>, B <in_b>; ..." with "absent" for a missing
/// key; empty when none differ.
std::string differing_keys(const std::string& a, const std::string& b,
                           const std::vector<std::string>& ignore = {},
                           const std::string& in_a = "in the ensemble", const std::string& in_b = "now");

/// The largest seed number (and ensemble size) accepted: the names run seed-0001 ... seed-999999.
inline constexpr long kMaxSeed = 999999;

struct EnsembleOptions {
  std::string case_arg;           ///< a YAML file or a built-in case name
  std::vector<std::string> sets;  ///< --set key=value, applied before the seeds
  long seeds = 0;                 ///< N >= 1
  long first_seed = 1;            ///< S >= 1, S + N - 1 <= kMaxSeed
  std::string dir;                ///< -o DIR
  std::string moldfill_binary;    ///< the program the Snakefile runs (default: this program)
};

/// What ensemble_command wrote: the case files written (new or changed) and those left as they were.
struct EnsembleWritten {
  std::vector<std::string> written, unchanged;
  bool snakefile_written = false;
};

/// Writes DIR/ensemble.yaml (the case without its seeds), DIR/cases/seed-XXXX.yaml for k = S ...
/// S + N - 1 (each only when its content changes) and DIR/Snakefile, DIR/logs/.
/// @throws std::invalid_argument for N < 1, S < 1, a case without random particles, a case that
///         sets the seeds the ensemble draws, or a DIR that holds an ensemble of another case (or
///         anything else that is not an ensemble).
EnsembleWritten write_ensemble(const EnsembleOptions& opt);

/// The command: write_ensemble and a report of it with the workflow commands; returns 0.
int ensemble_command(const EnsembleOptions& opt);

}  // namespace moldfill::app
