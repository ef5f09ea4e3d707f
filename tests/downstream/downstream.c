/* Downstream C program: the installed C API works, and the C++ module that links it loads. */
#define _POSIX_C_SOURCE 200809L
#include <cagecast.h>

#include <dlfcn.h>
#include <stdio.h>
#include <string.h>

static const double positions[12] = {1, 1, 1, 1, -1, -1, -1, 1, -1, -1, -1, 1};
static const uint32_t counts[4] = {3, 3, 3, 3};
static const uint32_t indices[12] = {0, 1, 2, 0, 3, 1, 0, 2, 3, 1, 3, 2};

int main(void) {
    cagecast_mesh *mesh = NULL;
    void *module;
    int (*module_check)(void);
    cagecast_status status = CAGECAST_VERSION_CHECK();
    if (status != CAGECAST_OK) {
        fprintf(stderr, "refusing to run: %s\n", cagecast_last_error());
        return 1;
    }
    status = cagecast_mesh_create(positions, 4, counts, 4, indices, 12, &mesh);
    if (status != CAGECAST_OK || cagecast_mesh_triangle_count(mesh) != 4) {
        fprintf(stderr, "tetrahedron: %s %s\n", cagecast_status_name(status), cagecast_last_error());
        return 1;
    }
    cagecast_mesh_free(mesh);
    status = cagecast_mesh_create(positions, 4, counts, 3, indices, 9, &mesh);
    if (status != CAGECAST_OPEN_SURFACE) {
        fprintf(stderr, "open tetrahedron gave %s\n", cagecast_status_name(status));
        return 1;
    }
    module = dlopen(DOWNSTREAM_MODULE, RTLD_NOW | RTLD_LOCAL);
    if (module == NULL) {
        fprintf(stderr, "dlopen: %s\n", dlerror());
        return 1;
    }
    *(void **)&module_check = dlsym(module, "downstream_module_check");
    if (module_check == NULL || module_check() != 0) {
        fprintf(stderr, "downstream_module_check failed\n");
        dlclose(module);
        return 1;
    }
    dlclose(module);
    printf("downstream: cagecast %s from C and from a C++ module\n", cagecast_version());
    return 0;
}
