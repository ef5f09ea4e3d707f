// The plug-in host: see plugin_host.hpp.
#include "plugin_host.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <cstdio>
#include <utility>

namespace plugin_host {

const char* status_name(host_status status) noexcept {
    switch (status) {
        case HOST_SUCCESS:
            return "HOST_SUCCESS";
        case HOST_FAILURE:
            return "HOST_FAILURE";
        case HOST_INSUFFICIENT_MEMORY:
            return "HOST_INSUFFICIENT_MEMORY";
        case HOST_INVALID_PARAMETER:
            return "HOST_INVALID_PARAMETER";
        case HOST_UNKNOWN_PARAMETER:
            return "HOST_UNKNOWN_PARAMETER";
        case HOST_NOT_IMPLEMENTED:
            return "HOST_NOT_IMPLEMENTED";
        case HOST_NOT_FOUND:
            return "HOST_NOT_FOUND";
        case HOST_INTERRUPTED:
            return "HOST_INTERRUPTED";
    }
    return "unknown host status";
}

// ---------------------------------------------------------------- Computation

Computation::Computation() noexcept : computation_{this, &Computation::set_progress, &Computation::is_interrupt_requested} {}

void Computation::interrupt_during(const std::string& stage) {
    std::lock_guard<std::mutex> lock(mutex_);
    interrupt_stage_ = stage;
}

bool Computation::saw_stage(const std::string& stage) const {
    std::lock_guard<std::mutex> lock(mutex_);
    return std::find(stages_seen_.begin(), stages_seen_.end(), stage) != stages_seen_.end();
}

void Computation::set_progress(void* context, const char* stage, double) noexcept {
    auto* self = static_cast<Computation*>(context);
    std::lock_guard<std::mutex> lock(self->mutex_);
    if (!self->interrupt_stage_.empty() && self->interrupt_stage_ == stage) {
        self->interrupt_ = true;
    }
    try {
        if (std::find(self->stages_seen_.begin(), self->stages_seen_.end(), stage) == self->stages_seen_.end()) {
            self->stages_seen_.emplace_back(stage);
        }
    } catch (...) {
        // Bookkeeping only; never let a host exception into the plug-in.
    }
}

bool Computation::is_interrupt_requested(void* context) noexcept { return static_cast<Computation*>(context)->interrupt_.load(); }

// ---------------------------------------------------------------- Node

Node::Node(Node&& other) noexcept : class_(other.class_), node_(std::exchange(other.node_, nullptr)) {}

Node::~Node() {
    if (node_ != nullptr) {
        class_->destroy(node_);
    }
}

host_status Node::set(const char* attribute, const host_value& value) { return class_->set_input(node_, attribute, &value); }

host_status Node::set_mesh(const char* attribute, const sample_polygons& mesh) {
    host_value value{};
    value.type = HOST_VALUE_MESH;
    value.as.mesh = host_mesh{mesh.positions, mesh.vertex_count, mesh.face_counts, mesh.face_count, mesh.face_indices, mesh.index_count};
    return set(attribute, value);
}

host_status Node::set_skeleton(const char* attribute, const sample_skeleton& skeleton) {
    host_value value{};
    value.type = HOST_VALUE_SKELETON;
    value.as.skeleton = host_skeleton{skeleton.positions, skeleton.parents, skeleton.names, skeleton.joint_count};
    return set(attribute, value);
}

host_status Node::set_string(const char* attribute, const char* text) {
    host_value value{};
    value.type = HOST_VALUE_STRING;
    value.as.string = text;
    return set(attribute, value);
}

host_status Node::set_int3(const char* attribute, int32_t a, int32_t b, int32_t c) {
    host_value value{};
    value.type = HOST_VALUE_INT3;
    value.as.int3[0] = a;
    value.as.int3[1] = b;
    value.as.int3[2] = c;
    return set(attribute, value);
}

host_status Node::set_bool(const char* attribute, bool flag) {
    host_value value{};
    value.type = HOST_VALUE_BOOL;
    value.as.boolean = flag;
    return set(attribute, value);
}

int64_t Node::output(const char* attribute) {
    host_value value{};
    const host_status status = class_->get_output(node_, attribute, &value);
    if (status != HOST_SUCCESS || value.type != HOST_VALUE_INT64) {
        throw HostError(std::string("getAttr ") + attribute + ": " + status_name(status) + " " + last_error());
    }
    return value.as.int64;
}

host_status Node::deform(std::vector<double>& points, const Computation* computation) {
    return class_->deform(node_, points.data(), points.size() / 3, computation != nullptr ? computation->get() : nullptr);
}

const char* Node::last_error() const { return class_->last_error(node_); }

// ---------------------------------------------------------------- PluginHost

PluginHost::PluginHost(const std::string& module_path)
    : registry_{HOST_API_VERSION, this, &PluginHost::register_node, &PluginHost::deregister_node, &PluginHost::display_info} {
    module_ = dlopen(module_path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (module_ == nullptr) {
        throw HostError(std::string("cannot load ") + module_path + ": " + dlerror());
    }
    void* entry = dlsym(module_, "initializePlugin");
    void* exit_entry = dlsym(module_, "uninitializePlugin");
    if (entry == nullptr || exit_entry == nullptr) {
        dlclose(module_);
        throw HostError(module_path + " has no initializePlugin / uninitializePlugin");
    }
    host_initialize_plugin_fn initialize = nullptr;
    static_assert(sizeof initialize == sizeof entry, "function and object pointers have the same size (POSIX)");
    std::copy_n(reinterpret_cast<const char*>(&entry), sizeof entry, reinterpret_cast<char*>(&initialize));
    const host_status status = initialize(&registry_);
    if (status != HOST_SUCCESS) {
        dlclose(module_);
        throw HostError(module_path + ": initializePlugin returned " + status_name(status));
    }
}

PluginHost::~PluginHost() {
    void* exit_entry = dlsym(module_, "uninitializePlugin");
    host_uninitialize_plugin_fn uninitialize = nullptr;
    std::copy_n(reinterpret_cast<const char*>(&exit_entry), sizeof exit_entry, reinterpret_cast<char*>(&uninitialize));
    const host_status status = uninitialize(&registry_);
    if (status != HOST_SUCCESS || !types_.empty()) {
        std::fprintf(stderr, "uninitializePlugin returned %s with %zu type(s) still registered\n", status_name(status), types_.size());
    }
    dlclose(module_);
}

Node PluginHost::create_node(const std::string& type_name) {
    const auto found = types_.find(type_name);
    if (found == types_.end()) {
        throw HostError("no node type " + type_name + " is registered");
    }
    void* node = found->second->create();
    if (node == nullptr) {
        throw HostError("creating a " + type_name + " node failed");
    }
    return Node(found->second, node);
}

bool PluginHost::has_type(const std::string& type_name) const { return types_.count(type_name) != 0; }

host_status PluginHost::register_node(void* host, const char* type_name, uint32_t, const host_node_class* node_class) noexcept {
    auto* self = static_cast<PluginHost*>(host);
    if (type_name == nullptr || node_class == nullptr || self->types_.count(type_name) != 0) {
        return HOST_INVALID_PARAMETER;
    }
    try {
        self->types_[type_name] = node_class;
    } catch (...) {
        return HOST_INSUFFICIENT_MEMORY;
    }
    return HOST_SUCCESS;
}

host_status PluginHost::deregister_node(void* host, const char* type_name) noexcept {
    auto* self = static_cast<PluginHost*>(host);
    return type_name != nullptr && self->types_.erase(type_name) == 1 ? HOST_SUCCESS : HOST_NOT_FOUND;
}

void PluginHost::display_info(void* host, const char* message) noexcept {
    try {
        static_cast<PluginHost*>(host)->messages_.emplace_back(message);
    } catch (...) {
        // A message that cannot be stored is dropped; the plug-in must not see host exceptions.
    }
}

}  // namespace plugin_host
