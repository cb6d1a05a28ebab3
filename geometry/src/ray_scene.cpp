#include "capsule/geometry/ray_scene.hpp"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>

#include "capsule/common/error.hpp"

namespace capsule::geometry {

namespace {

constexpr double kRayOffsetRel = 1e-5;  // of scale_m(); see ray_scene.hpp
constexpr float kInf = std::numeric_limits<float>::infinity();
// Rays per rtcOccluded1M call (12 KB on the stack); 64 to 4096 measured the same.
constexpr std::size_t kStreamChunk = 256;

const char* error_name(RTCError code) {
  switch (code) {
    case RTC_ERROR_NONE: return "no error";
    case RTC_ERROR_UNKNOWN: return "unknown error";
    case RTC_ERROR_INVALID_ARGUMENT: return "invalid argument";
    case RTC_ERROR_INVALID_OPERATION: return "invalid operation";
    case RTC_ERROR_OUT_OF_MEMORY: return "out of memory";
    case RTC_ERROR_UNSUPPORTED_CPU: return "unsupported CPU";
    case RTC_ERROR_CANCELLED: return "cancelled";
  }
  return "unknown error";
}

RTCRay make_ray(const Eigen::Vector3f& o, const Eigen::Vector3f& d, float tnear) {
  RTCRay r;
  r.org_x = o.x();
  r.org_y = o.y();
  r.org_z = o.z();
  r.tnear = tnear;
  r.dir_x = d.x();
  r.dir_y = d.y();
  r.dir_z = d.z();
  r.time = 0.0f;
  r.tfar = kInf;
  r.mask = 0xFFFFFFFFu;
  r.id = 0;
  r.flags = 0;
  return r;
}

RTCRayHit make_ray_hit(const Eigen::Vector3f& o, const Eigen::Vector3f& d, float tnear) {
  RTCRayHit rh;
  rh.ray = make_ray(o, d, tnear);
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  return rh;
}

std::optional<RayHit> to_hit(const RTCRayHit& rh) {
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
  return RayHit{rh.hit.primID, static_cast<double>(rh.ray.tfar), static_cast<double>(rh.hit.u),
                static_cast<double>(rh.hit.v)};
}

}  // namespace

struct RayScene::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  double scale_m = 0.0;

  // The device's error callback records here (it may fire on any thread).
  std::mutex error_mutex;
  std::string first_error;

  Impl() = default;
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }

  static void on_error(void* user, RTCError code, const char* message) {
    auto* self = static_cast<Impl*>(user);
    const std::lock_guard<std::mutex> lock(self->error_mutex);
    if (self->first_error.empty())
      self->first_error = std::string(error_name(code)) + (message ? std::string(": ") + message : std::string());
  }

  /// Throws std::runtime_error if Embree reported an error since the last check.
  void throw_if_error(const char* during) {
    std::string message;
    {
      const std::lock_guard<std::mutex> lock(error_mutex);
      message.swap(first_error);
    }
    if (!message.empty()) throw std::runtime_error(std::string("Embree failed while ") + during + ": " + message);
  }
};

RayScene::RayScene(const Mesh& mesh, const RaySceneOptions& options) : impl_(std::make_unique<Impl>()) {
  if (mesh.empty()) throw InputError("ray scene: the mesh has no triangles");
  const std::size_t nv = mesh.num_vertices(), nf = mesh.num_triangles();
  if (nv > std::numeric_limits<std::uint32_t>::max() || nf > std::numeric_limits<std::uint32_t>::max())
    throw InputError("ray scene: the mesh has more than 2^32 vertices or triangles");
  for (std::size_t f = 0; f < nf; ++f)
    for (std::uint32_t i : mesh.triangles[f])
      if (i >= nv)
        throw InputError("ray scene: triangle " + std::to_string(f) + " refers to vertex " + std::to_string(i) +
                         " of " + std::to_string(nv));
  const Bounds b = finite_bounds(mesh, "ray scene");
  impl_->scale_m = (b.max_B - b.min_B).norm();

  Impl& s = *impl_;
  s.device = rtcNewDevice(nullptr);
  if (!s.device)
    throw std::runtime_error(std::string("Embree failed to create a device: ") + error_name(rtcGetDeviceError(nullptr)));
  rtcSetDeviceErrorFunction(s.device, &Impl::on_error, &s);

  s.scene = rtcNewScene(s.device);
  s.throw_if_error("creating the scene");
  rtcSetSceneFlags(s.scene, options.robust ? RTC_SCENE_FLAG_ROBUST : RTC_SCENE_FLAG_NONE);
  const RTCBuildQuality quality =
      options.quality == RaySceneOptions::Quality::high ? RTC_BUILD_QUALITY_HIGH : RTC_BUILD_QUALITY_MEDIUM;
  rtcSetSceneBuildQuality(s.scene, quality);

  RTCGeometry geom = rtcNewGeometry(s.device, RTC_GEOMETRY_TYPE_TRIANGLE);
  s.throw_if_error("creating the triangle geometry");
  // Embree allocates (and pads) the buffers; the geometry is released once attached.
  auto* vb = static_cast<float*>(
      rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), nv));
  auto* ib = static_cast<std::uint32_t*>(
      rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(std::uint32_t), nf));
  if (!vb || !ib) {
    rtcReleaseGeometry(geom);
    s.throw_if_error("allocating the vertex and index buffers");
    throw std::runtime_error("Embree failed to allocate the vertex and index buffers");
  }
  for (std::size_t i = 0; i < nv; ++i)
    for (int k = 0; k < 3; ++k) vb[3 * i + k] = static_cast<float>(mesh.vertices_B[i][k]);
  for (std::size_t f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) ib[3 * f + k] = mesh.triangles[f][k];
  rtcSetGeometryBuildQuality(geom, quality);
  rtcCommitGeometry(geom);
  rtcAttachGeometry(s.scene, geom);
  rtcReleaseGeometry(geom);
  s.throw_if_error("building the triangle geometry");

  rtcCommitScene(s.scene);
  s.throw_if_error("building the BVH");
}

RayScene::~RayScene() = default;
RayScene::RayScene(RayScene&&) noexcept = default;
RayScene& RayScene::operator=(RayScene&&) noexcept = default;

double RayScene::scale_m() const { return impl_->scale_m; }
double RayScene::ray_offset_m() const { return kRayOffsetRel * impl_->scale_m; }

double ray_offset_m(const Bounds& b) { return kRayOffsetRel * (b.max_B - b.min_B).norm(); }

bool RayScene::occluded(const Eigen::Vector3d& origin_B, const Eigen::Vector3d& dir_B, double tnear_m) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRay ray = make_ray(origin_B.cast<float>(), dir_B.cast<float>(), static_cast<float>(tnear_m));
  rtcOccluded1(impl_->scene, &ctx, &ray);
  return ray.tfar < 0.0f;  // Embree sets tfar = -inf on a hit
}

void RayScene::occluded(std::span<const Eigen::Vector3f> origins_B, const Eigen::Vector3f& dir_B, float tnear_m,
                        std::span<std::uint8_t> out) const {
  if (origins_B.size() != out.size()) throw std::invalid_argument("RayScene::occluded: origins and out differ in size");
  // Streams (rtcOccluded1M) of kStreamChunk rays: measured faster than packets of 16
  // (rtcOccluded16, coherent or not) and than one rtcOccluded1 per ray (bench_rays.cpp).
  // The context stays incoherent: marking these rays coherent made the stream slower.
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRay rays[kStreamChunk];
  for (std::size_t base = 0; base < origins_B.size(); base += kStreamChunk) {
    const std::size_t m = std::min(kStreamChunk, origins_B.size() - base);
    for (std::size_t k = 0; k < m; ++k) rays[k] = make_ray(origins_B[base + k], dir_B, tnear_m);
    rtcOccluded1M(impl_->scene, &ctx, rays, static_cast<unsigned>(m), sizeof(RTCRay));
    for (std::size_t k = 0; k < m; ++k) out[base + k] = rays[k].tfar < 0.0f ? 1 : 0;
  }
}

void RayScene::occluded(std::span<const Eigen::Vector3f> origins_B, std::span<const Eigen::Vector3f> dirs_B,
                        float tnear_m, std::span<std::uint8_t> out, std::span<const float> tfar_m) const {
  if (origins_B.size() != out.size() || dirs_B.size() != out.size() || (!tfar_m.empty() && tfar_m.size() != out.size()))
    throw std::invalid_argument("RayScene::occluded: origins, dirs, out and tfar differ in size");
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRay rays[kStreamChunk];
  for (std::size_t base = 0; base < origins_B.size(); base += kStreamChunk) {
    const std::size_t m = std::min(kStreamChunk, origins_B.size() - base);
    for (std::size_t k = 0; k < m; ++k) {
      rays[k] = make_ray(origins_B[base + k], dirs_B[base + k], tnear_m);
      if (!tfar_m.empty()) rays[k].tfar = tfar_m[base + k];
    }
    rtcOccluded1M(impl_->scene, &ctx, rays, static_cast<unsigned>(m), sizeof(RTCRay));
    for (std::size_t k = 0; k < m; ++k) out[base + k] = rays[k].tfar < 0.0f ? 1 : 0;
  }
}

std::optional<RayHit> RayScene::intersect(const Eigen::Vector3d& origin_B, const Eigen::Vector3d& dir_B,
                                          double tnear_m) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh = make_ray_hit(origin_B.cast<float>(), dir_B.cast<float>(), static_cast<float>(tnear_m));
  rtcIntersect1(impl_->scene, &ctx, &rh);
  return to_hit(rh);
}

void RayScene::intersect(std::span<const Eigen::Vector3f> origins_B, std::span<const Eigen::Vector3f> dirs_B,
                         float tnear_m, std::span<std::optional<RayHit>> out) const {
  if (origins_B.size() != out.size()) throw std::invalid_argument("RayScene::intersect: origins and out differ in size");
  if (dirs_B.size() != origins_B.size() && dirs_B.size() != 1)
    throw std::invalid_argument("RayScene::intersect: dirs must have one element or one per origin");
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  const std::size_t n = origins_B.size();
  const bool shared = dirs_B.size() == 1 && n != 1;
  // Packets of 16; a shared direction (an orthographic picture) is marked coherent. Measured
  // (bench_rays.cpp, 512^2 grid): packets + coherent beat streams (rtcIntersect1M) by 1.6x.
  if (shared) ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  alignas(64) RTCRayHit16 packet;
  alignas(64) int valid[16];
  for (std::size_t base = 0; base < n; base += 16) {
    const std::size_t m = std::min<std::size_t>(16, n - base);
    for (std::size_t k = 0; k < 16; ++k) {
      const std::size_t i = base + std::min(k, m - 1);
      const Eigen::Vector3f& o = origins_B[i];
      const Eigen::Vector3f& d = dirs_B[shared ? 0 : i];
      valid[k] = k < m ? -1 : 0;
      packet.ray.org_x[k] = o.x();
      packet.ray.org_y[k] = o.y();
      packet.ray.org_z[k] = o.z();
      packet.ray.tnear[k] = tnear_m;
      packet.ray.dir_x[k] = d.x();
      packet.ray.dir_y[k] = d.y();
      packet.ray.dir_z[k] = d.z();
      packet.ray.time[k] = 0.0f;
      packet.ray.tfar[k] = kInf;
      packet.ray.mask[k] = 0xFFFFFFFFu;
      packet.ray.id[k] = static_cast<unsigned>(k);
      packet.ray.flags[k] = 0;
      packet.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
      packet.hit.primID[k] = RTC_INVALID_GEOMETRY_ID;
      packet.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect16(valid, impl_->scene, &ctx, &packet);
    for (std::size_t k = 0; k < m; ++k) {
      if (packet.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID)
        out[base + k] = std::nullopt;
      else
        out[base + k] = RayHit{packet.hit.primID[k], static_cast<double>(packet.ray.tfar[k]),
                               static_cast<double>(packet.hit.u[k]), static_cast<double>(packet.hit.v[k])};
    }
  }
}

}  // namespace capsule::geometry
