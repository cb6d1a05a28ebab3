#include "config.hpp"

#include <algorithm>
#include <string>
#include <vector>

#include <fmt/core.h>

#include "capsule/common/error.hpp"
#include "capsule/studies/case.hpp"

namespace capsule::cli {

namespace {

/// Every command's path under `app` ({"aero"}, {"mesh", "generate"}, ...).
void command_paths(const CLI::App& app, std::vector<std::string>& path, std::vector<std::vector<std::string>>& out) {
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
    if (sub->get_name().empty()) continue;  // an option group
    path.push_back(sub->get_name());
    out.push_back(path);
    command_paths(*sub, path, out);
    path.pop_back();
  }
}

CLI::App* command_at(CLI::App& app, const std::vector<std::string>& path) {
  CLI::App* a = &app;
  for (const auto& name : path) a = a->get_subcommand(name);
  return a;
}

/// The command being run: the chain of parsed subcommands.
std::vector<std::string> running_command(CLI::App& app) {
  std::vector<std::string> path;
  for (CLI::App* a = &app; !a->get_subcommands().empty();) {
    a = a->get_subcommands().front();
    path.push_back(a->get_name());
  }
  return path;
}

std::string command_name(const std::vector<std::string>& path) {
  std::string s = "capsule";
  for (const auto& p : path) s += " " + p;
  return s;
}

/// The option a setting's field names: its flag (--field with '-' for '_'), else the positional
/// argument of that name (the vehicle's mass_kg: --mass-kg or --mass). The body's mesh file is the positional MESH of the aerodynamic
/// commands, FILE of `mesh check` and INPUT of `mesh convert`.
CLI::Option* option_of(CLI::App& cmd, const std::string& field) {
  if (CLI::Option* o = cmd.get_option_no_throw(field_as_flag(field))) return o;
  // The vehicle's mass is --mass-kg of the flight commands, --mass of derivs and mesh check.
  if (field == "mass_kg")
    if (CLI::Option* o = cmd.get_option_no_throw("--mass")) return o;
  std::vector<std::string> names = {field};
  if (field == "mesh") names = {"mesh", "file", "input"};
  for (const auto& name : names)
    if (CLI::Option* o = cmd.get_option_no_throw(name); o && o->get_positional()) return o;
  return nullptr;
}

void apply_config(CLI::App& app, const std::string& file) {
  std::vector<std::vector<std::string>> commands;
  std::vector<std::string> scratch;
  command_paths(app, scratch, commands);
  const std::vector<std::string> running = running_command(app);
  const studies::CommandConfig config = studies::read_command_config(file, commands);

  // Checked first, all of them, so that a file with an error changes nothing.
  struct Target {
    const studies::ConfigSetting* setting;
    CLI::Option* option;
  };
  std::vector<Target> targets;
  for (const studies::ConfigSetting& s : config.settings) {
    const std::vector<std::string>& path = s.command.empty() ? running : s.command;
    CLI::App* cmd = command_at(app, path);
    CLI::Option* o = option_of(*cmd, s.field);
    if (o == nullptr || !o->get_configurable()) {
      const std::string what = s.command.empty() ? "takes no such value" : "has no such flag";
      throw InputError(fmt::format("{}: {}: `{}` {} ({}; see `{} --help`)", s.where, s.key, command_name(path), what,
                                   field_as_flag(s.field), command_name(path)));
    }
    if (o->get_expected_min() == 0 && (s.values.size() != 1 || (s.values[0] != "true" && s.values[0] != "false")))
      throw InputError(fmt::format("{}: {}: {} is a switch: give true or false", s.where, s.key, field_as_flag(s.field)));
    if (path != running) continue;  // another command's section: checked, not applied
    for (const Target& t : targets)
      if (t.option == o)
        throw InputError(fmt::format("{}: {}: {} is given twice in the file (also as {} at {})", s.where, s.key,
                                     field_as_flag(s.field), t.setting->key, t.setting->where));
    targets.push_back({&s, o});
  }
  for (const Target& t : targets) {
    CLI::Option* o = t.option;
    const studies::ConfigSetting& s = *t.setting;
    if (o->count() > 0) continue;  // the command line overrides the file
    try {
      if (o->get_expected_min() == 0) {
        o->add_result(o->get_flag_value(field_as_flag(s.field).substr(2), s.values[0]));
      } else if (o->get_items_expected_max() == 1 && s.values.size() > 1) {
        std::string joined;
        for (const auto& v : s.values) joined += (joined.empty() ? "" : ",") + v;
        o->add_result(joined);
      } else {
        o->add_result(s.values);
      }
      o->run_callback();
    } catch (const CLI::ParseError& e) {
      throw InputError(fmt::format("{}: {}: {}", s.where, s.key, e.what()));
    } catch (const InputError& e) {
      // A flag's own check (e.g. --threads) names the flag; the file's key is what the user wrote.
      throw InputError(fmt::format("{}: {}: {}", s.where, s.key, e.field().empty() ? e.what() : e.message()));
    }
  }
}

}  // namespace

void add_config_option(CLI::App& app) {
  app.add_option_function<std::string>(
         "--config", [&app](const std::string& file) { apply_config(app, file); },
         "read the case and flags from a TOML file (docs/config.md); flags on the command line override it")
      ->type_name("FILE");
}

}  // namespace capsule::cli
