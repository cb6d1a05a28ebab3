#pragma once
// The what-if job (docs/whatif.md): reads a what-if case (capsule/studies/case.hpp), runs its
// sweep (run_whatif) and its deorbit variations (run_deorbit_study), and writes into one folder
// whatif.csv, whatif_cm_alpha.csv, whatif_deorbit.csv, the gnuplot figures (whatif_trim.png,
// whatif_cg_map*.png, whatif_cm_alpha.png, whatif_deorbit.png) and whatif.json, the data first,
// each file whole or absent (temporary and rename).
//
// Errors: capsule::InputError naming the case file and its key (the reader's), or about the
// field "output" (the folder: not creatable, not writable, a figure gnuplot could not draw).
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "capsule/studies/case.hpp"
#include "capsule/studies/whatif.hpp"

namespace capsule::studies {

struct WhatIfRequest {
  std::string case_file;
  std::string out_dir;                ///< empty: the case file's stem, in the current folder
  bool plots = true;                  ///< false: the tables and the JSON only
  std::vector<std::string> command;   ///< the command line, recorded in whatif.json
  int threads = 1;                    ///< the worker threads, recorded in whatif.json
  WhatIfProgress progress;            ///< after each point of the sweep; may be empty
};

struct WhatIfRun {
  Case c;
  std::string title;                  ///< the case's title, else the file's stem
  std::filesystem::path dir;
  std::optional<WhatIfResult> result;  ///< when the case has a [body]
  std::vector<DeorbitPoint> deorbit;   ///< when it has a [deorbit]
  nlohmann::json json;                 ///< whatif.json's contents
  std::vector<std::string> outputs;    ///< the files written, whatif.json last
  double elapsed_s = 0.0;              ///< the computation, the outputs aside
};

/// What a what-if case computes, without files: its sweep (run_whatif, when it has a [body]) and
/// its deorbit variations (run_deorbit_study, when it has a [deorbit]).
struct WhatIfComputation {
  std::optional<WhatIfResult> result;
  std::vector<DeorbitPoint> deorbit;
  double elapsed_s = 0.0;  ///< the computation's wall time, s
};
/// Computes an already-read what-if case (read_case or read_case_text with CaseJob::whatif).
/// InputError "FILE: [section] key: message" (Case::file; whatif_message's words) for a value
/// the sweep or the deorbit study refuses; a message already naming the file is kept whole.
WhatIfComputation compute_whatif(const Case& c, const WhatIfProgress& progress = {});

/// Reads the case file, prepares the folder, computes (compute_whatif) and writes the outputs.
WhatIfRun run_whatif_job(const WhatIfRequest& request);

/// Up to `n` indices spread evenly over 0..size-1 (all of them when size <= n).
std::vector<std::size_t> spread(std::size_t size, std::size_t n);

}  // namespace capsule::studies
