#include "capsule/aero/daveml.hpp"
#include "capsule/aero/table.hpp"

// AeroTable::read, the one entry for table files: it sits above both formats so that neither
// format's file includes the other's header.
namespace capsule::aero {

AeroTable AeroTable::read(const std::filesystem::path& path) {
  if (is_daveml_file(path)) return DaveMLModel::read(path).to_aero_table();
  return read_csv(path);
}

}  // namespace capsule::aero
