#pragma once
// Registration of the subcommands. Each `add_*` attaches its subcommand to `app` and the
// callback that runs it; callbacks throw capsule::InputError (exit 3) or cli::UsageError
// (exit 2) and print on stdout only on success.
#include <CLI/CLI.hpp>

namespace capsule::cli {

void add_mesh_commands(CLI::App& app);
void add_render_command(CLI::App& app);
void add_version_command(CLI::App& app);
void add_aero_commands(CLI::App& app);
void add_flight_commands(CLI::App& app);
void add_entry_command(CLI::App& app);  ///< called by add_flight_commands
void add_stability_commands(CLI::App& app);
void add_tunnel_command(CLI::App& app);
void add_pitch_command(CLI::App& app);
void add_database_command(CLI::App& app);
void add_whatif_command(CLI::App& app);
void add_report_command(CLI::App& app);

}  // namespace capsule::cli
