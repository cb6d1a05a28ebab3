#pragma once
// Errors at the boundary. InputError is what a user's file, flag or value provokes: the
// program reports its message on one line and exits 3. Inside the libraries, our own
// assumptions are checked with assert.
#include <stdexcept>
#include <string>

namespace capsule {

/// Invalid user input: a bad or unreadable file, an impossible value. The message names
/// the file or quantity and what is wrong with it.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace capsule
