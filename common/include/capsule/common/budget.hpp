#pragma once
// The size of one run (issue 16): a command refuses up front, before it computes or writes
// anything, work or output whose size would exceed these limits, with one line naming the flag
// or key that asked for it and the limit. The limits are generous for the studies capsule is
// for (README, "Limits") and are there against a typing slip that would fill the disk or the
// memory for hours (`--alpha-deg 0:1:1e-6`, `pitch --output-interval-s 1e-6`). The program's
// --max-rows, --max-files, --max-samples and --max-points raise them deliberately.
#include <string_view>

namespace capsule {

enum class BudgetKind {
  rows,     ///< coefficient rows: attitudes x Mach numbers x CGs (aero, tables, databases)
  files,    ///< files one run writes (a database's per-CG tables, a what-if's)
  samples,  ///< rows of a time history (pitch, point-mass entry)
  points,   ///< what-if points: the sweep's grid times its CGs
};

struct RunBudget {
  double rows = 2e6;
  double files = 1e3;
  double samples = 1e7;
  double points = 1e5;
  double& operator[](BudgetKind k);
  double operator[](BudgetKind k) const;
};

/// The process's budget: RunBudget's defaults until the program sets it from its flags.
RunBudget& run_budget();

/// Throws capsule::InputError about `field` when `count` exceeds the budget of `kind`: "COUNT
/// KIND (WHAT) exceed the run budget of LIMIT; --max-KIND N raises it". A NaN count exceeds it.
void check_budget(BudgetKind kind, double count, std::string_view field, std::string_view what);

/// "rows", "files", "samples", "points".
std::string_view to_string(BudgetKind kind);

}  // namespace capsule
