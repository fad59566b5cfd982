// voxshell runtime, C++: the C API (voxmap.h, pointshell.h, contact.h, contact_pool.h, dynamics.h,
// simulation.h, haptic_loop.h) with every handle and every buffer owned, RAII-style, and the layout policy in
// one place (Voxmap::attach_layouts, PointShell::attach_layouts). Same contracts (units, frames, threads);
// errors as vs_status, no exceptions thrown by this layer, so that it can sit beside a haptic loop as the C
// API does. Setting up (open, attach, create) allocates; a tick does not.
//
//   voxshell::rt::Voxmap map;       // the obstacle: owns its bytes and its layouts
//   voxshell::rt::PointShell shell; // the held object
//   if (map.open(map_bytes.data(), map_bytes.size()) != VS_OK || shell.open(...) != VS_OK) ...
//   map.attach_layouts();           // what the SIMD kernel reads fastest, where it pays
//   shell.attach_layouts();
//   vs_contact_result r = voxshell::rt::contact(map.view(), shell.view(), pose, 1000.0);
#pragma once
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <new>
#include <utility>

#if defined(__linux__)
#include <sys/mman.h>
#endif

#include "voxshell/contact.h"
#include "voxshell/contact_pool.h"
#include "voxshell/dynamics.h"
#include "voxshell/haptic_loop.h"
#include "voxshell/pointshell.h"
#include "voxshell/simulation.h"
#include "voxshell/voxmap.h"

namespace voxshell::rt {

// Memory for a voxmap's bytes or a kernel layout: 2 MiB aligned and, on Linux, offered to the kernel as
// transparent huge pages, so that a large voxmap read at random costs far fewer TLB misses. Zero-sized
// buffers hold no memory.
class Buffer {
 public:
  Buffer() = default;
  // VS_ERR_OUT_OF_MEMORY if the allocation fails (the buffer is then empty).
  vs_status allocate(std::size_t size) {
    constexpr std::size_t kHuge = std::size_t(2) << 20;
    data_.reset();
    size_ = 0;
    if (size == 0) return VS_OK;
    const std::size_t rounded = (size + kHuge - 1) / kHuge * kHuge;
    void* p = std::aligned_alloc(kHuge, rounded);
    if (!p) return VS_ERR_OUT_OF_MEMORY;
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    madvise(p, rounded, MADV_HUGEPAGE);
#endif
    data_.reset(static_cast<unsigned char*>(p));
    size_ = size;
    return VS_OK;
  }
  unsigned char* data() {
    return data_.get();
  }
  const unsigned char* data() const {
    return data_.get();
  }
  std::size_t size() const {
    return size_;
  }

 private:
  struct Free {
    void operator()(unsigned char* p) const { std::free(p); }
  };
  std::unique_ptr<unsigned char, Free> data_;
  std::size_t size_ = 0;
};

// When the kernel layouts pay (the runtime's policy; the defaults are what `voxshell simulate` and the
// benchmarks measured): the voxmap's clearance always (the walk skips what is far from the obstacle); its
// bricks once its values outgrow a core's second-level cache; the shell's compact blocks always.
struct LayoutPolicy {
  bool clearance = true;
  std::size_t bricks_from_bytes = std::size_t(4) << 20;  // the values' size from which bricks are attached
  // An f32 voxmap's bricks rounded to int16 codes (fewer cache lines a tick, a rounding the view's
  // bricks_error reports); false: the voxmap's own encoding.
  bool round_bricks_to_i16 = false;
  bool shell_blocks = true;
};

// A voxmap that owns a copy of its file's bytes and the layouts attached to it. Movable (the view keeps
// pointing into the same heap memory), not copyable.
class Voxmap {
 public:
  Voxmap() = default;
  Voxmap(Voxmap&&) noexcept = default;
  Voxmap& operator=(Voxmap&&) noexcept = default;
  Voxmap(const Voxmap&) = delete;
  Voxmap& operator=(const Voxmap&) = delete;

  // Copies the bytes and validates them (vs_voxmap_open); the layouts of an earlier open are dropped.
  vs_status open(const void* data, std::size_t size, uint32_t flags = VS_VERIFY_PAYLOAD) {
    map_ = vs_voxmap{};
    bricks_ = Buffer();
    clearance_ = Buffer();
    if (!data && size) return VS_ERR_INVALID_ARGUMENT;
    if (vs_status s = bytes_.allocate(size); s != VS_OK) return s;
    if (size) std::memcpy(bytes_.data(), data, size);
    return vs_voxmap_open(bytes_.data(), size, flags, &map_);
  }
  // The layouts the policy calls for. A grid whose bricks the kernel cannot index keeps its plain layout
  // (the kernel reads that); only a failed allocation is an error.
  vs_status attach_layouts(const LayoutPolicy& policy = {}) {
    if (policy.clearance)
      if (vs_status s = attach_clearance(); s != VS_OK) return s;
    const std::size_t value_bytes = map_.voxel_count * (map_.encoding == VS_ENCODING_I16 ? 2 : 4);
    if (value_bytes <= policy.bricks_from_bytes) return VS_OK;
    const vs_encoding e = policy.round_bricks_to_i16 ? VS_ENCODING_I16 : vs_encoding(map_.encoding);
    const vs_status s = attach_bricks(e);
    return s == VS_ERR_OUT_OF_MEMORY ? s : VS_OK;
  }
  vs_status attach_clearance() {
    if (vs_status s = clearance_.allocate(vs_voxmap_clearance_size(&map_)); s != VS_OK) return s;
    return vs_voxmap_attach_clearance(&map_, clearance_.data(), clearance_.size());
  }
  // The bricks in `encoding` (vs_voxmap_attach_bricks_as): VS_ERR_INVALID_ARGUMENT for a grid the kernel
  // cannot index or an encoding it cannot hold; the view then keeps no bricks.
  vs_status attach_bricks(vs_encoding encoding) {
    map_.bricks = nullptr;
    const std::size_t size = vs_voxmap_bricks_size_as(&map_, encoding);
    if (size == 0) return VS_ERR_INVALID_ARGUMENT;
    if (vs_status s = bricks_.allocate(size); s != VS_OK) return s;
    return vs_voxmap_attach_bricks_as(&map_, encoding, bricks_.data(), bricks_.size());
  }
  const vs_voxmap& view() const { return map_; }
  const unsigned char* bytes() const { return bytes_.data(); }
  std::size_t byte_size() const { return bytes_.size(); }

 private:
  Buffer bytes_, bricks_, clearance_;
  vs_voxmap map_{};
};

// A point shell that owns a copy of its file's bytes and its compact blocks. Movable, not copyable.
class PointShell {
 public:
  PointShell() = default;
  PointShell(PointShell&&) noexcept = default;
  PointShell& operator=(PointShell&&) noexcept = default;
  PointShell(const PointShell&) = delete;
  PointShell& operator=(const PointShell&) = delete;

  vs_status open(const void* data, std::size_t size, uint32_t flags = VS_VERIFY_PAYLOAD) {
    shell_ = vs_pointshell{};
    blocks_ = Buffer();
    if (!data && size) return VS_ERR_INVALID_ARGUMENT;
    if (vs_status s = bytes_.allocate(size); s != VS_OK) return s;
    if (size) std::memcpy(bytes_.data(), data, size);
    return vs_pointshell_open(bytes_.data(), size, flags, &shell_);
  }
  vs_status attach_layouts(const LayoutPolicy& policy = {}) {
    return policy.shell_blocks ? attach_blocks() : VS_OK;
  }
  vs_status attach_blocks() {
    if (vs_status s = blocks_.allocate(vs_pointshell_blocks_size(&shell_)); s != VS_OK) return s;
    return vs_pointshell_attach_blocks(&shell_, blocks_.data(), blocks_.size());
  }
  const vs_pointshell& view() const { return shell_; }
  const unsigned char* bytes() const { return bytes_.data(); }
  std::size_t byte_size() const { return bytes_.size(); }

 private:
  Buffer bytes_, blocks_;
  vs_pointshell shell_{};
};

inline vs_contact_result contact(const vs_voxmap& map, const vs_pointshell& shell, const vs_pose& pose,
                                 double stiffness, vs_depth_mode mode = VS_DEPTH_NEAREST,
                                 vs_status* status = nullptr, uint32_t kernel = VS_KERNEL_AUTO) {
  const vs_contact_params params{stiffness, uint32_t(mode), 0, 0, kernel};
  vs_contact_result r;
  const vs_status s = vs_contact_pair(&map, &shell, &pose, &params, &r);
  if (status) *status = s;
  return r;
}

// The owner of one C handle: destroyed with its destroy function, movable, not copyable.
template <class T, void (*Destroy)(T*)>
class Handle {
 public:
  Handle() = default;
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& o) noexcept : p_(std::exchange(o.p_, nullptr)) {}
  Handle& operator=(Handle&& o) noexcept {
    std::swap(p_, o.p_);
    return *this;
  }
  ~Handle() { reset(); }
  void reset() {
    if (p_) Destroy(p_);
    p_ = nullptr;
  }
  T* get() const { return p_; }
  explicit operator bool() const { return p_ != nullptr; }

 protected:
  T** out() {
    reset();
    return &p_;
  }

 private:
  T* p_ = nullptr;
};

// The contact pool (contact_pool.h), owned.
class ContactPool : public Handle<vs_contact_pool, vs_contact_pool_destroy> {
 public:
  vs_status create(const vs_pointshell& shell, uint32_t threads) {
    return vs_contact_pool_create(&shell, threads, out());
  }
  vs_status run(const vs_voxmap* const* maps, const vs_pose* shell_in_map, uint32_t count,
                const vs_contact_params& params, vs_contact_result& result) noexcept {
    return vs_contact_pool_run(get(), maps, shell_in_map, count, &params, &result);
  }
};

// The haptic tick (simulation.h), owned.
class Sim : public Handle<vs_sim, vs_sim_destroy> {
 public:
  vs_status create(const vs_sim_config& config, const vs_pointshell& shell) {
    return vs_sim_create(&config, &shell, out());
  }
  vs_status add_voxmap(const vs_voxmap& map, const vs_pose& pose) {
    return vs_sim_add_voxmap(get(), &map, &pose);
  }
  vs_status reset(const vs_pose& shell_pose) { return vs_sim_reset(get(), &shell_pose); }
  vs_status tick(const vs_body_state& handle, vs_sim_output& out) noexcept {
    return vs_sim_tick(get(), &handle, &out);
  }
  vs_status tick_admittance(const double force[3], const double torque[3], vs_sim_output& out) noexcept {
    return vs_sim_tick_admittance(get(), force, torque, &out);
  }
  vs_coupling coupling() const { return vs_sim_coupling(get()); }
};

// The haptic loop (haptic_loop.h), owned: stopped and destroyed with it. The sim and the device must
// outlive it.
class Loop : public Handle<vs_loop, vs_loop_destroy> {
 public:
  vs_status create(Sim& sim, const vs_device& device, double rate_hz) {
    return vs_loop_create(sim.get(), &device, rate_hz, out());
  }
  vs_status set_options(const vs_loop_options& options) { return vs_loop_set_options(get(), &options); }
  vs_status start() { return vs_loop_start(get()); }
  void stop() { vs_loop_stop(get()); }
  vs_status publish(const vs_scene_update& update) { return vs_loop_publish(get(), &update); }
  vs_loop_stats stats() const { return vs_loop_get_stats(get()); }
  vs_status latest(vs_sim_output& out) { return vs_loop_latest(get(), &out); }
};

}  // namespace voxshell::rt
