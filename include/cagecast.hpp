// cagecast.hpp: a header-only C++17 layer over the C API of cagecast.h.
//
// - One move-only owner per handle (Mesh, Skeleton, Cage, Binding): it frees its handle in its
//   destructor, so nothing leaks when an exception unwinds the stack.
// - Every failing call throws cagecast::Error, carrying the cagecast_status and the message of
//   cagecast_last_error() (which names the offending element).
// - Inputs are Span<T> read-only views (pointer + element count; built from std::vector,
//   std::array, C arrays or a pointer and a size); outputs are std::vector, or an OutSpan<T>
//   over the caller's buffer where a host owns the memory (deformer output).
// - Progress: a std::function<bool(const char* stage, double fraction)>; return false to
//   cancel (the call throws Error with CAGECAST_CANCELLED). It may be called from several
//   worker threads at once and must be thread-safe. An exception it throws cancels the call
//   and is rethrown to the caller once the library has returned.
//
// Meshes, skeletons and bindings are immutable and may be used from any number of threads at
// once, like the C objects they own; a Cage too, except while Cage::repair or repair_pair
// changes it in place.
//
// A host calls cagecast::check_version() once when it loads (it throws Error with
// CAGECAST_VERSION_MISMATCH when the loaded library cannot serve this header).
#ifndef CAGECAST_HPP
#define CAGECAST_HPP

#include "cagecast.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace cagecast {

// A failed cagecast call: its status and the library's message.
class Error : public std::runtime_error {
public:
    Error(cagecast_status status, const std::string& message)
        : std::runtime_error(std::string(cagecast_status_name(static_cast<int32_t>(status))) + ": " + message),
          status_(status) {}

    cagecast_status status() const noexcept { return status_; }

    // "CAGECAST_OPEN_SURFACE", ...; static storage.
    const char* status_name() const noexcept { return cagecast_status_name(static_cast<int32_t>(status_)); }

private:
    cagecast_status status_;
};

// Throws Error for any status but CAGECAST_OK, with this thread's cagecast_last_error().
inline void check(cagecast_status status) {
    if (status != CAGECAST_OK) {
        throw Error(status, cagecast_last_error());
    }
}

// Throws Error(CAGECAST_VERSION_MISMATCH) unless the loaded library serves the header this
// code was compiled against (same major version, library minor >= header minor).
inline void check_version() { check(CAGECAST_VERSION_CHECK()); }

namespace detail {
// A struct with `struct_size` set up by its cagecast_<struct>_init call.
template <class T>
T initialized(cagecast_status (*init)(T*)) {
    T value{};
    check(init(&value));
    return value;
}
}  // namespace detail

// A read-only view of `size` contiguous elements (C++20's std::span, reduced to what the API needs).
template <class T>
class Span {
public:
    constexpr Span() noexcept = default;
    constexpr Span(const T* data, std::size_t size) noexcept : data_(data), size_(size) {}
    template <class Allocator>
    Span(const std::vector<T, Allocator>& values) noexcept : data_(values.data()), size_(values.size()) {}  // NOLINT: implicit
    template <std::size_t N>
    constexpr Span(const std::array<T, N>& values) noexcept : data_(values.data()), size_(N) {}  // NOLINT: implicit
    template <std::size_t N>
    constexpr Span(const T (&values)[N]) noexcept : data_(values), size_(N) {}  // NOLINT: implicit

    constexpr const T* data() const noexcept { return data_; }
    constexpr std::size_t size() const noexcept { return size_; }
    constexpr bool empty() const noexcept { return size_ == 0; }
    constexpr const T* begin() const noexcept { return data_; }
    constexpr const T* end() const noexcept { return data_ + size_; }
    constexpr const T& operator[](std::size_t i) const noexcept { return data_[i]; }

private:
    const T* data_ = nullptr;
    std::size_t size_ = 0;
};

// A writable view of `size` contiguous elements owned by the caller.
template <class T>
class OutSpan {
public:
    constexpr OutSpan() noexcept = default;
    constexpr OutSpan(T* data, std::size_t size) noexcept : data_(data), size_(size) {}
    template <class Allocator>
    OutSpan(std::vector<T, Allocator>& values) noexcept : data_(values.data()), size_(values.size()) {}  // NOLINT: implicit

    constexpr T* data() const noexcept { return data_; }
    constexpr std::size_t size() const noexcept { return size_; }

private:
    T* data_ = nullptr;
    std::size_t size_ = 0;
};

// Progress callback: stage name, fraction in [0, 1]; return false to cancel. Thread-safe.
using ProgressFn = std::function<bool(const char* stage, double fraction)>;

namespace detail {

// Sole owner of a C handle, freed with `Free`; move-only.
template <class T, void (*Free)(T*)>
class Handle {
public:
    Handle() noexcept = default;
    explicit Handle(T* raw) noexcept : raw_(raw) {}
    Handle(const Handle&) = delete;
    Handle& operator=(const Handle&) = delete;
    Handle(Handle&& other) noexcept : raw_(std::exchange(other.raw_, nullptr)) {}
    Handle& operator=(Handle&& other) noexcept {
        if (this != &other) {
            Free(raw_);
            raw_ = std::exchange(other.raw_, nullptr);
        }
        return *this;
    }
    ~Handle() { Free(raw_); }

    T* get() const noexcept { return raw_; }
    explicit operator bool() const noexcept { return raw_ != nullptr; }

private:
    T* raw_ = nullptr;
};

// Carries a ProgressFn through the C callback; keeps the first exception it threw.
class ProgressBridge {
public:
    explicit ProgressBridge(const ProgressFn& progress) noexcept : progress_(progress) {}

    cagecast_progress_fn callback() const noexcept { return progress_ ? &ProgressBridge::report : nullptr; }
    void* user_data() noexcept { return this; }

    // After the C call: rethrows what the callback threw, else throws for a failed status.
    void finish(cagecast_status status) {
        if (error_) {
            std::rethrow_exception(error_);
        }
        check(status);
    }

private:
    static bool report(const char* stage, double fraction, void* user_data) noexcept {
        auto* self = static_cast<ProgressBridge*>(user_data);
        try {
            return self->progress_(stage, fraction);
        } catch (...) {
            std::lock_guard<std::mutex> lock(self->mutex_);
            if (!self->error_) {
                self->error_ = std::current_exception();
            }
            return false;
        }
    }

    const ProgressFn& progress_;
    std::mutex mutex_;
    std::exception_ptr error_;
};

template <class T>
const T* data_or_null(Span<T> values) noexcept {
    return values.empty() ? nullptr : values.data();
}

}  // namespace detail

// A validated, triangulated closed surface (cagecast_mesh).
class Mesh {
public:
    Mesh() noexcept = default;
    explicit Mesh(cagecast_mesh* owned) noexcept : handle_(owned) {}

    // Validates and triangulates polygons: `positions` xyz triples, `face_counts` corners per
    // face, `face_indices` zero-based vertex indices face after face. Throws Error naming the
    // problem (open surface, NaN vertex, index out of range, ...).
    static Mesh create(Span<double> positions, Span<uint32_t> face_counts, Span<uint32_t> face_indices) {
        if (positions.size() % 3 != 0) {
            throw Error(CAGECAST_INVALID_ARGUMENT, "positions must hold xyz triples");
        }
        cagecast_mesh* raw = nullptr;
        check(cagecast_mesh_create(detail::data_or_null(positions), positions.size() / 3, detail::data_or_null(face_counts),
                                   face_counts.size(), detail::data_or_null(face_indices), face_indices.size(), &raw));
        return Mesh(raw);
    }

    std::size_t vertex_count() const noexcept { return cagecast_mesh_vertex_count(get()); }
    std::size_t triangle_count() const noexcept { return cagecast_mesh_triangle_count(get()); }

    // Outward-oriented triangles, 3 indices each.
    std::vector<uint32_t> triangles() const {
        std::vector<uint32_t> out(3 * triangle_count());
        check(cagecast_mesh_copy_triangles(get(), out.data(), out.size(), nullptr, 0));
        return out;
    }

    // The input polygon each triangle came from.
    std::vector<uint32_t> triangle_polygons() const {
        std::vector<uint32_t> triangles(3 * triangle_count()), polygons(triangle_count());
        check(cagecast_mesh_copy_triangles(get(), triangles.data(), triangles.size(), polygons.data(), polygons.size()));
        return polygons;
    }

    uint32_t genus() const {
        uint32_t genus = 0;
        check(cagecast_mesh_get_genus(get(), &genus));
        return genus;
    }

    const cagecast_mesh* get() const noexcept { return handle_.get(); }
    explicit operator bool() const noexcept { return static_cast<bool>(handle_); }

private:
    detail::Handle<cagecast_mesh, cagecast_mesh_free> handle_;
};

// A validated joint hierarchy (cagecast_skeleton).
class Skeleton {
public:
    Skeleton() noexcept = default;
    explicit Skeleton(cagecast_skeleton* owned) noexcept : handle_(owned) {}

    // `positions` xyz triples, `parents` one per joint (-1 for the root), `names` empty or one
    // per joint. Throws Error on cycles, parents out of range, several roots, NaN positions.
    static Skeleton create(Span<double> positions, Span<int32_t> parents, const std::vector<std::string>& names = {}) {
        if (positions.size() != 3 * parents.size()) {
            throw Error(CAGECAST_MALFORMED_SKELETON, "positions must hold one xyz triple per parent entry");
        }
        if (!names.empty() && names.size() != parents.size()) {
            throw Error(CAGECAST_MALFORMED_SKELETON, "names must be empty or hold one name per joint");
        }
        std::vector<const char*> name_pointers;
        name_pointers.reserve(names.size());
        for (const std::string& name : names) {
            name_pointers.push_back(name.c_str());
        }
        cagecast_skeleton* raw = nullptr;
        check(cagecast_skeleton_create(detail::data_or_null(positions), detail::data_or_null(parents), parents.size(),
                                       names.empty() ? nullptr : name_pointers.data(), &raw));
        return Skeleton(raw);
    }

    std::size_t joint_count() const noexcept { return cagecast_skeleton_joint_count(get()); }

    // The index of the joint called `name`; throws Error (CAGECAST_UNKNOWN_END_JOINT) if none.
    uint32_t find_joint(const std::string& name) const {
        uint32_t index = 0;
        check(cagecast_skeleton_find_joint(get(), name.c_str(), &index));
        return index;
    }

    std::vector<uint32_t> find_joints(const std::vector<std::string>& names) const {
        std::vector<uint32_t> indices;
        indices.reserve(names.size());
        for (const std::string& name : names) {
            indices.push_back(find_joint(name));
        }
        return indices;
    }

    const cagecast_skeleton* get() const noexcept { return handle_.get(); }
    explicit operator bool() const noexcept { return static_cast<bool>(handle_); }

private:
    detail::Handle<cagecast_skeleton, cagecast_skeleton_free> handle_;
};

// The default cage options (cagecast_cage_options_init).
inline cagecast_cage_options cage_options() { return detail::initialized(cagecast_cage_options_init); }

// The default cage options with the densities d_c, d_b, d_r.
inline cagecast_cage_options cage_options(uint32_t cross_section, uint32_t bone_sections, uint32_t rings) {
    cagecast_cage_options options = cage_options();
    options.cross_section = cross_section;
    options.bone_sections = bone_sections;
    options.rings = rings;
    return options;
}

// Where a cage vertex comes from: its rig joint, skin triangle and barycentrics on it.
struct CageSources {
    std::vector<uint32_t> joints;
    std::vector<uint32_t> faces;
    std::vector<double> barycentrics;  // 3 per vertex
};

// The default repair options (the paper's weights).
inline cagecast_repair_options repair_options() { return detail::initialized(cagecast_repair_options_init); }

// A cage built around a skin (cagecast_cage).
class Cage {
public:
    Cage() noexcept = default;
    explicit Cage(cagecast_cage* owned) noexcept : handle_(owned) {}

    // Builds the cage of `skin` around `skeleton`, capped at `end_joints`.
    static Cage build(const Mesh& skin, const Skeleton& skeleton, Span<uint32_t> end_joints,
                      const cagecast_cage_options& options = cage_options(), const ProgressFn& progress = {}) {
        detail::ProgressBridge bridge(progress);
        cagecast_cage* raw = nullptr;
        const cagecast_status status = cagecast_cage_build(skin.get(), skeleton.get(), detail::data_or_null(end_joints), end_joints.size(),
                                                           &options, bridge.callback(), bridge.user_data(), &raw);
        Cage cage(raw);
        bridge.finish(status);
        return cage;
    }

    std::size_t vertex_count() const noexcept { return cagecast_cage_vertex_count(get()); }
    std::size_t triangle_count() const noexcept { return cagecast_cage_triangle_count(get()); }

    // xyz triples.
    std::vector<double> positions() const {
        std::vector<double> out(3 * vertex_count());
        check(cagecast_cage_copy_positions(get(), out.data(), out.size()));
        return out;
    }

    // Counter-clockwise seen from outside, 3 indices each.
    std::vector<uint32_t> triangles() const {
        std::vector<uint32_t> out(3 * triangle_count());
        check(cagecast_cage_copy_triangles(get(), out.data(), out.size()));
        return out;
    }

    CageSources sources() const {
        CageSources out{std::vector<uint32_t>(vertex_count()), std::vector<uint32_t>(vertex_count()),
                        std::vector<double>(3 * vertex_count())};
        check(cagecast_cage_copy_sources(get(), out.joints.data(), out.joints.size(), out.faces.data(), out.faces.size(), out.barycentrics.data(),
                                         out.barycentrics.size()));
        return out;
    }

    cagecast_cage_stats stats() const {
        cagecast_cage_stats stats = detail::initialized(cagecast_cage_stats_init);
        check(cagecast_cage_get_stats(get(), &stats));
        return stats;
    }

    // Repairs the cage in place against the skin it was built on (same triangles, moved
    // vertices). On failure or cancel the cage is unchanged. No other thread may use this cage
    // meanwhile. The skin keeps its spherical parameterization for later repairs.
    cagecast_repair_report repair(const Mesh& skin, const cagecast_repair_options& options = repair_options(),
                                  const ProgressFn& progress = {}) {
        detail::ProgressBridge bridge(progress);
        cagecast_repair_report report = detail::initialized(cagecast_repair_report_init);
        bridge.finish(cagecast_cage_repair(get(), skin.get(), &options, bridge.callback(), bridge.user_data(), &report));
        return report;
    }

    const cagecast_cage* get() const noexcept { return handle_.get(); }
    cagecast_cage* get() noexcept { return handle_.get(); }
    explicit operator bool() const noexcept { return static_cast<bool>(handle_); }

private:
    detail::Handle<cagecast_cage, cagecast_cage_free> handle_;
};

// What repair_pair did to each cage.
struct PairRepairReport {
    cagecast_repair_report template_report;
    cagecast_repair_report target_report;
};

// Repairs a template's and a target's cages (same triangles) together, in place, so that they
// keep corresponding vertex for vertex; use before binding with the template cage and
// deforming with the target cage. On failure or cancel neither cage changes.
inline PairRepairReport repair_pair(Cage& template_cage, const Mesh& template_skin, Cage& target_cage, const Mesh& target_skin,
                                    const cagecast_repair_options& options = repair_options(),
                                    const ProgressFn& progress = {}) {
    detail::ProgressBridge bridge(progress);
    PairRepairReport report{detail::initialized(cagecast_repair_report_init), detail::initialized(cagecast_repair_report_init)};
    bridge.finish(cagecast_cage_repair_pair(template_cage.get(), template_skin.get(), target_cage.get(), target_skin.get(), &options,
                                            bridge.callback(), bridge.user_data(), &report.template_report, &report.target_report));
    return report;
}

// Mean value coordinates of points with respect to a cage (cagecast_binding).
class Binding {
public:
    Binding() noexcept = default;
    explicit Binding(cagecast_binding* owned) noexcept : handle_(owned) {}

    // Binds `points` (xyz triples) to `cage`. Throws Error with the statuses of
    // cagecast_binding_create. Memory: 4 bytes per point and cage vertex (f32 weights).
    static Binding create(const Cage& cage, Span<double> points, const ProgressFn& progress = {}) {
        if (points.size() % 3 != 0) {
            throw Error(CAGECAST_INVALID_ARGUMENT, "points must hold xyz triples");
        }
        detail::ProgressBridge bridge(progress);
        cagecast_binding* raw = nullptr;
        const cagecast_status status =
            cagecast_binding_create(cage.get(), detail::data_or_null(points), points.size() / 3, bridge.callback(), bridge.user_data(), &raw);
        Binding binding(raw);
        bridge.finish(status);
        return binding;
    }

    // Binds `points` to a cage the host supplies: positions (xyz triples) and triangles (3
    // indices each, counter-clockwise seen from outside), validated as a closed, manifold,
    // outward-oriented surface (cagecast_binding_create_for_cage).
    static Binding create_for_cage(Span<double> cage_positions, Span<uint32_t> cage_triangles, Span<double> points,
                                   const ProgressFn& progress = {}) {
        if (cage_positions.size() % 3 != 0 || cage_triangles.size() % 3 != 0 || points.size() % 3 != 0) {
            throw Error(CAGECAST_INVALID_ARGUMENT, "cage_positions, cage_triangles and points must hold triples");
        }
        detail::ProgressBridge bridge(progress);
        cagecast_binding* raw = nullptr;
        const cagecast_status status = cagecast_binding_create_for_cage(
            detail::data_or_null(cage_positions), cage_positions.size() / 3, detail::data_or_null(cage_triangles), cage_triangles.size() / 3,
            detail::data_or_null(points), points.size() / 3, bridge.callback(), bridge.user_data(), &raw);
        Binding binding(raw);
        bridge.finish(status);
        return binding;
    }

    std::size_t point_count() const noexcept { return cagecast_binding_point_count(get()); }
    std::size_t cage_vertex_count() const noexcept { return cagecast_binding_cage_vertex_count(get()); }

    // The weight rows of the listed bound points, cage_vertex_count() each; every row sums to 1.
    std::vector<double> weights(Span<uint32_t> point_indices) const {
        std::vector<double> out(point_indices.size() * cage_vertex_count());
        check(cagecast_binding_copy_weights(get(), detail::data_or_null(point_indices), point_indices.size(), out.data(), out.size()));
        return out;
    }

    // The bound points moved with `target` (same triangles as the bound cage), xyz triples.
    std::vector<double> deform(const Cage& target) const {
        std::vector<double> out(3 * point_count());
        deform(target, out);
        return out;
    }

    // As above, into the caller's buffer of at least 3 * point_count() doubles.
    void deform(const Cage& target, OutSpan<double> out) const {
        check(cagecast_binding_deform(get(), target.get(), out.data(), out.size()));
    }

    // The bound points moved with raw cage positions (xyz triples in the bound cage's order).
    std::vector<double> deform_positions(Span<double> cage_positions) const {
        std::vector<double> out(3 * point_count());
        check(cagecast_binding_deform_positions(get(), detail::data_or_null(cage_positions), cage_positions.size() / 3, out.data(), out.size()));
        return out;
    }

    const cagecast_binding* get() const noexcept { return handle_.get(); }
    explicit operator bool() const noexcept { return static_cast<bool>(handle_); }

private:
    detail::Handle<cagecast_binding, cagecast_binding_free> handle_;
};

// Maps `points` from `template_cage` into `target_cage` (same triangles) without storing
// weights; equals Binding::create + deform bit for bit.
inline std::vector<double> map_points(const Cage& template_cage, const Cage& target_cage, Span<double> points,
                                      const ProgressFn& progress = {}) {
    if (points.size() % 3 != 0) {
        throw Error(CAGECAST_INVALID_ARGUMENT, "points must hold xyz triples");
    }
    detail::ProgressBridge bridge(progress);
    std::vector<double> out(points.size());
    bridge.finish(cagecast_cage_map_points(template_cage.get(), target_cage.get(), detail::data_or_null(points), points.size() / 3,
                                           bridge.callback(), bridge.user_data(), out.data(), out.size()));
    return out;
}

// Distances from `points` (xyz triples) to the nearest point of `surface`.
inline cagecast_distance_stats measure_distance(Span<double> points, const Mesh& surface, const ProgressFn& progress = {}) {
    if (points.size() % 3 != 0) {
        throw Error(CAGECAST_INVALID_ARGUMENT, "points must hold xyz triples");
    }
    detail::ProgressBridge bridge(progress);
    cagecast_distance_stats stats = detail::initialized(cagecast_distance_stats_init);
    bridge.finish(cagecast_mesh_measure_distance(surface.get(), detail::data_or_null(points), points.size() / 3, bridge.callback(),
                                                 bridge.user_data(), &stats));
    return stats;
}

// Fits `points` (xyz triples mapped into the target, changed in place) to `target_skin` with
// the mapped template skin `mapped_skin` (xyz triples, mapped the same way): the skin fit of
// `cagecast retarget`. `radius_fraction` of the target's diagonal, usually
// CAGECAST_SKIN_FIT_DEFAULT_RADIUS. Throws Error with the status of cagecast_mesh_fit_points;
// `points` is unchanged then.
inline cagecast_skin_fit_report skin_fit(const Mesh& target_skin, Span<double> mapped_skin, double radius_fraction, OutSpan<double> points) {
    if (mapped_skin.size() % 3 != 0 || points.size() % 3 != 0) {
        throw Error(CAGECAST_INVALID_ARGUMENT, "mapped_skin and points must hold xyz triples");
    }
    cagecast_skin_fit_report report = detail::initialized(cagecast_skin_fit_report_init);
    check(cagecast_mesh_fit_points(target_skin.get(), detail::data_or_null(mapped_skin), mapped_skin.size() / 3, radius_fraction,
                                   points.data(), points.size() / 3, points.data(), points.size(), &report));
    return report;
}

}  // namespace cagecast

#endif  // CAGECAST_HPP
