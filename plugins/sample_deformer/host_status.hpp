// cagecast_status -> host_status (Maya-style MStatus codes), the one place the mapping lives.
#ifndef CAGECAST_SAMPLE_DEFORMER_HOST_STATUS_HPP
#define CAGECAST_SAMPLE_DEFORMER_HOST_STATUS_HPP

#include "cagecast.h"
#include "host_api.h"

namespace sample_deformer {

// - a library that cannot serve the header the plug-in was built with -> HOST_FAILURE
// - problems with the caller's values (meshes, rigs, options, sizes) -> HOST_INVALID_PARAMETER
// - a named joint that does not exist                                -> HOST_NOT_FOUND
// - geometry the method cannot handle (a joint outside the skin, a
//   ray missing the skin, a skin that is not a sphere or cannot be
//   mapped onto one for the repair)                                  -> HOST_FAILURE
// The switch lists every status without a default, so -Wswitch (-Werror) flags a status added
// to cagecast.h until it is mapped here.
// - the progress callback asked to stop                              -> HOST_INTERRUPTED
inline host_status host_status_of(cagecast_status status) noexcept {
    switch (status) {
        case CAGECAST_OK:
            return HOST_SUCCESS;
        case CAGECAST_UNKNOWN_END_JOINT:
        case CAGECAST_JOINT_NOT_FOUND:
            return HOST_NOT_FOUND;
        case CAGECAST_CANCELLED:
            return HOST_INTERRUPTED;
        case CAGECAST_NULL_ARGUMENT:
        case CAGECAST_INVALID_ARGUMENT:
        case CAGECAST_BUFFER_TOO_SMALL:
        case CAGECAST_MALFORMED_MESH:
        case CAGECAST_INDEX_OUT_OF_RANGE:
        case CAGECAST_NON_FINITE_VERTEX:
        case CAGECAST_DEGENERATE_FACE:
        case CAGECAST_OPEN_SURFACE:
        case CAGECAST_NON_MANIFOLD_EDGE:
        case CAGECAST_INCONSISTENT_ORIENTATION:
        case CAGECAST_DISCONNECTED_SURFACE:
        case CAGECAST_MALFORMED_SKELETON:
        case CAGECAST_PARENT_OUT_OF_RANGE:
        case CAGECAST_SKELETON_CYCLE:
        case CAGECAST_ROOT_COUNT:
        case CAGECAST_BAD_END_JOINTS:
        case CAGECAST_BODIES_DIFFER:
        case CAGECAST_CONNECTIVITY_MISMATCH:
        case CAGECAST_NON_FINITE_POINT:
        case CAGECAST_EMPTY_POINTS:
        case CAGECAST_MALFORMED_CAGE:
        case CAGECAST_HOST_CAGE_OPEN:
        case CAGECAST_HOST_CAGE_NON_MANIFOLD:
        case CAGECAST_HOST_CAGE_INCONSISTENT_ORIENTATION:
        case CAGECAST_HOST_CAGE_INSIDE_OUT:
        case CAGECAST_NON_ORIENTABLE_SURFACE:
        case CAGECAST_EMPTY_SOUP:
        case CAGECAST_SOUP_WITHOUT_VOLUME:
        case CAGECAST_ENVELOPE_GRID_TOO_LARGE:
            return HOST_INVALID_PARAMETER;
        case CAGECAST_JOINT_OUTSIDE_SKIN:
        case CAGECAST_RAY_MISSED_SKIN:
        case CAGECAST_NOT_GENUS_ZERO:
        case CAGECAST_SPHERE_MAP_FAILED:
        case CAGECAST_REPAIR_INCOMPLETE:
        case CAGECAST_WEIGHTS_UNDEFINED:
        case CAGECAST_VERSION_MISMATCH:
        case CAGECAST_NO_BODY:
        case CAGECAST_HOLE_NOT_CLOSABLE:
        case CAGECAST_SEVERAL_BODIES:
        case CAGECAST_ENVELOPE_NOTHING_INSIDE:
        case CAGECAST_ENVELOPE_FAILED:
        case CAGECAST_INTERNAL_ERROR:
            return HOST_FAILURE;
    }
    return HOST_FAILURE;  // a status newer than this plug-in
}

}  // namespace sample_deformer

#endif
