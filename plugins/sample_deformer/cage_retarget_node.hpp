// cageRetarget: a deformer node that moves geometry embedded in a template character (muscles)
// into a target character through the two characters' cages and mean value coordinates.
//
// Inputs (set_input; each marks its dependents dirty, like attributeAffects in Maya's DG):
//   templateSkin, targetSkin          HOST_VALUE_MESH      closed polygon skins
//   templateSkeleton, targetSkeleton  HOST_VALUE_SKELETON  rest rigs
//   endJoints                         HOST_VALUE_STRING    "hand_l,hand_r,foot_l,foot_r,head" (default)
//   density                           HOST_VALUE_INT3      d_c, d_b, d_r (default 8, 8, 4)
//   repair                            HOST_VALUE_BOOL      repair the two cages together on their skins
//                                                          (cagecast_cage_repair_pair; default on)
//   skinFit                           HOST_VALUE_BOOL      fit the deformed points to the target skin
//                                                          (cagecast_skin_fit, as `cagecast retarget`
//                                                          does; default on)
//   the geometry to deform            the points given to deform()
// Outputs (get_output, HOST_VALUE_INT64): templateCageBuilds, targetCageBuilds,
//   bindingComputations, deformations, cageVertexCount, templateIntersectionsLeft and
//   targetIntersectionsLeft (3D self-intersecting face pairs after the last repair; -1 without),
//   skinFitMovedPoints (points the last skin fit moved; -1 without).
//
// Dependencies:
//   template cage <- templateSkin, templateSkeleton, endJoints, density, repair
//   target cage   <- targetSkin, targetSkeleton, endJoints, density, repair
//   with repair on, each cage also <- the other cage (the pair is repaired together)
//   binding       <- template cage, input geometry (the points deform() receives)
//   mapped skin   <- template cage, target cage (the template skin mapped, for the skin fit)
//   output points <- binding, target cage, skinFit, mapped skin
// deform() recomputes only what is dirty: without repair, changing the target rebuilds the
// target cage and re-deforms, reusing the binding (the expensive part: 4 bytes per point and
// cage vertex). With repair on, a new target moves the repaired template cage as well, so
// both cages are rebuilt and repaired and the binding is recomputed.
// A failed or interrupted evaluation keeps everything it completed and leaves the points as
// they were.
#ifndef CAGECAST_SAMPLE_DEFORMER_CAGE_RETARGET_NODE_HPP
#define CAGECAST_SAMPLE_DEFORMER_CAGE_RETARGET_NODE_HPP

#include "cagecast.hpp"
#include "host_api.h"

#include <cstdint>
#include <string>
#include <vector>

namespace sample_deformer {

// A mesh input as the node keeps it (a copy of the host's arrays).
struct MeshInput {
    std::vector<double> positions;
    std::vector<uint32_t> face_counts;
    std::vector<uint32_t> face_indices;
    bool connected = false;
};

// A skeleton input as the node keeps it.
struct SkeletonInput {
    std::vector<double> positions;
    std::vector<int32_t> parents;
    std::vector<std::string> names;
    bool connected = false;
};

// One character's inputs, its validated skin (kept: it also caches the spherical
// parameterization the repair needs) and its cage.
struct CharacterState {
    MeshInput skin;
    SkeletonInput skeleton;
    cagecast::Mesh mesh;
    bool mesh_dirty = true;
    cagecast::Cage cage;
    bool dirty = true;
    int64_t builds = 0;
    int64_t intersections_left = -1;  // after the last repair of this cage; -1 when not repaired
};

class CageRetargetNode {
public:
    static constexpr const char* type_name = "cageRetarget";
    static constexpr uint32_t type_id = 0x0013A2C0;

    host_status set_input(const char* attribute, const host_value& value);
    host_status get_output(const char* attribute, host_value* out_value);
    host_status deform(double* points, std::size_t point_count, const host_computation* computation);
    const char* last_error() const noexcept { return last_error_.c_str(); }

private:
    host_status fail(host_status status, std::string message);
    host_status evaluate(double* points, std::size_t point_count, const host_computation* computation);
    void rebuild_cage(CharacterState& character, const char* role, const cagecast::ProgressFn& progress);
    void repair_cages(const cagecast::ProgressFn& progress);
    void mark_both_cages_dirty() noexcept;

    CharacterState template_;
    CharacterState target_;
    std::vector<std::string> end_joints_{"hand_l", "hand_r", "foot_l", "foot_r", "head"};
    cagecast_cage_options options_ = cagecast::cage_options();
    bool repair_ = true;  // the cages are repaired unless the host turns it off
    bool pair_repaired_ = false;  // the current cages have been repaired together
    bool skin_fit_ = true;
    std::vector<double> mapped_skin_;  // the template skin mapped with the current cages
    bool mapped_skin_dirty_ = true;
    int64_t skin_fit_moved_points_ = -1;

    cagecast::Binding binding_;
    std::vector<double> bound_points_;  // the input geometry binding_ was computed for
    bool binding_dirty_ = true;
    int64_t binding_computations_ = 0;
    int64_t deformations_ = 0;
    std::string last_error_;
};

}  // namespace sample_deformer

#endif
