// Checkpoints (docs/method.md §3, §5): the whole sim::State in one HDF5 file, so that a restarted run equals
// the uninterrupted one bit for bit.
//
//   write_checkpoint("out/x/checkpoints/checkpoint_000400.h5", state, dump_case(c), threads);
//   CheckpointData d = read_checkpoint(path);   // throws std::runtime_error naming the file
//   sim::Simulation sim(c, std::move(d.state));
//
// File layout (format_version 1; every double bit-exact, every array a 1-D dataset unless noted):
//   /            attributes format_version, t, step, threads, moldfill_version
//   /case        the resolved case as YAML text (a string dataset: it may exceed the 64 KiB an
//                attribute can hold)
//   /phi /wetted                      State::phi (float64), State::wetted (uint8)
//   /flow/velocity /flow/pressure     the flow of the last solve (seeds the next Picard loop)
//   /particles/<member>               every ParticleSet array (motion as uint8: 0 free, 1 prescribed)
//   /front                            attributes: FrontDiagnostics
//   /scalars                          attributes fluid_lost, initial_volume
//   /injection                        attributes next_id, n_sets; datasets rng (std::mt19937_64
//                                     written with operator<<), pattern (n × 2 float64)
//   /totals                           attributes: RunTotals
// Every dataset carries a `checksum` attribute (FNV-1a 64 of its bytes); the metadata has HDF5's
// own checksums (superblock v3 / object header v2), so a flipped byte anywhere is detected.
// Objects are created without timestamps (H5Pset_obj_track_times 0): equal states and case give
// byte-equal files.
#pragma once

#include <string>
#include <vector>

#include "sim/State.h"

namespace moldfill::io {

inline constexpr int checkpoint_format_version = 1;

struct CheckpointData {
  sim::State state;
  std::string case_yaml;  ///< the resolved case of the run that wrote it (io::dump_case)
  int threads = 0;        ///< --threads of that run
  int format_version = 0;
  std::string moldfill_version;  ///< "<version> (<git commit>)" of the writer
};

/// Writes the state to path: to "<path>.tmp" first, flushed to disk, then renamed into place, so
/// that path is either the previous file or the complete new one.
/// @throws std::runtime_error when the file cannot be written (disk full, no permission, ...).
/// @note Test hook: with the environment variable MOLDFILL_TEST_ABORT_AFTER_WRITE=checkpoint
///       (or checkpoint:N for the N-th write of the process) it calls std::abort() between the
///       write and the rename, as a run killed at that moment would.
void write_checkpoint(const std::string& path, const sim::State& s, const std::string& resolved_case_yaml,
                      int threads);

/// Reads a checkpoint written by write_checkpoint.
/// @throws std::runtime_error naming the file for a missing, truncated or corrupted file, a
///         missing or inconsistent dataset, or another format version (saying which).
CheckpointData read_checkpoint(const std::string& path);

/// "checkpoint_000400.h5" for step 400.
std::string checkpoint_file_name(int step);

/// The checkpoint files (checkpoint_<step>.h5) in dir with their steps, ascending by step; empty
/// if dir does not exist.
struct CheckpointFile {
  int step = 0;
  std::string path;
};
std::vector<CheckpointFile> list_checkpoints(const std::string& dir);

/// What --restart names: a checkpoint file; a run directory or its checkpoints/ directory (the
/// newest checkpoint there); or ".../latest" (the newest checkpoint of that directory).
/// @throws std::invalid_argument when nothing matches.
std::string resolve_checkpoint_path(const std::string& arg);

/// Writes OUTDIR/checkpoints/checkpoint_<step>.h5 whenever the simulation calls on_checkpoint (at
/// the checkpoint times of the case, at the start of the last step, so that a finished run can be
/// continued to a later end, and once more when a run is stopped by a signal). Keeps the
/// newest `keep` checkpoints, and removes those of a later step than the one just written (left
/// by an earlier continuation of the same run, which this one redoes). Prints nothing.
class CheckpointWriter : public sim::Observer {
 public:
  CheckpointWriter(std::string outdir, std::string resolved_case_yaml, int threads, int keep = 3);
  void on_checkpoint(const sim::State& s) override;
  /// The file of the last on_checkpoint ("" before the first).
  const std::string& last_path() const { return last_path_; }
  const std::string& directory() const { return dir_; }

 private:
  std::string dir_, case_yaml_;
  int threads_, keep_;
  std::string last_path_;
};

}  // namespace moldfill::io
