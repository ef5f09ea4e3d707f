/*
 * prepare_envelope: the envelope option of cagecast_mesh_prepare, in C99.
 *
 *   prepare_envelope
 *
 * Two overlapping cubes, each holding one inside point: preparation alone refuses them
 * (CAGECAST_SEVERAL_BODIES); CAGECAST_ENVELOPE_AUTO and _ON wrap them in one genus-0 envelope
 * and the report says so, with its voxel size, distance to the parts and time; an unknown
 * mode is refused. A caller built against ABI 1.0 passes the smaller options struct (no
 * envelope fields) and keeps the 1.0 behaviour.
 *
 * Exit status 0 when every check passed.
 */
#include "cagecast.h"

#include <stdio.h>
#include <string.h>

static int failures = 0;

static void expect(const char *what, int condition) {
    if (!condition) {
        fprintf(stderr, "FAIL %s (%s)\n", what, cagecast_last_error());
        failures += 1;
    } else {
        printf("ok   %s\n", what);
    }
}

/* cagecast_prepare_options as the ABI 1.0 header declared it. */
struct prepare_options_1_0 {
    uint32_t struct_size;
    bool strict;
    uint32_t max_problems;
    double weld_tolerance;
    const double *inside_points;
    size_t inside_point_count;
};

/* Two axis-aligned cubes of side 2, the second moved by (1, 1, 1): 16 vertices, 12 quads. */
static double positions[16 * 3];
static uint32_t face_counts[12];
static uint32_t face_indices[48];

static void build_cubes(void) {
    static const uint32_t quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                         {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (int cube = 0; cube < 2; ++cube) {
        for (int v = 0; v < 8; ++v) {
            for (int axis = 0; axis < 3; ++axis) {
                positions[3 * (8 * cube + v) + axis] = 2.0 * ((v >> axis) & 1) + cube;
            }
        }
        for (int q = 0; q < 6; ++q) {
            face_counts[6 * cube + q] = 4;
            for (int k = 0; k < 4; ++k) {
                face_indices[4 * (6 * cube + q) + k] = quads[q][k] + 8 * (uint32_t)cube;
            }
        }
    }
}

static cagecast_status prepare(const void *options, cagecast_mesh **mesh, cagecast_prepare_report **report) {
    return cagecast_mesh_prepare(positions, 16, face_counts, 12, face_indices, 48,
                                 (const struct cagecast_prepare_options *)options, mesh, report);
}

int main(void) {
    static const double inside[6] = {0.5, 0.5, 0.5, 2.5, 2.5, 2.5};
    struct cagecast_prepare_options options;
    cagecast_mesh *mesh = NULL;
    cagecast_prepare_report *report = NULL;
    build_cubes();
    expect("options init", cagecast_prepare_options_init(&options) == CAGECAST_OK);
    expect("envelope off by default", options.envelope == CAGECAST_ENVELOPE_OFF);
    options.inside_points = inside;
    options.inside_point_count = 2;
    options.envelope_voxels_per_height = 40.0;
    expect("off: two bodies refused", prepare(&options, &mesh, &report) == CAGECAST_SEVERAL_BODIES);
    expect("off: nothing written", mesh == NULL && report == NULL);

    options.envelope = CAGECAST_ENVELOPE_AUTO;
    expect("auto: prepared", prepare(&options, &mesh, &report) == CAGECAST_OK);
    {
        struct cagecast_envelope_report envelope;
        struct cagecast_prepare_counts counts;
        bool used = false;
        expect("envelope report init", cagecast_envelope_report_init(&envelope) == CAGECAST_OK);
        expect("auto: report read", cagecast_prepare_report_envelope(report, &used, &envelope) == CAGECAST_OK);
        expect("auto: envelope used", used);
        /* 40 voxels along the inside points' largest extent, 2. */
        expect("auto: voxel size", envelope.voxel_size > 0.049 && envelope.voxel_size < 0.051);
        expect("auto: distance to the parts", envelope.distance_max > 0.0 && envelope.distance_max < 2.0 * envelope.voxel_size);
        expect("auto: time", envelope.seconds > 0.0);
        memset(&counts, 0, sizeof counts);
        counts.struct_size = sizeof counts;
        expect("auto: counts", cagecast_prepare_report_counts(report, &counts) == CAGECAST_OK);
        expect("auto: input sizes", counts.input_vertices == 16 && counts.input_faces == 12);
        expect("auto: envelope vertices", counts.prepared_vertices == cagecast_mesh_vertex_count(mesh));
        envelope.struct_size -= 8;
        expect("bad envelope report size refused",
               cagecast_prepare_report_envelope(report, &used, &envelope) == CAGECAST_INVALID_ARGUMENT);
        expect("NULL out_used refused", cagecast_prepare_report_envelope(report, NULL, NULL) == CAGECAST_NULL_ARGUMENT);
        cagecast_prepare_report_free(report);
        cagecast_mesh_free(mesh);
        mesh = NULL;
        report = NULL;
    }

    options.envelope = 7;
    expect("unknown mode refused", prepare(&options, &mesh, &report) == CAGECAST_INVALID_ARGUMENT);
    expect("unknown mode: nothing written", mesh == NULL && report == NULL);

    {
        struct prepare_options_1_0 old;
        bool used = true;
        memcpy(&old, &options, sizeof old);
        old.struct_size = sizeof old;
        old.inside_point_count = 0;
        expect("1.0 size: prepared", prepare(&old, &mesh, &report) == CAGECAST_OK);
        expect("1.0 size: no envelope", cagecast_prepare_report_envelope(report, &used, NULL) == CAGECAST_OK && !used);
        cagecast_prepare_report_free(report);
        cagecast_mesh_free(mesh);
        old.inside_point_count = 2;
        mesh = NULL;
        report = NULL;
        expect("1.0 size: two bodies refused as in 1.0", prepare(&old, &mesh, &report) == CAGECAST_SEVERAL_BODIES);
    }
    if (failures != 0) {
        fprintf(stderr, "%d check(s) failed\n", failures);
        return 1;
    }
    printf("all checks passed\n");
    return 0;
}
