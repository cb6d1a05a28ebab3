// Pressure-map pictures and surface files: the PNG has the requested size, the colour
// bar's range is the case's Cp range, the picture is not uniform, the stagnation point of
// a sphere seen from the free stream is at the centre, the parts field shows the parts;
// the VTK files carry the per-cell arrays exactly. Pixel statistics, never file bytes.
// The program itself (capsule::test::capsule_exe()) loads OpenCV's image codecs only to make a picture.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <set>
#include <sstream>
#include <string>

#include "capsule/common/angles.hpp"
#include "capsule/aero/cases.hpp"
#include "capsule/aero/coefficients.hpp"
#include "capsule/aero/render.hpp"
#include "capsule/aero/solver.hpp"
#include "capsule/aero/vtk.hpp"
#include "capsule/common/error.hpp"
#include "capsule/geometry/shapes.hpp"
#include "capsule/geometry/transform.hpp"
#include "../support/run_program.hpp"
#include "../input_error_flag.hpp"

using capsule::kDeg;
using namespace capsule;
using namespace capsule::aero;
namespace fs = std::filesystem;

namespace {

using capsule::test::slurp;

// This file's scratch folder (tests/support/run_program.hpp: removed when the test ends).
const fs::path& scratch_dir() { return capsule::test::scratch_dir("render"); }

double luminance(const std::array<std::uint8_t, 3>& bgr) { return 0.114 * bgr[0] + 0.587 * bgr[1] + 0.299 * bgr[2]; }

struct PixelStats {
  std::size_t n = 0;
  double mean = 0, stddev = 0;
  std::size_t distinct = 0;
  std::size_t neutral = 0;  ///< B = G = R within 1 (grey)
};

/// Statistics of the pixels where `select(x, y)` holds.
template <class Select>
PixelStats stats(const Image& img, Select select) {
  PixelStats s;
  double sum = 0, sum2 = 0;
  std::set<std::uint32_t> colours;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      if (!select(x, y)) continue;
      const auto c = img.at(x, y);
      const double l = luminance(c);
      sum += l;
      sum2 += l * l;
      ++s.n;
      colours.insert(c[0] | (c[1] << 8) | (c[2] << 16));
      if (std::abs(c[0] - c[1]) <= 1 && std::abs(c[1] - c[2]) <= 1) ++s.neutral;
    }
  if (s.n) {
    s.mean = sum / s.n;
    s.stddev = std::sqrt(std::max(0.0, sum2 / s.n - s.mean * s.mean));
  }
  s.distinct = colours.size();
  return s;
}

/// Min and max of cp over the panels with wetted fraction > 0.
std::pair<double, double> wetted_range(const std::vector<double>& cp, const std::vector<float>& w) {
  double lo = INFINITY, hi = -INFINITY;
  for (std::size_t i = 0; i < cp.size(); ++i)
    if (w[i] > 0.0f) {
      lo = std::min(lo, cp[i]);
      hi = std::max(hi, cp[i]);
    }
  return {lo, hi};
}

}  // namespace

TEST_CASE("render: gemini at 17 deg, PNG round trip, colour-bar range is the case's Cp range", "[render]") {
  const geometry::Mesh mesh = geometry::generate_shape("gemini", {}, geometry::Resolution{64, 0.0});
  const NewtonianSolver solver(mesh);
  const AeroCase c = case_preset("gemini");
  const Attitude att{17.0 * kDeg, 0.0};
  const ShadowMask mask = solver.shadow(att);
  const std::vector<double> cp = panel_cp(solver.panels(), mask, c.flow, c.model);
  const std::vector<float> w = mask.wetted_fraction(solver.panels());

  RenderOptions ro;
  ro.width = 800;  // not the default, so the size is really the requested one
  ro.height = 560;
  ro.title = "gemini  M 20  alpha 17 deg  beta 0 deg  CG (-1.145, 0, 0.038) m  Cp_max modified";
  const auto view = GENERATE(RenderView::oblique, RenderView::freestream, RenderView::side);
  ro.view = view;
  CAPTURE(to_string(view));
  const RenderResult r = render_case(solver, mask, c.flow, c.model, ro);

  const fs::path png = scratch_dir() / ("gemini_17_" + to_string(view) + ".png");
  write_png(png, r.image);
  REQUIRE(fs::exists(png));
  const Image back = read_png(png);
  CHECK(back.width == 800);
  CHECK(back.height == 560);
  // No temporary file is left beside it.
  for (const auto& e : fs::directory_iterator(scratch_dir()))
    CHECK(e.path().filename().string().find(".tmp-") == std::string::npos);

  // The colour bar's range is the min..max of Cp over the wetted panels, computed by the
  // same arithmetic: equal to rounding.
  constexpr double kRangeTol = 1e-12;
  const auto [lo, hi] = wetted_range(cp, w);
  CHECK(r.value_min == Approx(lo).margin(kRangeTol));
  CHECK(r.value_max == Approx(hi).epsilon(kRangeTol));
  // And it is the physical range: [Cp_leeward, Cp_max max sin^2]. The low end is a grazing
  // facing panel: next to the facing boundary, adjacent panel normals differ by at most
  // one azimuthal step 2 pi / 64 ~ 0.1 rad, so sin(theta) < 0.1 and Cp < 1.84 * 0.01.
  constexpr double kGrazingCp = 0.02;
  const double cpm = cp_max(c.flow), lee = c.model.leeward[0].cp(c.flow);
  const Eigen::Vector3d v = geometry::velocity_direction_B(att.alpha_rad, att.beta_rad);
  double max_s2 = 0;
  for (std::size_t i = 0; i < solver.panels().size(); ++i)
    if (w[i] == 1.0f) max_s2 = std::max(max_s2, std::pow(std::max(0.0, solver.panels().normal_B[i].dot(v)), 2));
  CHECK(r.value_max == Approx(cpm * max_s2).epsilon(kRangeTol));
  CHECK(r.value_min >= lee);
  CHECK(r.value_min < lee + kGrazingCp);

  // Pixel statistics of the picture read back: it equals the rendered buffer (PNG is
  // lossless), the body is far from uniform, and the leeward afterbody is grey.
  const PixelStats all_rendered = stats(r.image, [](int, int) { return true; });
  const PixelStats all_back = stats(back, [](int, int) { return true; });
  CHECK(all_back.mean == Approx(all_rendered.mean).epsilon(1e-12));
  CHECK(all_back.stddev == Approx(all_rendered.stddev).epsilon(1e-12));
  auto on_body = [&](int x, int y) { return r.panel[static_cast<std::size_t>(y) * r.image.width + x] >= 0; };
  const PixelStats body = stats(back, on_body);
  CAPTURE(body.n, body.stddev, body.distinct, body.neutral);
  // Luminance thresholds: turbo spans ~30..230 in luminance and the shading another
  // factor 0.42..1, so a Cp map over 0..1.8 has a spread of several tens; 15 is far
  // below that and far above a flat image (0).
  constexpr double kMinBodyLumaStd = 15.0;
  constexpr std::size_t kMinDistinctColours = 200;  // 256 map entries x shading levels
  CHECK(body.stddev > kMinBodyLumaStd);
  CHECK(body.distinct > kMinDistinctColours);
  if (view != RenderView::freestream) CHECK(body.neutral > body.n / 20);  // leeward afterbody seen

  // Auto-framing: the body spans most of the viewport along its longer image extent.
  int x0 = r.image.width, x1 = -1, y0 = r.image.height, y1 = -1;
  for (int y = 0; y < r.image.height; ++y)
    for (int x = 0; x < r.image.width; ++x)
      if (on_body(x, y)) x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  const double fill = std::max(double(x1 - x0 + 1) / r.viewport.width, double(y1 - y0 + 1) / r.viewport.height);
  constexpr double kMinFill = 0.85;  // the framing margin is 6 %; pixels and facets take a little more
  CHECK(fill > kMinFill);

  // The colour bar's column shows the colour map: its top row is the map's top colour.
  const auto lut = colormap_lut(ro.colormap);
  const int cx = r.colorbar.x + r.colorbar.width / 2;
  CHECK(r.image.at(cx, r.colorbar.y) == lut[255]);
  CHECK(r.image.at(cx, r.colorbar.y + r.colorbar.height - 1) == lut[0]);
}

TEST_CASE("render: the freestream view of a sphere has its stagnation point at the image centre", "[render]") {
  const geometry::Mesh mesh = geometry::generate_shape("sphere", {}, geometry::Resolution{64, 0.0});
  const NewtonianSolver solver(mesh);
  FlowCondition flow;
  flow.mach = 10.0;
  const PressureModel model;
  const Attitude att{17.0 * kDeg, 5.0 * kDeg};  // off-axis on purpose: the camera follows v_B
  const ShadowMask mask = solver.shadow(att);

  RenderOptions ro;
  ro.width = 640;
  ro.height = 480;
  ro.view = RenderView::freestream;
  ro.projection = GENERATE(Projection::orthographic, Projection::perspective);
  ro.shading = false;  // flat colours: a pixel of the top colour is a panel at the top of the bar
  ro.supersample = 1;
  CAPTURE(to_string(ro.projection));
  const RenderResult r = render_case(solver, mask, flow, model, ro);

  CHECK(r.value_max <= cp_max(flow));
  const auto top = colormap_lut(ro.colormap)[255];
  double sx = 0, sy = 0;
  std::size_t n = 0;
  for (int y = r.viewport.y; y < r.viewport.y + r.viewport.height; ++y)
    for (int x = r.viewport.x; x < r.viewport.x + r.viewport.width; ++x)
      if (r.image.at(x, y) == top) sx += x, sy += y, ++n;
  REQUIRE(n > 0);
  const double cx = r.viewport.x + 0.5 * r.viewport.width, cy = r.viewport.y + 0.5 * r.viewport.height;
  const double off = std::hypot(sx / n - cx, sy / n - cy) / r.viewport.height;
  CAPTURE(n, sx / n, sy / n, cx, cy);
  // The top colour covers the panels within ~3 deg of the best-facing one, whose centroid
  // lies within one panel (2 pi R / 64 ~ 0.1 R) of the stagnation point; the sphere's
  // diameter fills 0.94 of the viewport height, so one panel is ~5 % of it.
  constexpr double kStagnationOffTol = 0.05;
  CHECK(off < kStagnationOffTol);
}

namespace {

/// Pixels of each part's flat colour in the viewport, and their mean x.
struct PartPixels {
  std::map<geometry::Part, std::size_t> count;
  std::map<geometry::Part, double> mean_x;
};
PartPixels part_pixels(const RenderResult& r, ColorMap map) {
  PartPixels out;
  for (geometry::Part p : geometry::kAllParts) {
    const auto col = part_color(map, p);
    double sx = 0;
    std::size_t n = 0;
    for (int y = r.viewport.y; y < r.viewport.y + r.viewport.height; ++y)
      for (int x = r.viewport.x; x < r.viewport.x + r.viewport.width; ++x)
        if (r.image.at(x, y) == col) sx += x, ++n;
    out.count[p] = n;
    out.mean_x[p] = n ? sx / n : 0.0;
  }
  return out;
}

}  // namespace

TEST_CASE("render: the parts field from the side shows the parts, nose on the left", "[render]") {
  // gemini-stepped carries three parts (heat_shield, afterbody, base) and its flat base is
  // edge-on from the side, so it shows two there; apollo (four parts: heat shield,
  // shoulder torus, afterbody cone, base) shows at least three.
  const std::string shape = GENERATE(std::string("gemini-stepped"), std::string("apollo"));
  const std::size_t expected_parts = shape == "apollo" ? 3 : 2;
  CAPTURE(shape);
  const geometry::Mesh mesh = geometry::generate_shape(shape, {}, geometry::Resolution{64, 0.0});
  const NewtonianSolver solver(mesh);
  const AeroCase c = case_preset("gemini");
  const ShadowMask mask = solver.shadow({17.0 * kDeg, 0.0});

  RenderOptions ro;
  ro.width = 900;
  ro.height = 600;
  ro.view = RenderView::side;
  ro.field = RenderField::parts;
  ro.shading = false;  // flat colours: a pixel of a part's colour belongs to that part
  ro.supersample = 1;
  const RenderResult r = render_case(solver, mask, c.flow, c.model, ro);
  const PartPixels px = part_pixels(r, ro.colormap);

  // A part counts as shown with 200 pixels: the thinnest one seen (gemini's heat shield,
  // edge-on, ~0.05 of the body length wide over the full height) covers thousands.
  constexpr std::size_t kMinPartPixels = 200;
  std::size_t shown = 0;
  for (const auto& [p, n] : px.count) {
    CAPTURE(geometry::to_string(p), n);
    if (n >= kMinPartPixels) ++shown;
  }
  CHECK(shown >= expected_parts);
  // The side view looks along -y_B: the heat shield (nose, +x_B) is on the left.
  REQUIRE(px.count.at(geometry::Part::heat_shield) >= kMinPartPixels);
  REQUIRE(px.count.at(geometry::Part::afterbody) >= kMinPartPixels);
  CHECK(px.mean_x.at(geometry::Part::heat_shield) < px.mean_x.at(geometry::Part::afterbody));
  // The colour bar range of the parts field: the part indices present.
  CHECK(r.value_min == 0.0);
  CHECK(r.value_max == 3.0);

  // The wetted-fraction field: centroid shadowing gives 0 or 1, and both occur.
  ro.field = RenderField::wetted_fraction;
  const RenderResult rw = render_case(solver, mask, c.flow, c.model, ro);
  CHECK(rw.value_min == 0.0);
  CHECK(rw.value_max == 1.0);
}

TEST_CASE("render: camera views and framing", "[render]") {
  const Attitude att{17.0 * kDeg, 0.0};
  const Eigen::Vector3d v = geometry::velocity_direction_B(att.alpha_rad, att.beta_rad);
  constexpr double kTol = 1e-12;
  CHECK((view_direction_B(RenderView::freestream, att) + v).norm() < kTol);
  CHECK((view_direction_B(RenderView::side, att) + Eigen::Vector3d::UnitY()).norm() < kTol);
  // The oblique view looks from upstream.
  CHECK(view_direction_B(RenderView::oblique, att).dot(v) < -0.5);

  const std::vector<Eigen::Vector3d> pts = {{0, -1, -1}, {0, 1, 1}, {-2, 0, 0}, {0, 0, 0}};
  for (Projection proj : {Projection::orthographic, Projection::perspective}) {
    const Camera cam = frame_camera(pts, RenderView::oblique, proj, att, 4.0 / 3.0);
    CAPTURE(to_string(proj));
    CHECK(cam.right_B.cross(cam.up_B).dot(-cam.forward_B) == Approx(1.0));
    // Every point projects inside the viewport.
    for (const auto& p : pts) {
      double sx, sy;
      if (proj == Projection::orthographic) {
        sx = (p - cam.eye_B).dot(cam.right_B) / (cam.aspect * cam.half_height_m);
        sy = (p - cam.eye_B).dot(cam.up_B) / cam.half_height_m;
      } else {
        const Eigen::Vector3d d = p - cam.eye_B;
        const double z = d.dot(cam.forward_B);
        REQUIRE(z > 0);
        sx = d.dot(cam.right_B) / z / (cam.aspect * cam.tan_half_fov_y);
        sy = d.dot(cam.up_B) / z / cam.tan_half_fov_y;
      }
      CHECK(std::abs(sx) <= 1.0);
      CHECK(std::abs(sy) <= 1.0);
    }
  }
  CHECK_THROWS_AS(frame_camera({}, RenderView::side, Projection::orthographic, att, 1.0), InputError);
}

TEST_CASE("render: invalid options and unwritable paths are InputErrors naming them", "[render]") {
  RenderOptions ro;
  ro.width = 10;
  ro.height = 10;
  CHECK(flag_of([&] { ro.validate(); }) == "--size");
  CHECK(flag_of([&] { (void)parse_render_view("top"); }) == "--view");
  CHECK(flag_of([&] { (void)parse_render_field("mach"); }) == "--field");
  CHECK(flag_of([&] { (void)parse_colormap("jet"); }) == "--colormap");
  CHECK(parse_projection("ortho") == Projection::orthographic);
  CHECK(parse_render_field("wetted-fraction") == RenderField::wetted_fraction);

  Image img;
  img.width = 4;
  img.height = 3;
  img.bgr.assign(4 * 3 * 3, 128);
  const fs::path bad = scratch_dir() / "no_such_folder" / "x.png";
  CHECK_THROWS_AS(write_png(bad, img), InputError);
  CHECK_THROWS_WITH(write_png(bad, img), Catch::Matchers::Contains(bad.string()));
  CHECK_THROWS_WITH(read_png(scratch_dir() / "missing.png"), Catch::Matchers::Contains("missing.png"));
  // A file that is there but is no picture: the codec module's refusal, naming the file.
  const fs::path not_png = scratch_dir() / "not_a_picture.png";
  std::ofstream(not_png, std::ios::binary) << "this is not an image";
  CHECK_THROWS_AS(read_png(not_png), InputError);
  CHECK_THROWS_WITH(read_png(not_png), Catch::Matchers::Contains("not_a_picture.png"));
}

// ---- the image codecs are loaded only where a picture is made (issue 14) ---------------
// OpenCV's imgcodecs (and the ~140 shared libraries it brings: GDAL, Poppler, HDF5, ...)
// is in the capsule_png_codec module that write_png / read_png dlopen() on first use. The
// program is run with the dynamic loader's own trace (LD_DEBUG=libs, on stderr), which
// names every shared object it loads. Speed itself is measured outside the tests
// (scripts/startup-bench).

namespace {

using capsule::test::Run;

/// Runs the capsule program with `env` (NAME=value words, may be empty) before it.
Run run_program(const std::string& env, const std::string& args) {
  REQUIRE(fs::exists(capsule::test::capsule_exe()));
  return capsule::test::run_capsule(args, {.env = env, .stdout_file = {}});
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

}  // namespace

TEST_CASE("render: commands that make no picture do not load the image codecs", "[render][startup]") {
  const std::string args = GENERATE(as<std::string>{}, "version", "version --json", "mesh shapes", "atmosphere",
                                    "aero --shape sphere --segments 16 --mach 10 --ref-area 1 --ref-length 1 "
                                    "--alpha-deg 0 --json");
  CAPTURE(args);
  const Run r = run_program("LD_DEBUG=libs", args);
  REQUIRE(r.code == 0);
  // The trace is really there (else the checks below would pass on nothing).
  REQUIRE(has(r.err, "calling init:"));
  REQUIRE(has(r.err, "libc.so"));
  CHECK_FALSE(has(r.err, "libopencv_imgcodecs"));
  CHECK_FALSE(has(r.err, "capsule_png_codec"));
  CHECK_FALSE(has(r.err, "libgdal"));
}

TEST_CASE("render: the program loads the codec module for a picture and writes a PNG", "[render][startup]") {
  const fs::path png = scratch_dir() / "program_render.png";
  const Run r = run_program("LD_DEBUG=libs", "render --shape gemini --segments 24 --case gemini --alpha-deg 17 "
                                             "--size 320x240 -o " + png.string());
  REQUIRE(r.code == 0);
  CHECK(has(r.err, "capsule_png_codec"));
  CHECK(has(r.err, "libopencv_imgcodecs"));
  REQUIRE(fs::exists(png));
  const Image back = read_png(png);
  CHECK(back.width == 320);
  CHECK(back.height == 240);
  // A picture, not a blank: the body and the colour bar give many colours.
  constexpr std::size_t kMinColours = 20;  // far below a rendered Cp map's hundreds
  CHECK(stats(back, [](int, int) { return true; }).distinct > kMinColours);
}

TEST_CASE("render: a codec module that cannot be loaded is one clear error naming it", "[render][startup]") {
  const fs::path missing = scratch_dir() / "no_such_codec.so";
  const fs::path png = scratch_dir() / "never_written.png";
  const Run r = run_program("CAPSULE_PNG_CODEC=" + missing.string(),
                            "render --shape gemini --segments 16 --case gemini --alpha-deg 17 --size 320x240 -o " +
                                png.string());
  CAPTURE(r.err);
  CHECK(r.code == 1);  // not the user's input: an installation fault (internal error)
  CHECK(has(r.err, missing.string()));
  CHECK(has(r.err, "CAPSULE_PNG_CODEC"));
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  CHECK_FALSE(fs::exists(png));
  // Commands that make no picture do not need it at all.
  CHECK(run_program("CAPSULE_PNG_CODEC=" + missing.string(), "version").code == 0);
}

TEST_CASE("render: VTK surface files carry per-cell Cp, wetted fraction, part and normal", "[render][vtk]") {
  const geometry::Mesh mesh = geometry::generate_shape("gemini", {}, geometry::Resolution{32, 0.0});
  const NewtonianSolver solver(mesh);
  const AeroCase c = case_preset("gemini");
  const ShadowMask mask = solver.shadow({17.0 * kDeg, 0.0});
  const Panels& panels = solver.panels();
  const std::vector<double> cp = panel_cp(panels, mask, c.flow, c.model);
  const std::vector<float> w = mask.wetted_fraction(panels);
  std::vector<double> cp_by_triangle(mesh.num_triangles());
  for (std::size_t p = 0; p < panels.size(); ++p) cp_by_triangle[panels.triangle[p]] = cp[p];
  const std::size_t nf = mesh.num_triangles();
  const VtkCaseInfo info{"gemini M 20 alpha 17 deg", {{"mach", 20.0}, {"alpha_deg", 17.0}}};

  // The numbers after `marker` up to `end` (or nf of them).
  auto numbers_after = [](const std::string& text, const std::string& marker, const std::string& end) {
    const std::size_t a = text.find(marker);
    REQUIRE(a != std::string::npos);
    const std::size_t b0 = a + marker.size();
    const std::size_t b = end.empty() ? std::string::npos : text.find(end, b0);
    std::istringstream in(text.substr(b0, b == std::string::npos ? std::string::npos : b - b0));
    std::vector<double> out;
    for (double x; in >> x;) out.push_back(x);
    return out;
  };
  // The file's Cp between `marker` and `end`: one per triangle, each the solver's value exactly
  // (shortest round-trip text reads back exactly).
  auto check_cp = [&](const std::string& text, const std::string& marker, const std::string& end) {
    const auto cps = numbers_after(text, marker, end);
    REQUIRE(cps.size() == nf);
    for (std::size_t t = 0; t < nf; ++t) {
      CAPTURE(t);
      CHECK(cps[t] == cp_by_triangle[t]);
    }
  };

  SECTION("XML PolyData (.vtp)") {
    const fs::path f = scratch_dir() / "gemini.vtp";
    write_surface_vtk(f, mesh, panels, cp, w, info);
    const std::string s = slurp(f);
    CHECK(s.find("NumberOfPolys=\"" + std::to_string(nf) + "\"") != std::string::npos);
    CHECK(s.find("NumberOfPoints=\"" + std::to_string(mesh.num_vertices()) + "\"") != std::string::npos);
    CHECK(s.find("Name=\"part_names\"") != std::string::npos);
    CHECK(s.find("heat_shield") != std::string::npos);
    check_cp(s, "Name=\"Cp\" format=\"ascii\">", "</DataArray>");
    CHECK(numbers_after(s, "Name=\"wetted_fraction\" format=\"ascii\">", "</DataArray>").size() == nf);
    CHECK(numbers_after(s, "Name=\"part\" format=\"ascii\">", "</DataArray>").size() == nf);
    CHECK(numbers_after(s, "Name=\"normal\" NumberOfComponents=\"3\" format=\"ascii\">", "</DataArray>").size() ==
          3 * nf);
  }
  SECTION("legacy (.vtk)") {
    const fs::path f = scratch_dir() / "gemini.vtk";
    write_surface_vtk(f, mesh, panels, cp, w, info);
    const std::string s = slurp(f);
    CHECK(s.rfind("# vtk DataFile Version 3.0\n", 0) == 0);
    CHECK(s.find("heat_shield") != std::string::npos);
    CHECK(s.find("POLYGONS " + std::to_string(nf) + " " + std::to_string(4 * nf)) != std::string::npos);
    CHECK(s.find("CELL_DATA " + std::to_string(nf)) != std::string::npos);
    check_cp(s, "SCALARS Cp double 1\nLOOKUP_TABLE default\n", "SCALARS");
    CHECK(numbers_after(s, "SCALARS part int 1\nLOOKUP_TABLE default\n", "NORMALS").size() == nf);
    CHECK(numbers_after(s, "NORMALS normal double\n", "").size() == 3 * nf);
  }
  SECTION("errors") {
    CHECK_THROWS_WITH(write_surface_vtk(scratch_dir() / "gemini.txt", mesh, panels, cp, w),
                      Catch::Matchers::Contains("gemini.txt"));
    const fs::path bad = scratch_dir() / "no_such_folder" / "gemini.vtp";
    CHECK_THROWS_WITH(write_surface_vtk(bad, mesh, panels, cp, w), Catch::Matchers::Contains(bad.string()));
    CHECK_FALSE(fs::exists(bad));
  }
}
