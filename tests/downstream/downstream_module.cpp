// Downstream C++17 module: uses the installed C API from C++ and reports through a C entry point.
#include <cagecast.h>

#include <cstdio>
#include <memory>

namespace {

struct MeshDeleter {
    void operator()(cagecast_mesh* mesh) const noexcept { cagecast_mesh_free(mesh); }
};

const double positions[12] = {1, 1, 1, 1, -1, -1, -1, 1, -1, -1, -1, 1};
const uint32_t counts[4] = {3, 3, 3, 3};
const uint32_t indices[12] = {0, 1, 2, 0, 3, 1, 0, 2, 3, 1, 3, 2};

}  // namespace

extern "C" __attribute__((visibility("default"))) int downstream_module_check() {
    cagecast_mesh* raw = nullptr;
    if (cagecast_mesh_create(positions, 4, counts, 4, indices, 12, &raw) != CAGECAST_OK) {
        std::fprintf(stderr, "module: %s\n", cagecast_last_error());
        return 1;
    }
    std::unique_ptr<cagecast_mesh, MeshDeleter> mesh(raw);
    uint32_t genus = 1;
    return cagecast_mesh_genus(mesh.get(), &genus) == CAGECAST_OK && genus == 0 ? 0 : 1;
}
