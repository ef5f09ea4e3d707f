// cagecast.h and cagecast.hpp compile as strict C++17 (-std=c++17 -pedantic -Wall -Wextra
// -Werror) and link; the version macros agree with the library.
#include "cagecast.h"
#include "cagecast.hpp"

#include <cstdio>
#include <string>

int main() {
    const std::string expected = std::to_string(CAGECAST_VERSION_MAJOR) + "." + std::to_string(CAGECAST_VERSION_MINOR) + "." +
                                 std::to_string(CAGECAST_VERSION_PATCH);
    if (expected != cagecast_version()) {
        std::fprintf(stderr, "header says %s, library says %s\n", expected.c_str(), cagecast_version());
        return 1;
    }
    cagecast_mesh* mesh = nullptr;
    const cagecast_status status = cagecast_mesh_create(nullptr, 3, nullptr, 1, nullptr, 3, &mesh);
    if (status != CAGECAST_NULL_ARGUMENT || mesh != nullptr || *cagecast_last_error() == '\0') {
        std::fprintf(stderr, "NULL arguments gave %s\n", cagecast_status_name(status));
        return 1;
    }
    std::printf("cagecast %s from C++17\n", cagecast_version());
    return 0;
}
