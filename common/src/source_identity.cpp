#include "capsule/common/source_identity.hpp"

// Written by cmake/source_identity.cmake at every build (rewritten only when it changes).
#include "capsule/source_identity.inc"

namespace capsule {

std::string_view source_identity() { return CAPSULE_SOURCE_IDENTITY; }

}  // namespace capsule
