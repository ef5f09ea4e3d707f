/* A host's load-time version check, as the header's top comment prescribes. tests/c_api.rs
 * compiles it against the real header (it must load) and against copies that claim a newer
 * minor or another major version (it must refuse, with a message naming both versions). */
#include "cagecast.h"

#include <stdio.h>

int main(void) {
    if (CAGECAST_VERSION_CHECK() != CAGECAST_OK) {
        fprintf(stderr, "refusing to load: %s\n", cagecast_last_error());
        return 3;
    }
    printf("loaded cagecast %s\n", cagecast_version());
    return 0;
}
