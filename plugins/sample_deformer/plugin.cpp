// The sample deformer module's entry points: initializePlugin / uninitializePlugin register
// the cageRetarget node type with the host, as a Maya plug-in registers its MPxDeformerNode.
// Every function the host calls is noexcept and turns exceptions into host statuses.
#include "cage_retarget_node.hpp"

#include "cagecast.h"
#include "host_api.h"

#include <new>
#include <string>

#define SAMPLE_DEFORMER_EXPORT extern "C" __attribute__((visibility("default")))

namespace sample_deformer {
namespace {

CageRetargetNode* node_of(void* node) noexcept { return static_cast<CageRetargetNode*>(node); }

void* create_node() noexcept { return new (std::nothrow) CageRetargetNode(); }

void destroy_node(void* node) noexcept { delete node_of(node); }

host_status set_input(void* node, const char* attribute, const host_value* value) noexcept {
    if (node == nullptr || attribute == nullptr || value == nullptr) {
        return HOST_INVALID_PARAMETER;
    }
    try {
        return node_of(node)->set_input(attribute, *value);
    } catch (const std::bad_alloc&) {
        return HOST_INSUFFICIENT_MEMORY;
    } catch (...) {
        return HOST_FAILURE;
    }
}

host_status get_output(void* node, const char* attribute, host_value* out_value) noexcept {
    if (node == nullptr || attribute == nullptr || out_value == nullptr) {
        return HOST_INVALID_PARAMETER;
    }
    try {
        return node_of(node)->get_output(attribute, out_value);
    } catch (...) {
        return HOST_FAILURE;
    }
}

host_status deform(void* node, double* points, size_t point_count, const host_computation* computation) noexcept {
    if (node == nullptr) {
        return HOST_INVALID_PARAMETER;
    }
    try {
        return node_of(node)->deform(points, point_count, computation);
    } catch (...) {
        return HOST_FAILURE;
    }
}

const char* last_error(void* node) noexcept { return node == nullptr ? "" : node_of(node)->last_error(); }

const host_node_class cage_retarget_class = {create_node, destroy_node, set_input, get_output, deform, last_error};

}  // namespace
}  // namespace sample_deformer

SAMPLE_DEFORMER_EXPORT host_status initializePlugin(const host_registry* registry) {
    using sample_deformer::CageRetargetNode;
    if (registry == nullptr || registry->api_version != HOST_API_VERSION || registry->register_node == nullptr) {
        return HOST_FAILURE;
    }
    // Refuse to load into a process whose cagecast cannot serve the header we were built with.
    if (CAGECAST_VERSION_CHECK() != CAGECAST_OK) {
        if (registry->display_info != nullptr) {
            registry->display_info(registry->host, cagecast_last_error());
        }
        return HOST_FAILURE;
    }
    if (registry->display_info != nullptr) {
        try {
            const std::string banner = std::string("sample_deformer: cageRetarget node, cagecast ") + cagecast_version();
            registry->display_info(registry->host, banner.c_str());
        } catch (...) {
            return HOST_INSUFFICIENT_MEMORY;
        }
    }
    return registry->register_node(registry->host, CageRetargetNode::type_name, CageRetargetNode::type_id,
                                   &sample_deformer::cage_retarget_class);
}

SAMPLE_DEFORMER_EXPORT host_status uninitializePlugin(const host_registry* registry) {
    if (registry == nullptr || registry->deregister_node == nullptr) {
        return HOST_FAILURE;
    }
    return registry->deregister_node(registry->host, sample_deformer::CageRetargetNode::type_name);
}
