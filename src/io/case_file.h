// The case file (README.md "Writing a case"; the keys are tabled in io/case_schema.h): YAML -> sim::Case,
// validated once; and the resolved case back to YAML.
//
// Every user error throws std::invalid_argument with a message "<source>: <key.path>: <what is
// wrong>, got <value>", e.g. "cases/x.yaml: mesh.nx: must be an integer >= 1, got -3".
// List elements appear in key paths as `key[i]` (e.g. `boundaries.bottom[1].to`).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "sim/Case.h"

namespace moldfill::io {

/// A case embedded into the binary from cases/*.yaml at build time.
struct BuiltinCase {
  std::string name;         ///< file stem: `moldfill run <name>`
  std::string description;  ///< from the file's `# description: ...` comment line
};

/// Parses and validates a case.
/// @param[in] yaml_text    the case file's text
/// @param[in] source_name  prefixes every error message (a path, or "builtin:<name>")
/// @param[in] overrides    `key.path=value` strings (`--set`), applied in order to the YAML tree
///                         before typed parsing; the value is read as a YAML node (`200`, `[1, 0]`,
///                         `{model: cross, ...}`). `null` removes the key (its default applies
///                         again); an empty value is an error. Setting `fluid.model` drops the fluid keys
///                         that the new model does not have. List elements: `lines.0.n` or `lines[0].n`.
/// @note A missing `name` defaults to the stem of source_name.
sim::Case parse_case(const std::string& yaml_text, const std::string& source_name,
                     const std::vector<std::string>& overrides = {});

/// Loads a case from a YAML file path or a built-in case name.
/// @param[in] case_arg  a path (anything with a '/' or ending in .yaml/.yml is taken as one) or
///                      the name of a built-in case
sim::Case load_case(const std::string& case_arg, const std::vector<std::string>& overrides = {});

/// The built-in cases, sorted by name.
std::vector<BuiltinCase> builtin_cases();

/// The YAML text of a built-in case; throws std::invalid_argument for an unknown name.
std::string builtin_case_text(const std::string& name);

/// The resolved case as YAML: every key with its resolved value (defaults filled in; values that
/// are derived later, such as the default collocation count, appear as comments). parse_case of
/// the result gives back an equal case.
std::string dump_case(const sim::Case& c);

/// A YAML text (e.g. a resolved case) flattened: key.path -> the scalar's text, sequence elements
/// as key[i], an empty map as "{}", an empty sequence as "[]", a null as "null". Two cases differ
/// exactly where their flattened keys do (the restart's and the ensemble's same-case checks).
std::map<std::string, std::string> flat_keys(const std::string& yaml_text);

}  // namespace moldfill::io
