#pragma once
// `capsule --config FILE COMMAND ...`: the case and the command's flags from a TOML file, read by
// the case layer (studies::read_command_config, docs/config.md). Every value the file gives is
// handed to the running command's flag of that field, unless the command line gives the flag
// (the command line overrides the file). A value the command has no flag for, a section of a
// command that does not exist, or a flag of another command's section that it does not have
// is an error naming the file, the line and the key: nothing in the file is ignored.
#include <CLI/CLI.hpp>

namespace capsule::cli {

/// Registers --config on the program (the top-level app).
void add_config_option(CLI::App& app);

}  // namespace capsule::cli
