// Embree BVH over per-body float boxes; candidate pairs by rtcCollide.
#include "broadphase_embree.hpp"

#include <embree3/rtcore.h>

#include <atomic>
#include <stdexcept>

namespace polydem {

namespace {

// Every query gets a process-wide unique number, so that a thread can cache
// its key buffer for the current query without an enumerable_thread_specific
// lookup per callback batch.
std::atomic<std::uint64_t> query_counter{0};

struct ThreadKeys {
  std::uint64_t query = 0;
  std::vector<std::uint64_t>* keys = nullptr;
};
thread_local ThreadKeys thread_keys;

}  // namespace

struct EmbreeCallbacks {
  // Called by Embree on any error; exceptions must not cross Embree's C
  // frames, so the message is recorded and check() throws afterwards.
  static void on_error(void* user, RTCError code, const char* message) {
    auto* self = static_cast<EmbreeBvh*>(user);
    if (self->first_error_.empty())
      self->first_error_ = "Embree error " + std::to_string(static_cast<int>(code)) + ": " +
                           (message ? message : "(no message)");
  }

  static void bounds(const RTCBoundsFunctionArguments* args) {
    const auto* boxes = static_cast<const FloatBox*>(args->geometryUserPtr);
    const FloatBox& b = boxes[args->primID];
    RTCBounds* o = args->bounds_o;
    o->lower_x = b.lower[0];
    o->lower_y = b.lower[1];
    o->lower_z = b.lower[2];
    o->upper_x = b.upper[0];
    o->upper_y = b.upper[1];
    o->upper_z = b.upper[2];
  }

  // Embree reports candidate primitive pairs from overlapping leaves, each
  // unordered pair in both orders (and may pair a primitive with itself),
  // from several threads at once. Keep i < j with truly overlapping boxes.
  static void collide(void* user, RTCCollision* collisions, unsigned int count) {
    auto* self = static_cast<EmbreeBvh*>(user);
    const FloatBox* boxes = self->boxes_.data();
    ThreadKeys& local = thread_keys;
    if (local.query != self->query_) local = {self->query_, &self->keys_.local()};
    std::vector<std::uint64_t>& keys = *local.keys;
    // Branch-free filter: the a < b test is a coin flip and most candidates
    // fail the overlap test, so branches would mispredict. Write every key,
    // keep the ones that pass.
    std::size_t size = keys.size();
    keys.resize(size + count);
    std::uint64_t* out = keys.data();
    for (unsigned int c = 0; c < count; ++c) {
      const std::uint32_t a = collisions[c].primID0;
      const std::uint32_t b = collisions[c].primID1;
      const FloatBox& p = boxes[a];
      const FloatBox& q = boxes[b];
      const bool keep = (a < b) & (p.lower[0] <= q.upper[0]) & (q.lower[0] <= p.upper[0]) &
                        (p.lower[1] <= q.upper[1]) & (q.lower[1] <= p.upper[1]) &
                        (p.lower[2] <= q.upper[2]) & (q.lower[2] <= p.upper[2]);
      out[size] = (std::uint64_t{a} << 32) | b;
      size += keep;
    }
    keys.resize(size);
  }
};

EmbreeBvh::EmbreeBvh(const std::string& config) {
  device_ = rtcNewDevice(config.empty() ? nullptr : config.c_str());
  if (device_ == nullptr)
    throw std::runtime_error("EmbreeBvh: rtcNewDevice failed, Embree error " +
                             std::to_string(static_cast<int>(rtcGetDeviceError(nullptr))) +
                             " (config \"" + config + "\")");
  rtcSetDeviceErrorFunction(device_, &EmbreeCallbacks::on_error, this);
}

EmbreeBvh::~EmbreeBvh() {
  release_scene();
  if (device_) rtcReleaseDevice(device_);
}

void EmbreeBvh::check(const char* what) {
  const RTCError code = rtcGetDeviceError(device_);
  if (code == RTC_ERROR_NONE && first_error_.empty()) return;
  std::string message = first_error_.empty() ? "Embree error " + std::to_string(static_cast<int>(code))
                                             : first_error_;
  first_error_.clear();
  throw std::runtime_error(std::string("EmbreeBvh::") + what + ": " + message);
}

void EmbreeBvh::release_scene() {
  if (geometry_) rtcReleaseGeometry(geometry_);
  if (scene_) rtcReleaseScene(scene_);
  geometry_ = nullptr;
  scene_ = nullptr;
}

void EmbreeBvh::build(std::span<const FloatBox> boxes) {
  if (boxes.size() >= 0xFFFFFFFFu) throw std::invalid_argument("EmbreeBvh: too many bodies");
  // A fresh scene is the one way to force a full build: a geometry with
  // refit quality is otherwise refitted by every commit.
  release_scene();
  boxes_ = boxes;
  scene_ = rtcNewScene(device_);
  rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_DYNAMIC);
  rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_LOW);
  geometry_ = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_USER);
  rtcSetGeometryUserPrimitiveCount(geometry_, static_cast<unsigned int>(boxes.size()));
  void* user = const_cast<FloatBox*>(boxes.data());
  rtcSetGeometryUserData(geometry_, user);
  rtcSetGeometryBoundsFunction(geometry_, &EmbreeCallbacks::bounds, user);
  rtcSetGeometryBuildQuality(geometry_, RTC_BUILD_QUALITY_REFIT);
  rtcCommitGeometry(geometry_);
  rtcAttachGeometry(scene_, geometry_);
  rtcCommitScene(scene_);
  check("build");
}

void EmbreeBvh::refit() {
  if (!scene_) throw std::logic_error("EmbreeBvh::refit before build");
  rtcCommitGeometry(geometry_);
  rtcCommitScene(scene_);
  check("refit");
}

void EmbreeBvh::find_pairs(std::vector<BodyPair>& out) {
  if (!scene_) throw std::logic_error("EmbreeBvh::find_pairs before build");
  for (auto& k : keys_) k.clear();
  query_ = ++query_counter;
  if (boxes_.size() >= 2) rtcCollide(scene_, scene_, &EmbreeCallbacks::collide, this);
  check("find_pairs");
  chunks_.clear();
  for (const auto& k : keys_) chunks_.emplace_back(k);
  sorter_.sort(boxes_.size(), chunks_, out);
}

}  // namespace polydem
