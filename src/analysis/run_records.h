// The run record of each seed of an ensemble (`moldfill analyze --ensemble DIR` writes it to
// DIR/runs.md and ensemble.json's "runs"): how each run went, read from its summary.json: steps
// (and the step it was resumed at), wall time, median seconds a step, Picard iterations a step,
// threads, peak memory, particles, overlaps, wall penetrations with the worst depth (also as a
// fraction of the case's particle radius R), dropped points, the range of φ and the program that
// ran it. A seed that has not finished is listed with why, and the step of its newest checkpoint
// when it has one (what the workflow continues it from, io::list_checkpoints); a finished seed
// whose analysis failed is listed with why it is left out of the findings. These are the numbers a report of
// an ensemble quotes; taking them from the runs keeps the report from drifting from the data.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace moldfill::analysis::ensemble {

/// A finished seed's record from its summary.json (a missing or non-finite entry is null);
/// left_out: why its analysis is left out of the findings (empty: it is not).
nlohmann::json run_record(const std::string& seed, const nlohmann::json& summary,
                          const std::string& left_out = {});

/// A seed that has not finished: why, and the step of its newest checkpoint (none: not stopped
/// at a checkpoint yet).
nlohmann::json unfinished_run_record(const std::string& seed, const std::string& reason,
                                     std::optional<int> checkpoint_step);

/// The step of the newest checkpoints/checkpoint_NNNNNN.h5 of a run directory, as `run --restart
/// DIR/checkpoints/latest` finds it (none when there is no such file).
std::optional<int> newest_checkpoint_step(const std::string& run_dir);

/// runs.md: a table of the finished seeds' records, then the unfinished ones and the finished ones
/// left out of the findings, one line each.
std::string runs_markdown(const std::string& case_name, const std::vector<nlohmann::json>& records);

}  // namespace moldfill::analysis::ensemble
