#include "capsule/common/budget.hpp"

#include <string>

#include "capsule/common/error.hpp"

namespace capsule {

double& RunBudget::operator[](BudgetKind k) {
  switch (k) {
    case BudgetKind::rows: return rows;
    case BudgetKind::files: return files;
    case BudgetKind::samples: return samples;
    case BudgetKind::points: return points;
  }
  return rows;
}

double RunBudget::operator[](BudgetKind k) const { return const_cast<RunBudget&>(*this)[k]; }

RunBudget& run_budget() {
  static RunBudget budget;
  return budget;
}

std::string_view to_string(BudgetKind kind) {
  switch (kind) {
    case BudgetKind::rows: return "rows";
    case BudgetKind::files: return "files";
    case BudgetKind::samples: return "samples";
    case BudgetKind::points: return "points";
  }
  return "rows";
}

void check_budget(BudgetKind kind, double count, std::string_view field, std::string_view what) {
  const double limit = run_budget()[kind];
  if (count <= limit) return;
  const std::string name(to_string(kind));
  throw InputError(field, rounded_text(count) + " " + name + " (" + std::string(what) + ") exceed the run budget of " +
                              rounded_text(limit) + " " + name + "; --max-" + name + " N raises it");
}

}  // namespace capsule
