#include "capsule/aero/render.hpp"

#include <algorithm>
#include <atomic>
#include <cassert>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <utility>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "capsule/common/angles.hpp"
#include "capsule/common/atomic_file.hpp"
#include "capsule/common/error.hpp"
#include "capsule/common/input_file.hpp"
#include "capsule/common/names.hpp"
#include "capsule/geometry/ray_scene.hpp"
#include "capsule/geometry/transform.hpp"
#include "png_codec.hpp"

namespace capsule::aero {
namespace {

/// Perspective: 30 deg vertical field of view, a moderate lens (little distortion, still
/// visibly perspective).
constexpr double kPerspectiveHalfFovRad = 15.0 * kDeg;
/// Shading: ambient share of the colour, so faces turned away from the light keep their
/// hue readable; the rest is Lambert (n . l) from a light at the camera.
constexpr double kAmbient = 0.42;

using Bgr = std::array<std::uint8_t, 3>;

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

Eigen::Vector3d orthogonal_up(const Eigen::Vector3d& forward) {
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitZ().dot(forward) * forward;
  if (up.norm() < 1e-3) up = Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitX().dot(forward) * forward;
  return up.normalized();
}

// ---- drawing helpers -----------------------------------------------------------------

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

struct Style {
  cv::Scalar background, text, frame;
  double ui_scale = 1.0;  ///< 1 at a 900-pixel-high picture
  int thin = 1;  ///< stroke of ticks and the subtitle
  int bold = 2;  ///< stroke of the title and the field's name
};

cv::Size text_size(const std::string& s, double scale, int thickness, int* baseline = nullptr) {
  int b = 0;
  const cv::Size sz = cv::getTextSize(s, kFont, scale, thickness, &b);
  if (baseline) *baseline = b;
  return sz;
}

/// Largest scale <= `scale` at which `s` fits in `max_width` pixels.
constexpr double kMinFontScale = 0.3;  ///< smaller Hershey text is not legible

double fit_scale(const std::string& s, double scale, int thickness, int max_width) {
  while (scale > kMinFontScale && text_size(s, scale, thickness).width > max_width) scale *= 0.95;
  return std::max(scale, kMinFontScale);
}

/// Drops trailing " | "-separated items until `s` fits at the smallest legible scale.
std::string fit_items(std::string s, int thickness, int max_width) {
  for (std::size_t cut; text_size(s, kMinFontScale, thickness).width > max_width && (cut = s.rfind(" | ")) != std::string::npos;) {
    s.resize(cut);
    while (!s.empty() && s.back() == ' ') s.pop_back();
  }
  return s;
}

void put(cv::Mat& img, const std::string& s, cv::Point org, double scale, const cv::Scalar& color, int thickness) {
  cv::putText(img, s, org, kFont, scale, color, thickness, cv::LINE_AA);
}

std::string format_number(double v, int decimals) {
  if (std::abs(v) < 0.5 * std::pow(10.0, -decimals)) v = 0.0;  // no "-0.00"
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", std::max(0, decimals), v);
  return buf;
}

/// 1, 2 or 5 times a power of ten, near range / 5.
double nice_step(double range) {
  const double raw = range / 5.0;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double n = raw / mag;
  return (n < 1.5 ? 1.0 : n < 3.0 ? 2.0 : n < 7.0 ? 5.0 : 10.0) * mag;
}

cv::Scalar scalar(const Bgr& c) { return cv::Scalar(c[0], c[1], c[2]); }

}  // namespace

// ---- names ---------------------------------------------------------------------------

namespace {

// Each value's names, in any case; the first is the one printed.
constexpr std::array<Named<RenderView>, 4> kViewNames{
    {{RenderView::freestream, "freestream"}, {RenderView::freestream, "free-stream"}, {RenderView::side, "side"},
     {RenderView::oblique, "oblique"}}};
constexpr std::array<Named<Projection>, 3> kProjectionNames{
    {{Projection::orthographic, "orthographic"}, {Projection::orthographic, "ortho"},
     {Projection::perspective, "perspective"}}};
constexpr std::array<Named<RenderField>, 5> kFieldNames{
    {{RenderField::cp, "cp"}, {RenderField::wetted_fraction, "wetted-fraction"},
     {RenderField::wetted_fraction, "wetted_fraction"}, {RenderField::parts, "parts"}, {RenderField::parts, "part"}}};
constexpr std::array<Named<ColorMap>, 2> kColorMapNames{{{ColorMap::turbo, "turbo"}, {ColorMap::viridis, "viridis"}}};

// The value `text` names (in any case); InputError of `field` for another text, with the choices.
template <class E, std::size_t N>
E parse_name(std::string_view text, const std::array<Named<E>, N>& names, std::string_view field,
             const std::string& what, const std::string& choices) {
  if (const std::optional<E> v = value_named(lower(text), names)) return *v;
  throw InputError(field, "unknown " + what + " '" + std::string(text) + "' (use " + choices + ")");
}

}  // namespace

RenderView parse_render_view(std::string_view text) {
  return parse_name(text, kViewNames, "view", "view", "freestream, side or oblique");
}
Projection parse_projection(std::string_view text) {
  return parse_name(text, kProjectionNames, "projection", "projection", "ortho or perspective");
}
RenderField parse_render_field(std::string_view text) {
  return parse_name(text, kFieldNames, "field", "field", "cp, wetted-fraction or parts");
}
ColorMap parse_colormap(std::string_view text) {
  return parse_name(text, kColorMapNames, "colormap", "colour map", "turbo or viridis");
}
std::string to_string(RenderView v) { return name_of(v, kViewNames, "?"); }
std::string to_string(Projection p) { return name_of(p, kProjectionNames, "perspective"); }
std::string to_string(RenderField f) { return name_of(f, kFieldNames, "?"); }
std::string to_string(ColorMap c) { return name_of(c, kColorMapNames, "viridis"); }

// ---- camera --------------------------------------------------------------------------

void Camera::ray(double sx, double sy, Eigen::Vector3d& origin_B, Eigen::Vector3d& dir_B) const {
  if (projection == Projection::orthographic) {
    origin_B = eye_B + (sx * aspect * half_height_m) * right_B + (sy * half_height_m) * up_B;
    dir_B = forward_B;
  } else {
    origin_B = eye_B;
    dir_B = (forward_B + (sx * aspect * tan_half_fov_y) * right_B + (sy * tan_half_fov_y) * up_B).normalized();
  }
}

Eigen::Vector3d view_direction_B(RenderView view, const Attitude& attitude) {
  const Eigen::Vector3d v = geometry::velocity_direction_B(attitude.alpha_rad, attitude.beta_rad);
  switch (view) {
    case RenderView::freestream: return -v;
    case RenderView::side: return -Eigen::Vector3d::UnitY();
    case RenderView::oblique: {
      const Eigen::Vector3d to_eye = 0.80 * v + 0.50 * Eigen::Vector3d::UnitY() + 0.30 * Eigen::Vector3d::UnitZ();
      return -to_eye.normalized();
    }
  }
  return -v;
}

Camera frame_camera(std::span<const Eigen::Vector3d> points_B, RenderView view, Projection projection,
                    const Attitude& attitude, double aspect, double margin) {
  if (points_B.empty()) throw InputError("render: nothing to frame (no panels)");
  if (!std::isfinite(aspect) || !(aspect > 0.0)) throw InputError("render: the viewport's aspect must be positive");
  Camera cam;
  cam.projection = projection;
  cam.aspect = aspect;
  cam.forward_B = view_direction_B(view, attitude);
  cam.up_B = orthogonal_up(cam.forward_B);
  cam.right_B = cam.forward_B.cross(cam.up_B).normalized();

  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = Eigen::Vector3d::Constant(-INFINITY);
  for (const auto& p : points_B) {
    const Eigen::Vector3d q(p.dot(cam.right_B), p.dot(cam.up_B), p.dot(cam.forward_B));
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  const Eigen::Vector3d mid = 0.5 * (lo + hi);
  const Eigen::Vector3d target = mid.x() * cam.right_B + mid.y() * cam.up_B + mid.z() * cam.forward_B;
  const double diag = std::max((hi - lo).norm(), 1e-9);
  const double fill = 1.0 - margin;
  if (projection == Projection::orthographic) {
    const double half_w = 0.5 * (hi.x() - lo.x()), half_h = 0.5 * (hi.y() - lo.y());
    cam.half_height_m = std::max({half_h, half_w / aspect, 1e-9}) / fill;
    cam.eye_B = target - (0.5 * (hi.z() - lo.z()) + diag) * cam.forward_B;
  } else {
    cam.tan_half_fov_y = std::tan(kPerspectiveHalfFovRad);
    const double tx = cam.tan_half_fov_y * aspect * fill, ty = cam.tan_half_fov_y * fill;
    double D = 0.0;
    for (const auto& p : points_B) {
      const Eigen::Vector3d r = p - target;
      const double a = std::abs(r.dot(cam.right_B)), b = std::abs(r.dot(cam.up_B)), z = r.dot(cam.forward_B);
      // The point projects at a / (D + z) <= tx (and b / (D + z) <= ty), in front of the eye.
      D = std::max({D, a / tx - z, b / ty - z, -z + 1e-3 * diag});
    }
    cam.eye_B = target - D * cam.forward_B;
  }
  return cam;
}

// ---- options, colours ----------------------------------------------------------------

void RenderOptions::validate() const {
  if (width < 160 || height < 120 || width > 8192 || height > 8192)
    throw InputError("size", std::to_string(width) + "x" + std::to_string(height) +
                     ": width 160..8192 and height 120..8192 pixels");
  if (supersample < 1 || supersample > 4)
    throw InputError("supersample", "must be 1..4 (got " + std::to_string(supersample) + ")");
}

std::array<std::array<std::uint8_t, 3>, 256> colormap_lut(ColorMap map) {
  cv::Mat ramp(256, 1, CV_8UC1);
  for (int i = 0; i < 256; ++i) ramp.at<std::uint8_t>(i, 0) = static_cast<std::uint8_t>(i);
  cv::Mat colored;
  cv::applyColorMap(ramp, colored, map == ColorMap::turbo ? cv::COLORMAP_TURBO : cv::COLORMAP_VIRIDIS);
  std::array<std::array<std::uint8_t, 3>, 256> lut{};
  for (int i = 0; i < 256; ++i) {
    const cv::Vec3b c = colored.at<cv::Vec3b>(i, 0);
    lut[i] = {c[0], c[1], c[2]};
  }
  return lut;
}

std::array<std::uint8_t, 3> part_color(ColorMap map, geometry::Part p) {
  // Turbo's ends are very dark: sample it inside [0.08, 0.92] so every part stays vivid.
  const double lo = map == ColorMap::turbo ? 0.08 : 0.0, hi = map == ColorMap::turbo ? 0.92 : 1.0;
  const double t = lo + (hi - lo) * static_cast<double>(part_index(p)) / (kNumParts - 1);
  return colormap_lut(map)[static_cast<std::size_t>(std::lround(255.0 * t))];
}

// ---- rendering -----------------------------------------------------------------------

RenderResult render_field(const Panels& panels, const geometry::RayScene& scene, const Attitude& attitude,
                          std::span<const double> values, std::span<const float> wetted_fraction,
                          const RenderOptions& options) {
  options.validate();
  const std::size_t n = panels.size();
  if (values.size() != n)
    throw InputError("render: " + std::to_string(values.size()) + " values for " + std::to_string(n) + " panels");
  if (!wetted_fraction.empty() && wetted_fraction.size() != n)
    throw InputError("render: " + std::to_string(wetted_fraction.size()) + " wetted fractions for " +
                     std::to_string(n) + " panels");
  const bool grey_unwetted = options.field == RenderField::cp && !wetted_fraction.empty();
  auto coloured = [&](std::size_t p) { return !grey_unwetted || wetted_fraction[p] > 0.0f; };

  RenderResult res;
  // The colour bar's range.
  double vmin = INFINITY, vmax = -INFINITY;
  for (std::size_t p = 0; p < n; ++p) {
    if (!coloured(p) || !std::isfinite(values[p])) continue;
    vmin = std::min(vmin, values[p]);
    vmax = std::max(vmax, values[p]);
  }
  if (!(vmin <= vmax)) vmin = vmax = 0.0;  // nothing coloured
  res.value_min = vmin;
  res.value_max = vmax;

  // Layout: a title band on top, the colour bar on the right, the body in the rest.
  const int W = options.width, H = options.height;
  Style st;
  st.ui_scale = std::min(H / 900.0, W / 1200.0);
  st.thin = st.ui_scale >= 1.6 ? 2 : 1;
  st.bold = st.thin + (st.ui_scale >= 0.7 ? 1 : 0);
  st.background = options.dark_background ? cv::Scalar(38, 34, 30) : cv::Scalar(255, 255, 255);
  st.text = options.dark_background ? cv::Scalar(235, 235, 235) : cv::Scalar(25, 25, 25);
  st.frame = options.dark_background ? cv::Scalar(200, 200, 200) : cv::Scalar(60, 60, 60);
  const int margin = std::max(4, static_cast<int>(std::lround(0.015 * H)));
  const int title_band = static_cast<int>(std::lround(std::max(34.0, 92.0 * st.ui_scale)));
  const int bar_band = std::max(110, static_cast<int>(std::lround(0.16 * W)));
  res.viewport = {margin, title_band, std::max(16, W - bar_band - margin), std::max(16, H - title_band - margin)};
  const PixelRect& vp = res.viewport;

  std::vector<Eigen::Vector3d> points;
  points.reserve(3 * n);
  for (std::size_t i = 0; i < panels.size(); ++i) {
    const auto c = panels.corners_B(i);
    points.insert(points.end(), c.begin(), c.end());
  }
  if (points.empty()) points = panels.centroid_B;
  res.camera = frame_camera(points, options.view, options.projection, attitude,
                            static_cast<double>(vp.width) / vp.height);
  const Camera& cam = res.camera;

  // Panel of each mesh triangle.
  std::uint32_t max_tri = 0;
  for (std::uint32_t t : panels.triangle) max_tri = std::max(max_tri, t);
  std::vector<std::int32_t> panel_of_triangle(n ? max_tri + 1 : 0, -1);
  for (std::size_t p = 0; p < n; ++p) panel_of_triangle[panels.triangle[p]] = static_cast<std::int32_t>(p);

  // Flat colour of each panel.
  const auto lut = colormap_lut(options.colormap);
  std::vector<Bgr> panel_color(n);
  for (std::size_t p = 0; p < n; ++p) {
    if (options.field == RenderField::parts) {
      panel_color[p] = part_color(options.colormap, panels.part[p]);
    } else if (!coloured(p)) {
      panel_color[p] = kNotWettedGrey;
    } else {
      const double t = vmax > vmin ? std::clamp((values[p] - vmin) / (vmax - vmin), 0.0, 1.0) : 0.5;
      panel_color[p] = lut[static_cast<std::size_t>(std::lround(255.0 * (std::isfinite(t) ? t : 0.0)))];
    }
  }

  // A directional light at the camera, a little up and to the left of it.
  const Eigen::Vector3d to_light = (-cam.forward_B + 0.35 * cam.up_B - 0.25 * cam.right_B).normalized();
  const Bgr bg = {static_cast<std::uint8_t>(st.background[0]), static_cast<std::uint8_t>(st.background[1]),
                  static_cast<std::uint8_t>(st.background[2])};

  cv::Mat img(H, W, CV_8UC3, st.background);
  res.panel.assign(static_cast<std::size_t>(W) * H, -1);
  const int k = options.supersample;
  const bool ortho = cam.projection == Projection::orthographic;
  std::atomic<std::size_t> rays{0};

  tbb::parallel_for(tbb::blocked_range<int>(0, vp.height), [&](const tbb::blocked_range<int>& rows) {
    const std::size_t per_row = static_cast<std::size_t>(vp.width) * k * k;
    std::vector<Eigen::Vector3f> origins(per_row), dirs(ortho ? 1 : per_row);
    std::vector<std::optional<geometry::RayHit>> hits(per_row);
    if (ortho) dirs[0] = cam.forward_B.cast<float>();
    for (int py = rows.begin(); py != rows.end(); ++py) {
      // Samples of this row, ordered (pixel, sub-row, sub-column).
      std::size_t s = 0;
      for (int px = 0; px < vp.width; ++px)
        for (int j = 0; j < k; ++j)
          for (int i = 0; i < k; ++i, ++s) {
            const double sx = 2.0 * (px + (i + 0.5) / k) / vp.width - 1.0;
            const double sy = 1.0 - 2.0 * (py + (j + 0.5) / k) / vp.height;
            Eigen::Vector3d o, d;
            cam.ray(sx, sy, o, d);
            origins[s] = o.cast<float>();
            if (!ortho) dirs[s] = d.cast<float>();
          }
      scene.intersect(origins, dirs, 0.0f, hits);
      rays += per_row;
      cv::Vec3b* out = img.ptr<cv::Vec3b>(vp.y + py) + vp.x;
      std::int32_t* panel_row = res.panel.data() + static_cast<std::size_t>(vp.y + py) * W + vp.x;
      for (int px = 0; px < vp.width; ++px) {
        double acc[3] = {0, 0, 0};
        for (int q = 0; q < k * k; ++q) {
          const std::size_t si = static_cast<std::size_t>(px) * k * k + q;
          const auto& h = hits[si];
          std::int32_t p = -1;
          if (h && h->triangle < panel_of_triangle.size()) p = panel_of_triangle[h->triangle];
          if (q == (k / 2) * k + k / 2) panel_row[px] = p;
          if (p < 0) {
            for (int c = 0; c < 3; ++c) acc[c] += bg[c];
            continue;
          }
          double shade = 1.0;
          if (options.shading) {
            const Eigen::Vector3d& nrm = panels.normal_B[p];
            const Eigen::Vector3d d = ortho ? cam.forward_B : dirs[si].cast<double>();
            const Eigen::Vector3d facing = nrm.dot(d) < 0.0 ? nrm : Eigen::Vector3d(-nrm);
            shade = kAmbient + (1.0 - kAmbient) * std::max(0.0, facing.dot(to_light));
          }
          const Bgr& col = panel_color[p];
          for (int c = 0; c < 3; ++c) acc[c] += shade * col[c];
        }
        for (int c = 0; c < 3; ++c)
          out[px][c] = static_cast<std::uint8_t>(std::clamp(std::lround(acc[c] / (k * k)), 0L, 255L));
      }
    }
  });
  res.rays = rays;

  // ---- colour bar (or the parts legend) ----
  const double tick_scale = 0.62 * st.ui_scale;
  const double label_scale = 0.75 * st.ui_scale;
  const int bar_x0 = vp.x + vp.width + static_cast<int>(std::lround(0.12 * bar_band));
  const int bar_w = std::max(14, static_cast<int>(std::lround(0.16 * bar_band)));
  const int bar_h = static_cast<int>(std::lround(0.66 * vp.height));
  const int bar_y0 = vp.y + (vp.height - bar_h) / 2;
  const int label_h = text_size("0", tick_scale, st.thin).height;
  std::string field_label = options.field == RenderField::cp                ? "Cp"
                            : options.field == RenderField::wetted_fraction ? "wetted"
                                                                             : "part";
  if (options.field == RenderField::parts) {
    // One swatch per part present.
    std::array<bool, kNumParts> present{};
    for (std::size_t p = 0; p < n; ++p) present[part_index(panels.part[p])] = true;
    int y = bar_y0;
    put(img, field_label, {bar_x0, y - label_h}, label_scale, st.text, st.bold);
    const int sw = std::max(12, static_cast<int>(std::lround(24 * st.ui_scale)));
    res.colorbar = {bar_x0, y, sw, 0};
    for (geometry::Part part : geometry::kAllParts) {
      if (!present[part_index(part)]) continue;
      cv::rectangle(img, cv::Rect(bar_x0, y, sw, sw), scalar(part_color(options.colormap, part)), cv::FILLED);
      cv::rectangle(img, cv::Rect(bar_x0, y, sw, sw), st.frame, 1);
      const std::string name(geometry::to_string(part));
      const double s = fit_scale(name, tick_scale, st.thin, W - (bar_x0 + sw + 8) - 2);
      put(img, name, {bar_x0 + sw + 8, y + sw / 2 + label_h / 2}, s, st.text, st.thin);
      y += sw + sw / 2;
    }
    res.colorbar.height = y - res.colorbar.y;
  } else {
    res.colorbar = {bar_x0, bar_y0, bar_w, bar_h};
    for (int r = 0; r < bar_h; ++r) {
      const double t = bar_h > 1 ? 1.0 - static_cast<double>(r) / (bar_h - 1) : 0.5;
      const std::size_t idx = vmax > vmin ? static_cast<std::size_t>(std::lround(255.0 * t)) : 128;
      cv::line(img, {bar_x0, bar_y0 + r}, {bar_x0 + bar_w - 1, bar_y0 + r}, scalar(lut[idx]));
    }
    cv::rectangle(img, cv::Rect(bar_x0 - 1, bar_y0 - 1, bar_w + 2, bar_h + 2), st.frame, 1);
    // Ticks: both ends exactly (the range of the field), nice numbers between them.
    const double range = vmax - vmin;
    const double step = range > 0 ? nice_step(range) : 1.0;
    const int decimals = range > 0 ? std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9))) : 3;
    auto y_of = [&](double v) {
      const double t = range > 0 ? (v - vmin) / range : 0.5;
      return bar_y0 + static_cast<int>(std::lround((1.0 - t) * (bar_h - 1)));
    };
    auto tick = [&](double v, const std::string& text, bool major) {
      const int y = y_of(v);
      const int len = std::max(4, bar_w / (major ? 2 : 3));
      cv::line(img, {bar_x0 + bar_w, y}, {bar_x0 + bar_w + len, y}, st.frame, 1, cv::LINE_AA);
      put(img, text, {bar_x0 + bar_w + len + 5, y + label_h / 2}, tick_scale, st.text, st.thin);
    };
    const int end_decimals = range > 0 ? decimals + 1 : 3;
    tick(vmax, format_number(vmax, end_decimals), true);
    if (range > 0) {
      tick(vmin, format_number(vmin, end_decimals), true);
      for (double v = std::ceil(vmin / step) * step; v < vmax; v += step) {
        const int y = y_of(v);
        if (std::abs(y - y_of(vmin)) < 1.6 * label_h || std::abs(y - y_of(vmax)) < 1.6 * label_h) continue;
        tick(v, format_number(v, decimals), false);
      }
    }
    put(img, field_label, {bar_x0, bar_y0 - label_h - 6}, label_scale, st.text, st.bold);
    if (grey_unwetted) {
      const int sw = bar_w;
      const int y = bar_y0 + bar_h + 2 * label_h;
      cv::rectangle(img, cv::Rect(bar_x0, y, sw, sw), scalar(kNotWettedGrey), cv::FILLED);
      cv::rectangle(img, cv::Rect(bar_x0 - 1, y - 1, sw + 2, sw + 2), st.frame, 1);
      const double s = fit_scale("not wetted", tick_scale, st.thin, W - (bar_x0 + sw + 8) - 2);
      put(img, "not wetted", {bar_x0 + sw + 8, y + sw / 2 + label_h / 2}, s, st.text, st.thin);
    }
  }

  // ---- title ----
  const double title_scale = fit_scale(options.title, 0.9 * st.ui_scale, st.bold, W - 2 * margin);
  const int title_h = text_size("Ag", title_scale, st.bold).height;
  const int y1 = margin + title_h + static_cast<int>(std::lround(4 * st.ui_scale));
  if (!options.title.empty()) put(img, options.title, {margin, y1}, title_scale, st.text, st.bold);
  std::string sub = options.subtitle;
  if (sub.empty()) {
    sub = to_string(options.view) + " view, " + to_string(options.projection) + "; ";
    sub += options.field == RenderField::cp                ? "pressure coefficient Cp (grey: shadowed or leeward)"
           : options.field == RenderField::wetted_fraction ? "wetted fraction of each panel"
                                                           : "parts";
  }
  sub = fit_items(sub, st.thin, W - 2 * margin);
  const double sub_scale = fit_scale(sub, 0.62 * st.ui_scale, st.thin, W - 2 * margin);
  const int sub_h = text_size("Ag", sub_scale, st.thin).height;
  put(img, sub, {margin, y1 + sub_h + static_cast<int>(std::lround(14 * st.ui_scale))}, sub_scale, st.text, st.thin);

  res.image.width = W;
  res.image.height = H;
  res.image.bgr.assign(img.data, img.data + static_cast<std::size_t>(W) * H * 3);
  return res;
}

std::vector<double> field_values(RenderField field, const Panels& panels, const ShadowMask& mask,
                                 const FlowCondition& flow, const PressureModel& model) {
  switch (field) {
    case RenderField::cp: return panel_cp(panels, mask, flow, model);
    case RenderField::wetted_fraction: {
      const std::vector<float> w = mask.wetted_fraction(panels);
      return {w.begin(), w.end()};
    }
    case RenderField::parts: {
      std::vector<double> v(panels.size());
      for (std::size_t p = 0; p < panels.size(); ++p) v[p] = static_cast<double>(part_index(panels.part[p]));
      return v;
    }
  }
  return {};
}

RenderResult render_case(const NewtonianSolver& solver, const ShadowMask& mask, const FlowCondition& flow,
                         const PressureModel& model, const RenderOptions& options) {
  const std::vector<double> values = field_values(options.field, solver.panels(), mask, flow, model);
  const std::vector<float> wetted = mask.wetted_fraction(solver.panels());
  return render_field(solver.panels(), solver.scene(), mask.attitude, values, wetted, options);
}

// ---- files ---------------------------------------------------------------------------
// OpenCV's image codecs (cv::imencode / cv::imdecode) live in the capsule_png_codec module,
// loaded on the first picture written or read (png_codec.hpp): libopencv_imgcodecs brings
// some 140 shared libraries that commands making no picture should not load.

void write_png(const std::filesystem::path& path, const Image& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.bgr.size() != static_cast<std::size_t>(image.width) * image.height * 3)
    throw InputError(path.string() + ": cannot write an empty or inconsistent image");
  std::vector<std::uint8_t> png;
  std::string why;
  if (!detail::encode_png(image.bgr.data(), image.width, image.height, png, why))
    throw InputError(path.string() + ": PNG encoding failed: " + why);

  capsule::write_file_atomically(path, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
}

Image read_png(const std::filesystem::path& path) {
  const std::string bytes = read_input_file(path, "image file", kMaxTableFileBytes);
  detail::DecodedImage d;
  std::string why;
  if (!detail::decode_image(bytes, d, why)) throw InputError(path.string() + ": not a readable 8-bit image (" + why + ")");
  Image img;
  img.width = d.width;
  img.height = d.height;
  img.bgr = std::move(d.bgr);
  return img;
}

}  // namespace capsule::aero
