/*
 * host_api.h: the interface between a DCC-like host and a deformer plug-in module, shaped
 * after Maya's (MFnPlugin registration, MPxDeformerNode::deform, MStatus, MComputation).
 * Plain C so that any host can implement it; the plug-in is C++.
 *
 * Life cycle, as Maya loads a plug-in:
 *   1. the host dlopen()s the module and calls its exported initializePlugin(registry); the
 *      plug-in calls registry->register_node() once per node type it provides;
 *   2. the host creates node instances through the registered type's create(), sets their input
 *      attributes with set_input() (each set marks what depends on it dirty, like the DG), and
 *      evaluates them with deform(), which reads the input geometry's points and writes the
 *      deformed points in place (MItGeometry semantics); get_output() reads output attributes;
 *   3. the host destroys every instance, calls uninitializePlugin(registry) (the plug-in
 *      deregisters its types) and dlclose()s the module.
 *
 * Threads: the host may evaluate different node instances on different threads at once; one
 * instance is used by one thread at a time. initializePlugin and uninitializePlugin run alone.
 * Memory handed across (attribute values, points) stays owned by the side that passed it and
 * is only valid during the call; nodes copy what they keep.
 */
#ifndef CAGECAST_HOST_API_H
#define CAGECAST_HOST_API_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define HOST_API_VERSION 1

/* Status of every host <-> plug-in call, in the manner of Maya's MStatus codes. */
typedef enum host_status {
    HOST_SUCCESS = 0,
    HOST_FAILURE = 1,             /* the computation failed on valid-looking input */
    HOST_INSUFFICIENT_MEMORY = 2,
    HOST_INVALID_PARAMETER = 3,   /* an input value is wrong (bad mesh, bad rig, wrong size) */
    HOST_UNKNOWN_PARAMETER = 4,   /* no attribute of that name */
    HOST_NOT_IMPLEMENTED = 5,
    HOST_NOT_FOUND = 6,           /* a named thing (joint, node type) does not exist */
    HOST_INTERRUPTED = 7          /* the user interrupted the computation */
} host_status;

/* A polygon mesh: xyz positions, corner counts per face, flat zero-based indices. */
typedef struct host_mesh {
    const double *positions;
    size_t vertex_count;
    const uint32_t *face_counts;
    size_t face_count;
    const uint32_t *face_indices;
    size_t index_count;
} host_mesh;

/* A rest skeleton: xyz joint positions, parents (-1 for the root), names (may be NULL). */
typedef struct host_skeleton {
    const double *positions;
    const int32_t *parents;
    const char *const *names;
    size_t joint_count;
} host_skeleton;

typedef enum host_value_type {
    HOST_VALUE_MESH = 0,
    HOST_VALUE_SKELETON = 1,
    HOST_VALUE_STRING = 2,
    HOST_VALUE_INT3 = 3,
    HOST_VALUE_BOOL = 4,
    HOST_VALUE_INT64 = 5
} host_value_type;

/* One attribute value; `type` says which member is meant. */
typedef struct host_value {
    host_value_type type;
    union {
        host_mesh mesh;
        host_skeleton skeleton;
        const char *string;
        int32_t int3[3];
        bool boolean;
        int64_t int64;
    } as;
} host_value;

/* The evaluation context the host passes to deform() (Maya: MComputation). The plug-in
 * reports progress and polls for an interrupt; both may be called from worker threads at once. */
typedef struct host_computation {
    void *context;
    void (*set_progress)(void *context, const char *stage, double fraction);
    bool (*is_interrupt_requested)(void *context);
} host_computation;

/* A node type's entry points (Maya: the creator function plus the MPxDeformerNode methods). */
typedef struct host_node_class {
    void *(*create)(void);
    void (*destroy)(void *node);
    host_status (*set_input)(void *node, const char *attribute, const host_value *value);
    host_status (*get_output)(void *node, const char *attribute, host_value *out_value);
    host_status (*deform)(void *node, double *points, size_t point_count, const host_computation *computation);
    /* Why the last call on this node failed; valid until the node's next call. */
    const char *(*last_error)(void *node);
} host_node_class;

/* What the host hands to initializePlugin / uninitializePlugin (Maya: MFnPlugin). */
typedef struct host_registry {
    uint32_t api_version; /* HOST_API_VERSION of the host */
    void *host;
    host_status (*register_node)(void *host, const char *type_name, uint32_t type_id, const host_node_class *node_class);
    host_status (*deregister_node)(void *host, const char *type_name);
    void (*display_info)(void *host, const char *message);
} host_registry;

/* The module's exported entry points, looked up with dlsym by these names. */
typedef host_status (*host_initialize_plugin_fn)(const host_registry *registry);
typedef host_status (*host_uninitialize_plugin_fn)(const host_registry *registry);

#ifdef __cplusplus
}
#endif

#endif
