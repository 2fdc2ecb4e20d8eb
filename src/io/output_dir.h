// Who owns the files of an output directory (docs/decisions.md, "Output directory"):
//
//   OUTDIR/.moldfill-manifest  every file moldfill wrote there, one path relative to OUTDIR a line,
//                              recorded before the file is first created. Only those are ever
//                              removed or replaced by a later run; a file with the name of an
//                              output that is not listed makes the run refuse, naming it.
//   OUTDIR/.moldfill.lock      flock(LOCK_EX) for the whole run, with the holder's pid inside: a
//                              second run into OUTDIR is refused; the kernel releases it on death.
//
// A run directory written before the manifest existed (summary.json or log.csv, no manifest) is
// still recognised: its files with the names of outputs are moldfill's.
//
//   io::OutputDirLock lock(outdir);          // throws if another run holds it
//   io::prepare_output_dir(outdir, overwrite);
//   io::ManifestScope manifest(outdir);      // from here on, record_output() lists new files
#pragma once

#include <string>

namespace moldfill::io {

inline constexpr const char* manifest_file_name = ".moldfill-manifest";
inline constexpr const char* lock_file_name = ".moldfill.lock";

/// Whether rel (a path relative to an output directory, '/'-separated) is the name of a file that
/// moldfill writes there (case.yaml, log.csv, fields/fields_000040.vtu, figures/front.png, ...,
/// or any of these with ".tmp" appended: a write torn by a kill).
bool is_output_name(const std::string& rel);

/// An exclusive (or, for readers, shared) flock on dir/.moldfill.lock, held while the object
/// lives; a writer creates dir and the lock file when needed, a reader the lock file only in a
/// directory that holds a run (summary.json, log.csv or the manifest). Forked children (the
/// solver's worker) do not keep it. @throws std::invalid_argument when another process holds it,
/// naming its pid; a lock file that cannot be created is an error for a writer and skipped by a
/// reader.
class OutputDirLock {
 public:
  explicit OutputDirLock(const std::string& dir, bool shared = false);
  ~OutputDirLock();
  OutputDirLock(const OutputDirLock&) = delete;
  OutputDirLock& operator=(const OutputDirLock&) = delete;

 private:
  int fd_ = -1;
};

/// Makes outdir ready for a new run (call it holding the OutputDirLock). A directory that holds a
/// run (a manifest, summary.json or log.csv) is refused without overwrite. Any file with the name
/// of an output that moldfill did not write there is refused, with or without overwrite, naming
/// it, before anything is removed. With overwrite, moldfill's files are removed (folders of
/// outputs that are left empty too) and nothing else. Starts an empty manifest.
/// @throws std::invalid_argument as above, or if outdir is not a directory.
void prepare_output_dir(const std::string& outdir, bool overwrite);

/// Whether dir holds a manifest.
bool has_manifest(const std::string& dir);

/// Whether dir holds a run or a run's beginning: a manifest, summary.json, log.csv, a lock file
/// (a run makes it before anything else) or a checkpoints/ folder with something in it.
bool holds_run(const std::string& dir);

/// While alive, record_output() of a path inside dir records it in dir's manifest. create: start
/// the manifest if dir has none (a directory without a run: what analyze writes there); without
/// create and without a manifest (a run directory from before the manifest) nothing is recorded.
class ManifestScope {
 public:
  explicit ManifestScope(const std::string& dir, bool create = false);
  ~ManifestScope();
  ManifestScope(const ManifestScope&) = delete;
  ManifestScope& operator=(const ManifestScope&) = delete;

 private:
  std::string dir_;
  bool active_ = false;
};

/// Called by every writer of an output file before it creates or replaces path. Inside a
/// directory with a ManifestScope: records path there (once); refuses (std::runtime_error) to
/// replace an existing file that is not in the manifest. Elsewhere nothing.
void record_output(const std::string& path);

}  // namespace moldfill::io
