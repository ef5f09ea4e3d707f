// Downstream C++17 module: uses the installed cagecast.hpp and reports through a C entry point.
#include <cagecast.hpp>

#include <cstdio>

namespace {

const double positions[12] = {1, 1, 1, 1, -1, -1, -1, 1, -1, -1, -1, 1};
const uint32_t counts[4] = {3, 3, 3, 3};
const uint32_t indices[12] = {0, 1, 2, 0, 3, 1, 0, 2, 3, 1, 3, 2};

}  // namespace

// 0 when a closed tetrahedron is accepted and an open one is refused with CAGECAST_OPEN_SURFACE.
extern "C" __attribute__((visibility("default"))) int downstream_module_check() {
    try {
        cagecast::check_version();
        const cagecast::Mesh mesh = cagecast::Mesh::create(positions, counts, indices);
        if (mesh.genus() != 0) {
            return 1;
        }
        cagecast::Mesh::create(positions, cagecast::Span<uint32_t>(counts, 3), cagecast::Span<uint32_t>(indices, 9));
    } catch (const cagecast::Error& error) {
        if (error.status() == CAGECAST_OPEN_SURFACE) {
            return 0;
        }
        std::fprintf(stderr, "module: %s\n", error.what());
    }
    return 1;
}
