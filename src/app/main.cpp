// moldfill: direct simulation of mold filling by particle-laden polymer melts.
//
//   moldfill run [CASE] [-o OUTDIR] [--set key.path=value ...] [--restart CHECKPOINT] [--threads N]
//                [--overwrite] [--quiet]
//   moldfill check CASE [--set key.path=value ...]
//   moldfill cases
//   moldfill analyze OUTDIR [--compare OTHER_OUTDIR]
//   moldfill figures OUTDIR [--compare OTHER_OUTDIR]
//   moldfill ensemble CASE --seeds N [--first-seed S] -o DIR [--set key.path=value ...]
//   moldfill analyze --ensemble DIR [--compare OTHER_DIR [--neat NEAT_OUTDIR ...]]
//
// The command line is fixed (README, docs/method.md §5). Errors are caught once: "error: <message>", exit 1.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <csignal>
#include <exception>
#include <iostream>
#include <new>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "app/analyze.h"
#include "app/ensemble.h"
#include "app/ensemble_analyze.h"
#include "app/run.h"
#include "figures/run_figures.h"
#include "io/case_file.h"
#include "io/case_warnings.h"
#include "io/output_dir.h"
#include "moldfill/version.h"
#include "sim/Simulation.h"

namespace {

/// Levenshtein distance of two short strings (an unknown option against the known ones).
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

/// An integer option's check, made before CLI11 converts the word, so that "two", "2.5" and "0"
/// are all said the same way as a case key's ("must be an integer >= 1, got 'two'"). The word is
/// read as a decimal number (an optional '+', no "0x"; "010" is ten) and handed on as that number,
/// so CLI11's own conversion (base 0: "010" would be eight) never sees another spelling.
CLI::Validator integer_in(long lo, long hi) {
  return CLI::Validator(
      [lo, hi](std::string& word) -> std::string {
        const char* begin = word.data() + (!word.empty() && word[0] == '+' ? 1 : 0);
        const char* end = word.data() + word.size();
        long v = 0;
        const auto [p, ec] = std::from_chars(begin, end, v);
        if (begin == end || ec != std::errc() || p != end || v < lo || v > hi)
          return fmt::format("must be an integer from {} to {}, got '{}'", lo, hi, word);
        word = std::to_string(v);
        return {};
      },
      fmt::format("INT in [{} - {}]", lo, hi));
}

/// A finite number, above `lo` (`bound` ">", ">=", or "" for none), said as the integer options
/// say theirs (CLI::PositiveNumber printed its range with a 309-digit upper bound; nan passed).
CLI::Validator finite_number(double lo = 0, const std::string& bound = "") {
  const std::string what =
      bound.empty() ? "a finite number" : fmt::format("a finite number {} {:g}", bound, lo);
  return CLI::Validator(
      [lo, bound, what](std::string& word) -> std::string {
        const char* begin = word.data() + (!word.empty() && word[0] == '+' ? 1 : 0);
        const char* end = word.data() + word.size();
        double v = 0;
        const auto [p, ec] = std::from_chars(begin, end, v);
        if (begin == end || ec != std::errc() || p != end || !std::isfinite(v) || (bound == ">" && v <= lo) ||
            (bound == ">=" && v < lo))
          return fmt::format("must be {}, got '{}'", what, word);
        return {};
      },
      "NUMBER");
}

/// The long option names of a command ("--restart", ...).
std::vector<std::string> long_options(const CLI::App& sub) {
  std::vector<std::string> names;
  for (const CLI::Option* o : sub.get_options())
    for (const auto& l : o->get_lnames()) names.push_back("--" + l);
  return names;
}

/// A parse error of the command line, said as every other error ("error: ...", exit 1): the command
/// it belongs to, each unknown option with the nearest of that command's options or the command
/// that has it, and where the options are listed.
int usage_error(const CLI::App& app, const CLI::ParseError& e, int argc, char** argv) {
  const CLI::App* sub = nullptr;
  std::string commands;
  for (const CLI::App* s : app.get_subcommands({})) {
    if (argc > 1 && s->get_name() == argv[1]) sub = s;
    commands += (commands.empty() ? "" : ", ") + s->get_name();
  }
  if (!sub) {
    std::cerr << "error: " << (argc > 1 ? std::string(e.what()) : "a command is required: " + commands)
              << " (moldfill --help)\n";
    return 1;
  }
  const std::string where = "moldfill " + sub->get_name();
  std::string unknown, extra, hints;
  if (dynamic_cast<const CLI::ExtrasError*>(&e) != nullptr) {
    // the arguments CLI11 left over, in the order given (each matched once: a word may also be a
    // value that was parsed)
    std::vector<std::string> left = app.remaining(true);
    const std::vector<std::string> known = long_options(*sub);
    bool value_of_unknown = false;  // the word after an unknown option is taken as its value
    bool after_dashes = false;      // after "--" every word is a plain argument
    for (int i = 2; i < argc; ++i) {
      const std::string token = argv[i];
      const bool was_value = std::exchange(value_of_unknown, false);
      const auto at = std::find(left.begin(), left.end(), token);
      if (!after_dashes && token == "--") {
        after_dashes = true;
        if (at != left.end()) left.erase(at);
        continue;
      }
      if (at == left.end()) continue;
      left.erase(at);
      const bool option = !after_dashes && token.size() >= 2 && token[0] == '-' &&
                          !std::isdigit(static_cast<unsigned char>(token[1])) && token[1] != '.';
      if (!option) {
        if (!was_value) extra += (extra.empty() ? "'" : ", '") + token + "'";
        continue;
      }
      value_of_unknown = token.find('=') == std::string::npos;
      const std::string name = token.substr(0, token.find('='));
      unknown += (unknown.empty() ? "'" : ", '") + name + "'";
      // an option of another command, exactly; else the nearest of this command's (2 edits for
      // long names, 1 for short ones: --at is not a typo of --set)
      std::string owners;
      for (const CLI::App* other : app.get_subcommands({}))
        if (other != sub && other->get_option_no_throw(name) != nullptr)
          owners += (owners.empty() ? "" : ", ") + other->get_name();
      if (!owners.empty()) {
        hints += "; " + name + " is an option of moldfill " + owners;
        continue;
      }
      std::string best;
      std::size_t best_d = name.size() >= 8 ? 3 : 2;
      for (const auto& k : known)
        if (const std::size_t d = edit_distance(name, k); d < best_d) best_d = d, best = k;
      if (!best.empty()) hints += "; did you mean " + best + "?";
    }
  }
  std::string what = e.what();
  if (!unknown.empty() || !extra.empty()) {
    what = unknown.empty() ? "" : "unknown option " + unknown + hints;
    if (!extra.empty()) what += (what.empty() ? "" : "; ") + std::string("unexpected argument ") + extra;
  }
  std::cerr << "error: " << where << ": " << what << " (" << where << " --help lists its options)\n";
  return 1;
}

int run_main(int argc, char** argv) {
  CLI::App app{"moldfill: 2D mold filling by a particle-laden polymer melt (inertia-free Stokes flow)"};
  app.set_version_flag("--version",
                       "moldfill " + std::string(moldfill::version) + " (" + moldfill::git_commit + ")");
  app.require_subcommand(1);

  // run
  auto* run = app.add_subcommand("run", "run a case (a YAML file or a built-in case name)");
  std::string run_case_arg = "quick";
  std::vector<std::string> sets;
  moldfill::app::RunOptions opt;
  std::string restart;
  run->add_option("CASE", run_case_arg, "YAML case file or built-in case name (see `moldfill cases`)")
      ->capture_default_str();
  run->add_option("-o,--outdir", opt.outdir, "output directory (default: out/<case name>)");
  run->add_option("--set", sets, "override a case key: --set key.path=value (repeatable)")
      ->allow_extra_args(false)
      ->type_name("KEY=VALUE");
  run->add_option("--restart", restart, "continue from a checkpoint (a file, a run directory or DIR/latest)");
  run->add_option("--threads", opt.threads, "cores to use (>= 1; from 2 the solver runs in two processes)")
      ->transform(integer_in(1, 1 << 16))
      ->capture_default_str();
  run->add_flag("--overwrite", opt.overwrite, "replace an existing output directory");
  run->add_flag("--quiet", opt.quiet, "print only errors");

  // check
  auto* check = app.add_subcommand("check", "validate a case and print it resolved");
  std::string check_case_arg;
  std::vector<std::string> check_sets;
  check->add_option("CASE", check_case_arg, "YAML case file or built-in case name")->required();
  check->add_option("--set", check_sets, "override a case key as run does: --set key.path=value (repeatable)")
      ->allow_extra_args(false)
      ->type_name("KEY=VALUE");

  // cases
  auto* cases = app.add_subcommand("cases", "list the built-in cases");

  // ensemble
  auto* ensemble =
      app.add_subcommand("ensemble", "one case per seed and a Snakemake workflow that runs them");
  moldfill::app::EnsembleOptions eopt;
  ensemble->add_option("CASE", eopt.case_arg, "YAML case file or built-in case name")->required();
  ensemble->add_option("--seeds", eopt.seeds, "number of seeds N")
      ->transform(integer_in(1, moldfill::app::kMaxSeed))
      ->required();
  ensemble->add_option("--first-seed", eopt.first_seed, "the first seed S (S + N - 1 the last)")
      ->transform(integer_in(1, moldfill::app::kMaxSeed))
      ->capture_default_str();
  ensemble->add_option("-o", eopt.dir, "the ensemble's directory")->required();
  ensemble->add_option("--set", eopt.sets, "override a case key: --set key.path=value (repeatable)")
      ->allow_extra_args(false)
      ->type_name("KEY=VALUE");

  // analyze, figures
  std::string outdir, compare, ensemble_dir;
  auto* analyze = app.add_subcommand("analyze", "the paper's findings in numbers for a finished run");
  auto* figures = app.add_subcommand("figures", "(re)draw the figures of a finished run");
  for (auto* sub : {analyze, figures}) {
    auto* o = sub->add_option("OUTDIR", outdir, "output directory of a finished run");
    if (sub == figures) o->required();
    sub->add_option("--compare", compare, "a second run's output directory to overlay");
  }
  analyze->add_option("--ensemble", ensemble_dir,
                      "an ensemble's directory (moldfill ensemble): every finding over its seeds; with "
                      "--compare, paired with the other ensemble's seeds");
  std::vector<std::string> neat_dirs;
  analyze->add_option(
      "--neat", neat_dirs,
      "with --ensemble and --compare: a neat run (no particles) of either fluid on the ensembles' "
      "case, statement 8's level (repeatable: one per fluid)");
  moldfill::analysis::Options aopt;
  double at = 0;
  auto* at_opt = analyze->add_option("--at", at, "analysis time (an output time; default: the last one)")
                     ->transform(finite_number(0, ">="));
  analyze
      ->add_option("--profile-x", aopt.profile_x,
                   "x of the gap-wise concentration profiles (default 2 4 6 8)")
      ->delimiter(',')
      ->transform(finite_number());
  analyze->add_option("--profile-window", aopt.profile_window, "x-width of each profile's window")
      ->transform(finite_number(0, ">"))
      ->capture_default_str();
  analyze->add_option("-o,--output", aopt.write_to,
                      "directory for analysis.json, wall_arrivals.csv and figures/ (default: OUTDIR)");
  analyze->add_option("--slice-width", aopt.slice_width, "cross-section width of the newer-in-the-core test")
      ->transform(finite_number(0, ">"))
      ->capture_default_str();

  // a first word that is no command: say so (CLI11 would say "A subcommand is required")
  if (argc > 1 && argv[1][0] != '-') {
    const std::string word = argv[1];
    bool known = false;
    std::string names;
    for (const auto* sub : app.get_subcommands({})) {
      known = known || sub->get_name() == word;
      names += (names.empty() ? "" : ", ") + sub->get_name();
    }
    if (!known) {
      std::cerr << "error: '" << word << "' is not a command; the commands are " << names
                << " (moldfill --help)\n";
      return 1;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    return usage_error(app, e, argc, argv);
  }

  if (*run) {
    const moldfill::sim::Case c = moldfill::io::load_case(run_case_arg, sets);
    if (opt.outdir.empty() && restart.empty()) opt.outdir = "out/" + c.name;  // a restart: the checkpoint's
    if (!restart.empty()) opt.restart = restart;
    for (const auto& w : moldfill::io::case_warnings(c)) std::cerr << "warning: " << w << "\n";
    return moldfill::app::run_case(c, opt);
  }
  if (*check) {
    const moldfill::sim::Case c = moldfill::io::load_case(check_case_arg, check_sets);
    // constructing the simulation draws the particle placements: a set that cannot be drawn is an error
    const moldfill::sim::Simulation probe(c);
    for (const auto& w : moldfill::io::case_warnings(c)) std::cerr << "warning: " << w << "\n";
    std::cout << moldfill::io::dump_case(c);
    return 0;
  }
  if (*cases) {
    const auto list = moldfill::io::builtin_cases();
    std::size_t width = 0;
    for (const auto& b : list) width = std::max(width, b.name.size());
    for (const auto& b : list)
      std::cout << b.name << std::string(width + 2 - b.name.size(), ' ') << b.description << "\n";
    return 0;
  }
  if (*ensemble) return moldfill::app::ensemble_command(eopt);
  if (*analyze && (ensemble_dir.empty() == outdir.empty()))
    throw std::invalid_argument(outdir.empty() ? "analyze: give a run's OUTDIR or --ensemble DIR"
                                               : "analyze: give either OUTDIR or --ensemble DIR, not both");
  if (*analyze && !ensemble_dir.empty()) {
    if (*at_opt) aopt.at = at;
    return moldfill::app::ensemble_analyze_command(
        ensemble_dir, compare.empty() ? std::nullopt : std::optional<std::string>(compare), aopt, neat_dirs);
  }
  if (*analyze && !neat_dirs.empty())
    throw std::invalid_argument(
        "analyze: --neat belongs to --ensemble DIR --compare OTHER_DIR (statement 8 over "
        "the seeds); for one run, give the neat run as --compare");
  // analyze and figures read a run that is not running (the lock), and what they write into a
  // directory is listed in its manifest
  const moldfill::io::OutputDirLock reading(outdir, /*shared=*/true);
  if (*figures) {
    const moldfill::io::ManifestScope manifest(outdir, /*create=*/true);
    return moldfill::figures::figures_command(
        outdir, compare.empty() ? std::nullopt : std::optional<std::string>(compare));
  }
  if (*at_opt) aopt.at = at;
  const moldfill::io::ManifestScope manifest(aopt.write_to.empty() ? outdir : aopt.write_to, /*create=*/true);
  return moldfill::app::analyze_command(
      outdir, compare.empty() ? std::nullopt : std::optional<std::string>(compare), aopt);
}

}  // namespace

int main(int argc, char** argv) {
  // a file-size limit (ulimit -f) makes a write fail with EFBIG, reported with the file like a full
  // disk, instead of killing the process without a word
  std::signal(SIGXFSZ, SIG_IGN);
  try {
    return run_main(argc, argv);
  } catch (const std::bad_alloc&) {
    // the time loop reports its own (with the step); here: a run's or check's set-up, or another command
    const std::string_view command = argc > 1 ? argv[1] : "";  // no allocation here
    if (command == "run" || command == "check")
      std::cerr << "error: out of memory (std::bad_alloc) while setting up: the mesh (mesh.nx × mesh.ny) or "
                   "particles.collocation_points is too large for the memory available\n";
    else
      std::cerr << "error: out of memory (std::bad_alloc) in 'moldfill " << command
                << "': it needed more memory than is available\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}
