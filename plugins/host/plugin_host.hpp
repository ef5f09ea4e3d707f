// A small DCC-like host: loads a deformer module with dlopen as Maya loads a plug-in, keeps the
// node types it registers, creates node instances and evaluates them. It does not link
// cagecast itself; the module brings the library in through its own rpath.
#ifndef CAGECAST_PLUGIN_HOST_HPP
#define CAGECAST_PLUGIN_HOST_HPP

#include "host_api.h"
#include "sample_io.h"

#include <atomic>
#include <cstdint>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

namespace plugin_host {

// A host-side failure: a module that does not load, a type that is not registered, a node call
// that returned an unexpected status.
class HostError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

const char* status_name(host_status status) noexcept;

// The host's computation object (Maya: MComputation): progress display and interrupt flag.
// Callable from the plug-in's worker threads at once.
class Computation {
public:
    Computation() noexcept;
    Computation(const Computation&) = delete;
    Computation& operator=(const Computation&) = delete;

    // Requests an interrupt as soon as the plug-in reports progress of `stage` (e.g. "bind").
    void interrupt_during(const std::string& stage);
    bool saw_stage(const std::string& stage) const;
    const host_computation* get() const noexcept { return &computation_; }

private:
    static void set_progress(void* context, const char* stage, double fraction) noexcept;
    static bool is_interrupt_requested(void* context) noexcept;

    host_computation computation_;
    mutable std::mutex mutex_;
    std::vector<std::string> stages_seen_;
    std::string interrupt_stage_;
    std::atomic<bool> interrupt_{false};
};

// One node instance of a registered type; destroyed with the object.
class Node {
public:
    Node(const host_node_class* node_class, void* node) noexcept : class_(node_class), node_(node) {}
    Node(const Node&) = delete;
    Node& operator=(const Node&) = delete;
    Node(Node&& other) noexcept;
    Node& operator=(Node&&) = delete;
    ~Node();

    host_status set_mesh(const char* attribute, const sample_polygons& mesh);
    host_status set_skeleton(const char* attribute, const sample_skeleton& skeleton);
    host_status set_string(const char* attribute, const char* value);
    host_status set_int3(const char* attribute, int32_t a, int32_t b, int32_t c);
    host_status set_bool(const char* attribute, bool value);
    int64_t output(const char* attribute);
    host_status deform(std::vector<double>& points, const Computation* computation = nullptr);
    const char* last_error() const;

private:
    host_status set(const char* attribute, const host_value& value);

    const host_node_class* class_;
    void* node_;
};

// A loaded plug-in module and the node types it registered.
class PluginHost {
public:
    // dlopen()s the module and calls its initializePlugin; throws HostError on failure.
    explicit PluginHost(const std::string& module_path);
    PluginHost(const PluginHost&) = delete;
    PluginHost& operator=(const PluginHost&) = delete;
    // Calls uninitializePlugin and dlclose()s the module. Every Node must be destroyed first.
    ~PluginHost();

    Node create_node(const std::string& type_name);
    bool has_type(const std::string& type_name) const;
    const std::vector<std::string>& messages() const noexcept { return messages_; }

private:
    static host_status register_node(void* host, const char* type_name, uint32_t type_id, const host_node_class* node_class) noexcept;
    static host_status deregister_node(void* host, const char* type_name) noexcept;
    static void display_info(void* host, const char* message) noexcept;

    void* module_ = nullptr;
    host_registry registry_;
    std::map<std::string, const host_node_class*> types_;
    std::vector<std::string> messages_;
};

}  // namespace plugin_host

#endif
