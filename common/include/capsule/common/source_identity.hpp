#pragma once
// The identity of the source the program was built from, computed at build time by
// cmake/source_identity.cmake (which says exactly what it covers):
//   "<git revision, 12 hex>"              a git tree whose program sources are unchanged;
//   "<revision>-dirty+<source hash>"      a git tree with changes in them;
//   "src+<source hash>"                   no git (a tarball);
// the source hash being 16 hex digits of a SHA-256 over the program sources' paths and contents.
// It is what `capsule version` prints beside the version, what the JSON of a command recording its
// version carries as "source_identity", and what the database's resume hash folds in
// (docs/database.md).
//
// Its own library (capsule::source_identity), one translation unit, so that a new identity
// recompiles that file only and relinks only what links it.
#include <string_view>

namespace capsule {

std::string_view source_identity();

}  // namespace capsule
