/* cagecast.h compiles as strict C99 (-std=c99 -pedantic -Wall -Wextra -Werror) and links;
 * the version macros agree with the library. */
#include "cagecast.h"

#include <stdio.h>
#include <string.h>

int main(void) {
    char expected[32];
    cagecast_cage_options options;
    if (cagecast_cage_options_init(&options) != CAGECAST_OK || options.struct_size != sizeof options) {
        fprintf(stderr, "cagecast_cage_options_init failed\n");
        return 1;
    }
    snprintf(expected, sizeof expected, "%d.%d.%d", CAGECAST_VERSION_MAJOR, CAGECAST_VERSION_MINOR, CAGECAST_VERSION_PATCH);
    if (strcmp(expected, cagecast_version()) != 0) {
        fprintf(stderr, "header says %s, library says %s\n", expected, cagecast_version());
        return 1;
    }
    if (options.cross_section != 8 || options.bone_sections != 8 || options.rings != 4) {
        fprintf(stderr, "unexpected default densities %u,%u,%u\n", options.cross_section, options.bone_sections, options.rings);
        return 1;
    }
    printf("cagecast %s from C99\n", cagecast_version());
    return 0;
}
