#pragma once
// The flag a library's InputError names on the command line: its field as apps/main.cpp prints it
// (capsule::field_as_flag). A test of a library's refusal checks the field, not the words.
#include <exception>
#include <string>

#include "capsule/common/error.hpp"

/// The flag of the InputError `f` throws; "(no field) what()" for one without a field, "(not an
/// InputError) what()" for another exception, "(no throw)" when it returns.
template <class F>
std::string flag_of(F&& f) {
  try {
    f();
  } catch (const capsule::InputError& e) {
    return e.field().empty() ? std::string("(no field) ") + e.what() : capsule::field_as_flag(e.field());
  } catch (const std::exception& e) {
    return std::string("(not an InputError) ") + e.what();
  }
  return "(no throw)";
}
