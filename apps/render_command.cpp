// capsule render: a PNG pressure map (and optionally the surface for ParaView) of one case.
#include <cctype>
#include <cmath>
#include <filesystem>
#include <memory>
#include <charconv>
#include <string_view>
#include <tuple>

#include <fmt/core.h>

#include "capsule/common/angles.hpp"
#include "capsule/aero/coefficients.hpp"
#include "capsule/aero/render.hpp"
#include "capsule/aero/solver.hpp"
#include "capsule/aero/vtk.hpp"
#include "capsule/common/error.hpp"
#include "cli.hpp"
#include "commands.hpp"

namespace capsule::cli {
namespace {

namespace fs = std::filesystem;

struct RenderArgs {
  AeroOptions aero;
  double alpha_deg = 0.0;
  double beta_deg = 0.0;
  std::string view = "oblique";
  std::string projection = "ortho";
  std::string size = "1200x900";
  std::string field = "cp";
  std::string colormap = "turbo";
  std::string background = "white";
  fs::path output;
  fs::path vtk;
  bool json = false;
};

std::string lower_extension(const fs::path& p) {
  std::string e = p.extension().string();
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

/// "WxH" -> width, height (InputError naming --size otherwise; the range is checked by
/// RenderOptions::validate).
std::pair<int, int> parse_size(const std::string& text) {
  const auto fail = [&] {
    return InputError("--size: '" + text + "' is not WIDTHxHEIGHT in pixels (e.g. 1200x900)");
  };
  const auto x = text.find_first_of("xX");
  if (x == std::string::npos) throw fail();
  auto number = [&](std::string_view part) {
    while (!part.empty() && std::isspace(static_cast<unsigned char>(part.front()))) part.remove_prefix(1);
    while (!part.empty() && std::isspace(static_cast<unsigned char>(part.back()))) part.remove_suffix(1);
    int v = 0;
    const auto [ptr, ec] = std::from_chars(part.data(), part.data() + part.size(), v);
    if (part.empty() || part.size() > 6 || ec != std::errc() || ptr != part.data() + part.size() || v < 0) throw fail();
    return v;
  };
  const std::string_view all(text);
  return {number(all.substr(0, x)), number(all.substr(x + 1))};
}

std::string cg_text(const AeroOptions& o, const aero::AeroCase& c) {
  if (o.moments_about_nose()) return "ref. nose";
  const Eigen::Vector3d& p = c.ref.point_B;
  return fmt::format("CG ({:.3f}, {:.3f}, {:.3f}) m", p.x(), p.y(), p.z());
}

void run_render(const RenderArgs& a) {
  if (lower_extension(a.output) != ".png") throw UsageError("-o " + a.output.string() + ": the picture is a .png file");
  if (!a.vtk.empty() && !aero::is_vtk_extension(a.vtk))
    throw UsageError("--vtk " + a.vtk.string() + ": the surface file is .vtp (VTK XML) or .vtk (legacy)");
  if (!std::isfinite(a.alpha_deg) || std::abs(a.alpha_deg) > 180.0)
    throw InputError("--alpha-deg must be a finite angle in -180..180 deg");
  if (!std::isfinite(a.beta_deg) || std::abs(a.beta_deg) > 90.0)
    throw InputError("--beta-deg must be a finite angle in -90..90 deg");

  aero::RenderOptions ro;
  std::tie(ro.width, ro.height) = parse_size(a.size);
  ro.view = aero::parse_render_view(a.view);
  ro.projection = aero::parse_projection(a.projection);
  ro.field = aero::parse_render_field(a.field);
  ro.colormap = aero::parse_colormap(a.colormap);
  ro.dark_background = a.background == "dark";
  ro.validate();

  const aero::AeroCase c = a.aero.aero_case();
  const geometry::Mesh mesh = a.aero.mesh();
  const aero::NewtonianSolver solver(mesh, a.aero.shadow_options());
  const aero::Attitude att{a.alpha_deg * kDeg, a.beta_deg * kDeg};
  const aero::ShadowMask mask = solver.shadow(att);
  const double cp_max = aero::cp_max(c.flow);
  const double cp_lee = c.model.leeward[0].cp(c.flow);

  const std::string body = a.aero.shape.empty() ? fs::path(a.aero.mesh_file).filename().string() : a.aero.shape;
  ro.title = fmt::format("{}   M {:g}   alpha {:g} deg   beta {:g} deg   {}   Cp_max {} ({:.4f})", body,
                         c.flow.mach, a.alpha_deg, a.beta_deg, cg_text(a.aero, c),
                         aero::to_string(c.flow.cp_max_law), cp_max);
  std::string what = ro.field == aero::RenderField::cp
                         ? fmt::format("Cp = Cp_max sin^2; grey: shadowed or leeward, Cp {:g} ({})", cp_lee,
                                       aero::to_string(c.model.leeward[0]))
                     : ro.field == aero::RenderField::wetted_fraction ? std::string("wetted fraction of each panel")
                                                                      : std::string("parts");
  ro.subtitle = fmt::format("{} view, {}  |  {}  |  shadow {}  |  {} panels", aero::to_string(ro.view),
                            aero::to_string(ro.projection), what, aero::to_string(solver.options()),
                            solver.panels().size());

  const aero::RenderResult r = aero::render_case(solver, mask, c.flow, c.model, ro);
  std::size_t wetted_panels = 0;
  for (float f : mask.wetted_fraction(solver.panels())) wetted_panels += f > 0.0f;
  aero::write_png(a.output, r.image);

  if (!a.vtk.empty()) {
    const std::vector<double> cp = aero::panel_cp(solver.panels(), mask, c.flow, c.model);
    const std::vector<float> w = mask.wetted_fraction(solver.panels());
    aero::VtkCaseInfo info;
    info.title = ro.title;
    info.values = {{"mach", c.flow.mach},           {"gamma", c.flow.gamma},         {"cp_max", cp_max},
                   {"cp_leeward", cp_lee},          {"alpha_deg", a.alpha_deg},      {"beta_deg", a.beta_deg},
                   {"cg_x_m", c.ref.point_B.x()},   {"cg_y_m", c.ref.point_B.y()},   {"cg_z_m", c.ref.point_B.z()}};
    aero::write_surface_vtk(a.vtk, mesh, solver.panels(), cp, w, info);
  }

  if (a.json) {
    nlohmann::json j = {{"file", a.output.string()},
                        {"width", r.image.width},
                        {"height", r.image.height},
                        {"field", aero::to_string(ro.field)},
                        {"value_min", r.value_min},
                        {"value_max", r.value_max},
                        {"view", aero::to_string(ro.view)},
                        {"projection", aero::to_string(ro.projection)},
                        {"colormap", aero::to_string(ro.colormap)},
                        {"case",
                         {{"body", body},
                          {"mach", c.flow.mach},
                          {"gamma", c.flow.gamma},
                          {"cp_max_law", aero::to_string(c.flow.cp_max_law)},
                          {"cp_max", cp_max},
                          {"leeward", aero::to_string(c.model.leeward[0])},
                          {"cp_leeward", cp_lee},
                          {"shadow", aero::to_string(solver.options())},
                          {"alpha_deg", a.alpha_deg},
                          {"beta_deg", a.beta_deg},
                          {"cg_m", a.aero.moments_about_nose() ? nlohmann::json(nullptr) : vector_json(c.ref.point_B)},
                          {"panels", solver.panels().size()},
                          {"wetted_panels", wetted_panels}}}};
    if (!a.vtk.empty()) j["vtk_file"] = a.vtk.string();
    print_json(j);
    return;
  }
  const char* range_of = ro.field == aero::RenderField::cp ? " over the wetted panels" : "";
  fmt::print("{} -> {} ({}x{}, {} view, {})\n", body, a.output.string(), r.image.width, r.image.height,
             aero::to_string(ro.view), aero::to_string(ro.projection));
  fmt::print("  {} {:.4f} .. {:.4f}{}; Cp_max {:.5f} ({}), M {:g}, alpha {:g} deg, beta {:g} deg\n",
             aero::to_string(ro.field), r.value_min, r.value_max, range_of, cp_max,
             aero::to_string(c.flow.cp_max_law), c.flow.mach, a.alpha_deg, a.beta_deg);
  if (!a.vtk.empty()) fmt::print("  surface -> {}\n", a.vtk.string());
}

}  // namespace

void add_render_command(CLI::App& app) {
  const auto [r, args] =
      add_command(app, "render", "render a pressure map (Cp, wetted fraction or parts) to PNG", run_render);
  args->aero.reference_required = false;  // a picture of Cp needs no reference area or length
  args->aero.add_to(*r);
  r->add_option("--alpha-deg", args->alpha_deg, "angle of attack, deg")->required();
  r->add_option("--beta-deg", args->beta_deg, "sideslip angle, deg")->capture_default_str();
  r->add_option("--view", args->view,
                "freestream (looking downstream along -v), side (from +y_B, nose left) or oblique")
      ->check(CLI::IsMember({"freestream", "side", "oblique"}))
      ->capture_default_str();
  r->add_option("--projection", args->projection, "ortho or perspective")
      ->check(CLI::IsMember({"ortho", "orthographic", "perspective"}))
      ->capture_default_str();
  r->add_option("--size", args->size, "picture size WIDTHxHEIGHT, pixels")->capture_default_str();
  r->add_option("--field", args->field, "cp, wetted-fraction or parts")
      ->check(CLI::IsMember({"cp", "wetted-fraction", "parts"}))
      ->capture_default_str();
  r->add_option("--colormap", args->colormap, "turbo or viridis")
      ->check(CLI::IsMember({"turbo", "viridis"}))
      ->capture_default_str();
  r->add_option("--background", args->background, "white or dark")
      ->check(CLI::IsMember({"white", "dark"}))
      ->capture_default_str();
  r->add_option("-o,--output", args->output, "output picture, .png")->required();
  r->add_option("--vtk", args->vtk, "also write the surface with per-cell Cp, wetted fraction, part, normal (.vtp or .vtk)");
  add_json_flag(*r, args->json);
}

}  // namespace capsule::cli
