// The run record of each seed of an ensemble (`moldfill analyze --ensemble DIR` writes it to
// DIR/runs.md and ensemble.json's "runs"): how each run went, read from its summary.json: steps
// (and the step it was resumed at), wall time, median seconds a step, Picard iterations a step,
// threads, peak memory, particles, overlaps, wall penetrations with the worst depth (also as a
// fraction of the radius), dropped points, the range of φ and the program that ran it. A seed that
// has not finished is listed with why, and the step of its newest checkpoint when it has one (what
// the workflow continues it from). These are the numbers a report of an ensemble quotes; taking
// them from the runs keeps the report from drifting from the data.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace moldfill::analysis::ensemble {

/// A finished seed's record from its summary.json (a missing entry is null).
nlohmann::json run_record(const std::string& seed, const nlohmann::json& summary);

/// A seed that has not finished: why, and the step of its newest checkpoint (none: not stopped
/// at a checkpoint yet).
nlohmann::json unfinished_run_record(const std::string& seed, const std::string& reason,
                                     std::optional<long> checkpoint_step);

/// The step of the newest checkpoints/checkpoint_NNNNNN.h5 of a run directory (none when there is
/// no such file).
std::optional<long> newest_checkpoint_step(const std::string& run_dir);

/// runs.md: a table of the finished seeds' records, then the unfinished ones, one line each.
std::string runs_markdown(const std::string& case_name, const std::vector<nlohmann::json>& records);

}  // namespace moldfill::analysis::ensemble
