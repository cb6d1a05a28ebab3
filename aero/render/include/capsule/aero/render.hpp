#pragma once
// Pressure-map pictures: per-panel values (Cp, wetted fraction, part) seen through a
// camera, one Embree primary ray per sample, written as PNG.
//
// OpenCV stays inside the library (render.cpp): the picture is a plain BGR byte buffer, so
// the program and the tests read pixels without OpenCV's headers or link.
//
// Frames: everything is in body axes B (docs/notation.md), metres. Views:
//  - freestream: the camera sits upstream on +v_B and looks along -v_B (the way the air
//    arrives); image up is the part of +z_B normal to the line of sight (+x_B if the line
//    of sight is along z_B).
//  - side: the camera sits on +y_B and looks along -y_B; image up is +z_B and image right
//    is -x_B, so the nose (the heat shield, +x_B) is on the LEFT and the afterbody on the
//    right; at alpha > 0 the air comes from the upper left.
//  - oblique: a three-quarter view from upstream, from +y_B and above (+z_B):
//    line of sight along -(0.80 v_B + 0.50 y_B + 0.30 z_B) normalised (36 deg off the
//    free stream at beta = 0); up as freestream.
// Projections: orthographic (parallel rays along the line of sight) or perspective
// (pinhole, 30 deg vertical field of view). The camera is framed from the panels' corners
// so the body fills the viewport with a small margin.
#include <array>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "capsule/aero/coefficients.hpp"
#include "capsule/aero/flow.hpp"
#include "capsule/aero/panels.hpp"
#include "capsule/aero/solver.hpp"

namespace capsule::geometry {
class RayScene;
}

namespace capsule::aero {

enum class RenderView { freestream, side, oblique };
enum class Projection { orthographic, perspective };
enum class RenderField { cp, wetted_fraction, parts };
enum class ColorMap { turbo, viridis };

/// "freestream" | "side" | "oblique"; "ortho" | "orthographic" | "perspective";
/// "cp" | "wetted-fraction" | "parts"; "turbo" | "viridis". Each throws capsule::InputError
/// naming the flag (--view, --projection, --field, --colormap) and the accepted words.
RenderView parse_render_view(std::string_view text);
Projection parse_projection(std::string_view text);
RenderField parse_render_field(std::string_view text);
ColorMap parse_colormap(std::string_view text);
std::string to_string(RenderView v);
std::string to_string(Projection p);
std::string to_string(RenderField f);  ///< "cp", "wetted-fraction", "parts"
std::string to_string(ColorMap c);

/// A pinhole or parallel camera in body axes. Image coordinates (sx, sy) run over [-1, 1]
/// across the viewport, sx to the right, sy up.
struct Camera {
  Projection projection = Projection::orthographic;
  Eigen::Vector3d eye_B = Eigen::Vector3d::Zero();      ///< m; orthographic: centre of the image plane
  Eigen::Vector3d forward_B = -Eigen::Vector3d::UnitX();  ///< unit line of sight
  Eigen::Vector3d right_B = Eigen::Vector3d::UnitY();     ///< unit, image right
  Eigen::Vector3d up_B = Eigen::Vector3d::UnitZ();        ///< unit, image up; right = forward x up
  double aspect = 1.0;          ///< viewport width / height
  double half_height_m = 1.0;   ///< orthographic: half the viewport's height at the body
  double tan_half_fov_y = 0.0;  ///< perspective: tan of half the vertical field of view

  /// The ray through image point (sx, sy): origin (m) and unit direction, body axes.
  void ray(double sx, double sy, Eigen::Vector3d& origin_B, Eigen::Vector3d& dir_B) const;
};

/// The unit line of sight of a view at an attitude (see the top of this file).
Eigen::Vector3d view_direction_B(RenderView view, const Attitude& attitude);

/// A camera looking along view_direction_B(view, attitude), framed so that every point of
/// `points_B` lies inside the viewport (aspect = width / height) with `margin` (fraction
/// of the half-size) to spare. Throws capsule::InputError for no points or a bad aspect.
Camera frame_camera(std::span<const Eigen::Vector3d> points_B, RenderView view, Projection projection,
                    const Attitude& attitude, double aspect, double margin = 0.06);

struct RenderOptions {
  int width = 1200;   ///< pixels, whole picture (viewport, colour bar and title)
  int height = 900;
  RenderView view = RenderView::oblique;
  Projection projection = Projection::orthographic;
  RenderField field = RenderField::cp;
  ColorMap colormap = ColorMap::turbo;
  bool dark_background = false;  ///< white by default
  /// Lambert-style shading from a light at the camera (slightly up and left of it), so
  /// the shape reads. Off: flat colours exactly from the colour map (used by tests).
  bool shading = true;
  /// k x k rays per pixel, averaged (anti-aliased edges); 1..4.
  int supersample = 2;
  std::string title;     ///< first line (ASCII; OpenCV's Hershey fonts have no Greek)
  std::string subtitle;  ///< second line; empty: the view, projection and field are described
  /// Throws capsule::InputError naming --size for sizes outside 160x120 .. 8192x8192, and
  /// for a supersample outside 1..4.
  void validate() const;
};

/// An 8-bit picture, rows top to bottom, 3 bytes per pixel in B, G, R order.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> bgr;  ///< width * height * 3
  std::array<std::uint8_t, 3> at(int x, int y) const {
    const std::size_t i = (static_cast<std::size_t>(y) * width + x) * 3;
    return {bgr[i], bgr[i + 1], bgr[i + 2]};
  }
};

/// A rectangle of the picture, pixels.
struct PixelRect {
  int x = 0, y = 0, width = 0, height = 0;
};

struct RenderResult {
  Image image;
  /// The colour bar's range: min and max of the field over the coloured panels (for Cp
  /// the panels with wetted fraction > 0; for the others all panels). Equal when the field
  /// is uniform (every panel then gets the colour map's middle colour).
  double value_min = 0.0;
  double value_max = 0.0;
  /// Per pixel (width * height, row-major): the panel seen by a ray near the pixel's
  /// centre, -1 for background and for pixels outside the viewport.
  std::vector<std::int32_t> panel;
  Camera camera;
  PixelRect viewport;  ///< where the body is drawn
  PixelRect colorbar;  ///< the colour ramp itself (value_max at the top row, value_min at the bottom)
  std::size_t rays = 0;
};

/// The colour map's 256 BGR colours (index 0 = low end), as cv::applyColorMap gives them.
std::array<std::array<std::uint8_t, 3>, 256> colormap_lut(ColorMap map);
/// The flat (unshaded) colour of part p in the parts field: the colour map sampled at
/// p / (parts - 1), so parts are far apart on the map.
std::array<std::uint8_t, 3> part_color(ColorMap map, geometry::Part p);
/// Neutral grey of panels that are not wetted (shadowed or leeward) in the Cp field.
inline constexpr std::array<std::uint8_t, 3> kNotWettedGrey = {150, 150, 150};

/// Renders per-panel `values` (panel order; Cp, wetted fraction or the part index as
/// RenderField says) over the panels of `scene`'s mesh. `wetted_fraction` (panel order)
/// decides the grey panels of the Cp field (wetted fraction 0). `attitude` orients the
/// freestream and oblique views. Pure: no file is touched. Parallel over rows (TBB).
/// Throws capsule::InputError for invalid options or sizes that do not match the panels.
RenderResult render_field(const Panels& panels, const geometry::RayScene& scene, const Attitude& attitude,
                          std::span<const double> values, std::span<const float> wetted_fraction,
                          const RenderOptions& options);

/// The per-panel values of a field at one case: Cp from panel_cp(), the dense wetted
/// fraction of the mask, or the part index (0 heat_shield .. 4 other).
std::vector<double> field_values(RenderField field, const Panels& panels, const ShadowMask& mask,
                                 const FlowCondition& flow, const PressureModel& model);

/// field_values() then render_field() with the solver's panels and scene.
RenderResult render_case(const NewtonianSolver& solver, const ShadowMask& mask, const FlowCondition& flow,
                         const PressureModel& model, const RenderOptions& options);

/// Writes `image` as PNG to a temporary file beside `path`, then renames it into place (no
/// half-written file). Throws capsule::InputError naming the path if it cannot be written.
///
/// write_png and read_png encode and decode with OpenCV's imgcodecs, which is not linked:
/// it lives in the capsule_png_codec module, dlopen()ed on the first call (the module built
/// with this library, then one beside the program; the environment variable
/// CAPSULE_PNG_CODEC names another file instead), so programs start without its ~140 shared
/// libraries. Both throw std::runtime_error naming the paths tried if it cannot be loaded.
void write_png(const std::filesystem::path& path, const Image& image);
/// Reads a PNG (or any image OpenCV reads) as 8-bit BGR. Throws capsule::InputError naming
/// the path if it is missing or unreadable.
Image read_png(const std::filesystem::path& path);

}  // namespace capsule::aero
