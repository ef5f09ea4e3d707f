// cageRetarget node: see cage_retarget_node.hpp.
#include "cage_retarget_node.hpp"

#include "host_status.hpp"

#include <algorithm>
#include <cstring>
#include <new>
#include <sstream>
#include <utility>

namespace sample_deformer {

namespace {

bool is(const char* attribute, const char* name) { return std::strcmp(attribute, name) == 0; }

const char* type_name_of(host_value_type type) {
    switch (type) {
        case HOST_VALUE_MESH:
            return "mesh";
        case HOST_VALUE_SKELETON:
            return "skeleton";
        case HOST_VALUE_STRING:
            return "string";
        case HOST_VALUE_INT3:
            return "int3";
        case HOST_VALUE_BOOL:
            return "bool";
        case HOST_VALUE_INT64:
            return "int64";
    }
    return "unknown";
}

template <class T>
std::vector<T> copy_of(const T* data, std::size_t count) {
    return data == nullptr ? std::vector<T>() : std::vector<T>(data, data + count);
}

MeshInput mesh_input(const host_mesh& mesh) {
    return MeshInput{copy_of(mesh.positions, 3 * mesh.vertex_count), copy_of(mesh.face_counts, mesh.face_count),
                     copy_of(mesh.face_indices, mesh.index_count), true};
}

SkeletonInput skeleton_input(const host_skeleton& skeleton) {
    SkeletonInput input{copy_of(skeleton.positions, 3 * skeleton.joint_count), copy_of(skeleton.parents, skeleton.joint_count), {}, true};
    if (skeleton.names != nullptr) {
        for (std::size_t i = 0; i < skeleton.joint_count; ++i) {
            input.names.emplace_back(skeleton.names[i] != nullptr ? skeleton.names[i] : "");
        }
    }
    return input;
}

std::vector<std::string> split_names(const char* list) {
    std::vector<std::string> names;
    std::stringstream stream(list);
    std::string name;
    while (std::getline(stream, name, ',')) {
        const auto first = name.find_first_not_of(" \t");
        const auto last = name.find_last_not_of(" \t");
        if (first != std::string::npos) {
            names.push_back(name.substr(first, last - first + 1));
        }
    }
    return names;
}

// The host's interrupt flag and progress display behind a cagecast progress callback.
cagecast::ProgressFn progress_for(const host_computation* computation) {
    if (computation == nullptr) {
        return {};
    }
    return [computation](const char* stage, double fraction) {
        if (computation->set_progress != nullptr) {
            computation->set_progress(computation->context, stage, fraction);
        }
        return computation->is_interrupt_requested == nullptr || !computation->is_interrupt_requested(computation->context);
    };
}

}  // namespace

host_status CageRetargetNode::fail(host_status status, std::string message) {
    last_error_ = std::move(message);
    return status;
}

void CageRetargetNode::mark_both_cages_dirty() noexcept {
    template_.dirty = true;
    target_.dirty = true;
}

host_status CageRetargetNode::set_input(const char* attribute, const host_value& value) {
    last_error_.clear();
    const auto expect_type = [&](host_value_type type) {
        return value.type == type ? HOST_SUCCESS
                                  : fail(HOST_INVALID_PARAMETER, std::string(attribute) + " takes a " + type_name_of(type) + " value, not a " +
                                                                     type_name_of(value.type));
    };
    if (is(attribute, "templateSkin") || is(attribute, "targetSkin")) {
        if (expect_type(HOST_VALUE_MESH) != HOST_SUCCESS) {
            return HOST_INVALID_PARAMETER;
        }
        CharacterState& character = is(attribute, "templateSkin") ? template_ : target_;
        character.skin = mesh_input(value.as.mesh);
        character.mesh_dirty = true;
        character.dirty = true;
    } else if (is(attribute, "templateSkeleton") || is(attribute, "targetSkeleton")) {
        if (expect_type(HOST_VALUE_SKELETON) != HOST_SUCCESS) {
            return HOST_INVALID_PARAMETER;
        }
        CharacterState& character = is(attribute, "templateSkeleton") ? template_ : target_;
        character.skeleton = skeleton_input(value.as.skeleton);
        character.dirty = true;
    } else if (is(attribute, "endJoints")) {
        if (expect_type(HOST_VALUE_STRING) != HOST_SUCCESS) {
            return HOST_INVALID_PARAMETER;
        }
        end_joints_ = split_names(value.as.string != nullptr ? value.as.string : "");
        mark_both_cages_dirty();
    } else if (is(attribute, "density")) {
        if (expect_type(HOST_VALUE_INT3) != HOST_SUCCESS) {
            return HOST_INVALID_PARAMETER;
        }
        for (const int32_t d : value.as.int3) {
            if (d <= 0) {
                return fail(HOST_INVALID_PARAMETER, "density values must be positive");
            }
        }
        options_ = cagecast::cage_options(static_cast<uint32_t>(value.as.int3[0]), static_cast<uint32_t>(value.as.int3[1]),
                                          static_cast<uint32_t>(value.as.int3[2]));
        mark_both_cages_dirty();
    } else if (is(attribute, "repair")) {
        if (expect_type(HOST_VALUE_BOOL) != HOST_SUCCESS) {
            return HOST_INVALID_PARAMETER;
        }
        repair_ = value.as.boolean;
        mark_both_cages_dirty();
    } else if (is(attribute, "skinFit")) {
        if (expect_type(HOST_VALUE_BOOL) != HOST_SUCCESS) {
            return HOST_INVALID_PARAMETER;
        }
        skin_fit_ = value.as.boolean;
    } else {
        return fail(HOST_UNKNOWN_PARAMETER, std::string("cageRetarget has no input attribute ") + attribute);
    }
    return HOST_SUCCESS;
}

host_status CageRetargetNode::get_output(const char* attribute, host_value* out_value) {
    last_error_.clear();
    int64_t value = 0;
    if (is(attribute, "templateCageBuilds")) {
        value = template_.builds;
    } else if (is(attribute, "targetCageBuilds")) {
        value = target_.builds;
    } else if (is(attribute, "bindingComputations")) {
        value = binding_computations_;
    } else if (is(attribute, "deformations")) {
        value = deformations_;
    } else if (is(attribute, "cageVertexCount")) {
        value = static_cast<int64_t>(template_.cage.vertex_count());
    } else if (is(attribute, "templateIntersectionsLeft")) {
        value = template_.intersections_left;
    } else if (is(attribute, "targetIntersectionsLeft")) {
        value = target_.intersections_left;
    } else if (is(attribute, "skinFitMovedPoints")) {
        value = skin_fit_moved_points_;
    } else {
        return fail(HOST_UNKNOWN_PARAMETER, std::string("cageRetarget has no output attribute ") + attribute);
    }
    out_value->type = HOST_VALUE_INT64;
    out_value->as.int64 = value;
    return HOST_SUCCESS;
}

void CageRetargetNode::rebuild_cage(CharacterState& character, const char* role, const cagecast::ProgressFn& progress) {
    if (!character.skin.connected || !character.skeleton.connected) {
        throw cagecast::Error(CAGECAST_NULL_ARGUMENT, std::string(role) + "Skin and " + role + "Skeleton must both be set");
    }
    if (character.mesh_dirty) {
        character.mesh = cagecast::Mesh::create(character.skin.positions, character.skin.face_counts, character.skin.face_indices);
        character.mesh_dirty = false;
    }
    const cagecast::Skeleton skeleton = cagecast::Skeleton::create(character.skeleton.positions, character.skeleton.parents, character.skeleton.names);
    const std::vector<uint32_t> ends = skeleton.find_joints(end_joints_);
    character.cage = cagecast::Cage::build(character.mesh, skeleton, ends, options_, progress);
    character.intersections_left = -1;
    character.dirty = false;
    character.builds += 1;
    pair_repaired_ = false;
    mapped_skin_dirty_ = true;
}

void CageRetargetNode::repair_cages(const cagecast::ProgressFn& progress) {
    const cagecast::PairRepairReport report =
        cagecast::repair_pair(template_.cage, template_.mesh, target_.cage, target_.mesh, cagecast::repair_options(), progress);
    template_.intersections_left = static_cast<int64_t>(report.template_report.intersecting_pairs_after);
    target_.intersections_left = static_cast<int64_t>(report.target_report.intersecting_pairs_after);
    pair_repaired_ = true;
    binding_dirty_ = true;
    mapped_skin_dirty_ = true;
}

host_status CageRetargetNode::evaluate(double* points, std::size_t point_count, const host_computation* computation) {
    const cagecast::ProgressFn progress = progress_for(computation);
    if (repair_ && (template_.dirty || target_.dirty)) {
        mark_both_cages_dirty();  // repaired together, each cage depends on the other
    }
    if (template_.dirty) {
        rebuild_cage(template_, "template", progress);
        binding_dirty_ = true;
    }
    if (target_.dirty) {
        rebuild_cage(target_, "target", progress);
    }
    if (repair_ && !pair_repaired_) {
        repair_cages(progress);
    }
    const cagecast::Span<double> input(points, 3 * point_count);
    const bool geometry_changed = bound_points_.size() != input.size() || !std::equal(input.begin(), input.end(), bound_points_.begin());
    if (binding_dirty_ || geometry_changed) {
        binding_ = cagecast::Binding::create(template_.cage, input, progress);
        bound_points_.assign(input.begin(), input.end());
        binding_dirty_ = false;
        binding_computations_ += 1;
    }
    std::vector<double> deformed = binding_.deform(target_.cage);
    int64_t moved = -1;
    if (skin_fit_) {
        if (mapped_skin_dirty_) {
            mapped_skin_ = cagecast::map_points(template_.cage, target_.cage, template_.skin.positions, progress);
            mapped_skin_dirty_ = false;
        }
        moved = static_cast<int64_t>(cagecast::skin_fit(target_.mesh, mapped_skin_, CAGECAST_SKIN_FIT_DEFAULT_RADIUS, deformed).moved_points);
    }
    std::copy(deformed.begin(), deformed.end(), points);
    skin_fit_moved_points_ = moved;
    deformations_ += 1;
    return HOST_SUCCESS;
}

host_status CageRetargetNode::deform(double* points, std::size_t point_count, const host_computation* computation) {
    last_error_.clear();
    if (point_count > 0 && points == nullptr) {
        return fail(HOST_INVALID_PARAMETER, "deform: points is NULL");
    }
    if (point_count == 0) {
        return HOST_SUCCESS;
    }
    try {
        return evaluate(points, point_count, computation);
    } catch (const cagecast::Error& error) {
        return fail(host_status_of(error.status()), error.what());
    } catch (const std::bad_alloc&) {
        return fail(HOST_INSUFFICIENT_MEMORY, "cageRetarget: out of memory");
    } catch (const std::exception& error) {
        return fail(HOST_FAILURE, error.what());
    }
}

}  // namespace sample_deformer
