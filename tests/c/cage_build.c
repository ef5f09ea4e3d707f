/*
 * cage_build: the C API end to end, in C99.
 *
 *   cage_build SKIN.obj SKELETON.json OUT_CAGE.obj
 *
 * 1. Bad input through every call family: NULL pointers, open and non-manifold meshes, NaN
 *    vertices, indices out of range, small buffers, bad skeletons, unknown joints, a cancel;
 *    each must return its documented status, a non-empty cagecast_last_error() and leave the
 *    out-parameter untouched.
 * 2. Builds the cage of SKIN around SKELETON at densities (8, 4, 2) with end joints
 *    hand_l, hand_r, foot_l, foot_r, head, and writes it to OUT_CAGE.obj ("%.17g" coordinates)
 *    so that a caller can compare it with `cagecast cage ... --density 8,4,2`.
 * 3. Binds the skin's vertices to that cage and checks deformation, mapping and measurement
 *    (the rest cage reproduces the points; bad points, short buffers, mismatched cages), and
 *    the repair's refusals (NULL arguments, bad options, a cancel that leaves the cage alone)
 *    and an incomplete repair (no rounds allowed): CAGECAST_REPAIR_INCOMPLETE, the pairs named,
 *    the report written.
 *
 * Exit status 0 when every check passed.
 */
#include "cagecast.h"
#include "sample_io.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int failures = 0;

/* Checks one call's status against the expected one; a failure must come with a message. */
static void expect_status(const char *what, cagecast_status got, cagecast_status want) {
    const char *message = cagecast_last_error();
    if (got != want) {
        fprintf(stderr, "FAIL %s: got %s, expected %s (%s)\n", what, cagecast_status_name((int32_t)got),
                cagecast_status_name((int32_t)want), message);
        failures += 1;
    } else if (want != CAGECAST_OK && (message == NULL || message[0] == '\0')) {
        fprintf(stderr, "FAIL %s: %s without a cagecast_last_error() message\n", what, cagecast_status_name((int32_t)got));
        failures += 1;
    } else if (want == CAGECAST_OK && message[0] != '\0') {
        fprintf(stderr, "FAIL %s: success left the message \"%s\"\n", what, message);
        failures += 1;
    } else {
        printf("ok   %s: %s%s%s\n", what, cagecast_status_name((int32_t)got), want == CAGECAST_OK ? "" : ": ", message);
    }
}

static void expect_true(const char *what, int condition) {
    if (!condition) {
        fprintf(stderr, "FAIL %s\n", what);
        failures += 1;
    }
}

/* A regular tetrahedron, faces counter-clockwise seen from outside. */
static const double tetra_positions[12] = {1, 1, 1, 1, -1, -1, -1, 1, -1, -1, -1, 1};
static const uint32_t tetra_counts[4] = {3, 3, 3, 3};
static const uint32_t tetra_indices[12] = {0, 1, 2, 0, 3, 1, 0, 2, 3, 1, 3, 2};

/* Sentinel an out-parameter must keep when a call fails. */
#define UNTOUCHED ((void *)&failures)

static cagecast_status make_mesh(const double *positions, size_t vertex_count, const uint32_t *counts, size_t face_count,
                                 const uint32_t *indices, size_t index_count, cagecast_mesh **out) {
    return cagecast_mesh_create(positions, vertex_count, counts, face_count, indices, index_count, out);
}

static void check_bad_meshes(void) {
    cagecast_mesh *mesh = (cagecast_mesh *)UNTOUCHED;
    double nan_positions[12];
    uint32_t far_indices[12];
    /* Two tetrahedra glued along edge 0-1: that edge has four faces. */
    static const double bowtie_positions[18] = {1, 1, 1, 1, -1, -1, -1, 1, -1, -1, -1, 1, 3, 0, 1, 3, 1, -1};
    static const uint32_t bowtie_counts[8] = {3, 3, 3, 3, 3, 3, 3, 3};
    static const uint32_t bowtie_indices[24] = {0, 1, 2, 0, 3, 1, 0, 2, 3, 1, 3, 2, 0, 1, 4, 0, 5, 1, 0, 4, 5, 1, 5, 4};

    expect_status("mesh: NULL positions", make_mesh(NULL, 4, tetra_counts, 4, tetra_indices, 12, &mesh),
                  CAGECAST_NULL_ARGUMENT);
    expect_status("mesh: NULL face counts", make_mesh(tetra_positions, 4, NULL, 4, tetra_indices, 12, &mesh),
                  CAGECAST_NULL_ARGUMENT);
    expect_status("mesh: NULL out_mesh", make_mesh(tetra_positions, 4, tetra_counts, 4, tetra_indices, 12, NULL),
                  CAGECAST_NULL_ARGUMENT);
    expect_status("mesh: open (a face missing)", make_mesh(tetra_positions, 4, tetra_counts, 3, tetra_indices, 9, &mesh),
                  CAGECAST_OPEN_SURFACE);
    expect_status("mesh: non-manifold edge", make_mesh(bowtie_positions, 6, bowtie_counts, 8, bowtie_indices, 24, &mesh),
                  CAGECAST_NON_MANIFOLD_EDGE);
    memcpy(nan_positions, tetra_positions, sizeof nan_positions);
    nan_positions[7] = nan("");
    expect_status("mesh: NaN vertex", make_mesh(nan_positions, 4, tetra_counts, 4, tetra_indices, 12, &mesh),
                  CAGECAST_NON_FINITE_VERTEX);
    expect_true("mesh: NaN message names vertex 2", strstr(cagecast_last_error(), "vertex 2") != NULL);
    memcpy(far_indices, tetra_indices, sizeof far_indices);
    far_indices[5] = 4;
    expect_status("mesh: index out of range", make_mesh(tetra_positions, 4, tetra_counts, 4, far_indices, 12, &mesh),
                  CAGECAST_INDEX_OUT_OF_RANGE);
    expect_status("mesh: counts and indices disagree", make_mesh(tetra_positions, 4, tetra_counts, 4, tetra_indices, 11, &mesh),
                  CAGECAST_MALFORMED_MESH);
    expect_true("mesh: out_mesh untouched by failures", mesh == (cagecast_mesh *)UNTOUCHED);
}

static void check_small_buffers(void) {
    cagecast_mesh *mesh = NULL;
    uint32_t triangles[12], polygons[4], genus = 7;
    expect_status("mesh: tetrahedron", make_mesh(tetra_positions, 4, tetra_counts, 4, tetra_indices, 12, &mesh), CAGECAST_OK);
    expect_true("mesh: 4 triangles", cagecast_mesh_triangle_count(mesh) == 4 && cagecast_mesh_vertex_count(mesh) == 4);
    expect_status("mesh_copy_triangles: buffer one short", cagecast_mesh_copy_triangles(mesh, triangles, 11, NULL, 0),
                  CAGECAST_BUFFER_TOO_SMALL);
    expect_status("mesh_copy_triangles: NULL out", cagecast_mesh_copy_triangles(mesh, NULL, 12, NULL, 0), CAGECAST_NULL_ARGUMENT);
    expect_status("mesh_copy_triangles: polygons one short", cagecast_mesh_copy_triangles(mesh, triangles, 12, polygons, 3),
                  CAGECAST_BUFFER_TOO_SMALL);
    expect_status("mesh_copy_triangles: exact buffer", cagecast_mesh_copy_triangles(mesh, triangles, 12, polygons, 4), CAGECAST_OK);
    expect_status("mesh_genus: NULL mesh", cagecast_mesh_get_genus(NULL, &genus), CAGECAST_NULL_ARGUMENT);
    expect_true("mesh_genus: untouched on failure", genus == 7);
    expect_status("mesh_genus", cagecast_mesh_get_genus(mesh, &genus), CAGECAST_OK);
    expect_true("mesh_genus: tetrahedron has genus 0", genus == 0);
    expect_true("counts of NULL handles are 0",
                cagecast_mesh_vertex_count(NULL) == 0 && cagecast_cage_vertex_count(NULL) == 0 && cagecast_skeleton_joint_count(NULL) == 0);
    cagecast_mesh_free(mesh);
    cagecast_mesh_free(NULL);
    cagecast_cage_free(NULL);
    cagecast_skeleton_free(NULL);
}

static void check_bad_skeletons(void) {
    static const double positions[9] = {0, 0, 0, 0, 1, 0, 0, 2, 0};
    static const int32_t far_parent[3] = {-1, 0, 5};
    static const int32_t two_roots[3] = {-1, -1, 1};
    static const int32_t cycle[3] = {-1, 2, 1};
    static const int32_t chain[3] = {-1, 0, 1};
    const char *names[3] = {"root", "middle", "tip"};
    double nan_positions[9];
    cagecast_skeleton *skeleton = (cagecast_skeleton *)UNTOUCHED;
    uint32_t index = 99;

    expect_status("skeleton: parent out of range", cagecast_skeleton_create(positions, far_parent, 3, names, &skeleton),
                  CAGECAST_PARENT_OUT_OF_RANGE);
    expect_status("skeleton: two roots", cagecast_skeleton_create(positions, two_roots, 3, names, &skeleton), CAGECAST_ROOT_COUNT);
    expect_status("skeleton: cycle", cagecast_skeleton_create(positions, cycle, 3, names, &skeleton), CAGECAST_SKELETON_CYCLE);
    memcpy(nan_positions, positions, sizeof nan_positions);
    nan_positions[4] = nan("");
    expect_status("skeleton: NaN joint", cagecast_skeleton_create(nan_positions, chain, 3, names, &skeleton),
                  CAGECAST_MALFORMED_SKELETON);
    expect_status("skeleton: NULL parents", cagecast_skeleton_create(positions, NULL, 3, names, &skeleton), CAGECAST_NULL_ARGUMENT);
    expect_true("skeleton: out_skeleton untouched by failures", skeleton == (cagecast_skeleton *)UNTOUCHED);

    expect_status("skeleton: chain", cagecast_skeleton_create(positions, chain, 3, names, &skeleton), CAGECAST_OK);
    expect_status("find_joint: unknown name", cagecast_skeleton_find_joint(skeleton, "elbow", &index), CAGECAST_JOINT_NOT_FOUND);
    expect_true("find_joint: message names the joint", strstr(cagecast_last_error(), "elbow") != NULL);
    expect_status("find_joint: NULL name", cagecast_skeleton_find_joint(skeleton, NULL, &index), CAGECAST_NULL_ARGUMENT);
    expect_true("find_joint: index untouched on failure", index == 99);
    expect_status("find_joint: tip", cagecast_skeleton_find_joint(skeleton, "tip", &index), CAGECAST_OK);
    expect_true("find_joint: tip is joint 2", index == 2);
    cagecast_skeleton_free(skeleton);
}

/* Progress callback that cancels at its first report and counts its calls. */
static bool cancel_at_once(const char *stage, double fraction, void *user_data) {
    (void)stage;
    (void)fraction;
    *(int *)user_data += 1;
    return false;
}

/* Builds the cage; on failure reports and returns NULL. */
static cagecast_cage *build_cage(const cagecast_mesh *skin, const cagecast_skeleton *skeleton, const uint32_t *ends,
                                 size_t end_count) {
    cagecast_cage_options options;
    cagecast_cage *cage = NULL;
    expect_status("cage_options_init", cagecast_cage_options_init(&options), CAGECAST_OK);
    options.cross_section = 8;
    options.bone_sections = 4;
    options.rings = 2;
    expect_status("cage_build: densities 8,4,2", cagecast_cage_build(skin, skeleton, ends, end_count, &options, NULL, NULL, &cage),
                  CAGECAST_OK);
    return cage;
}

static void check_bad_cage_builds(const cagecast_mesh *skin, const cagecast_skeleton *skeleton, const uint32_t *ends,
                                  size_t end_count) {
    cagecast_cage *cage = (cagecast_cage *)UNTOUCHED;
    cagecast_cage_options options;
    uint32_t bad_ends[5];
    int calls = 0;
    expect_status("cage_options_init: NULL", cagecast_cage_options_init(NULL), CAGECAST_NULL_ARGUMENT);
    expect_status("cage_options_init", cagecast_cage_options_init(&options), CAGECAST_OK);
    options.struct_size -= 4;
    expect_status("cage_build: options of another struct_size",
                  cagecast_cage_build(skin, skeleton, ends, end_count, &options, NULL, NULL, &cage), CAGECAST_INVALID_ARGUMENT);
    expect_true("cage_build: the message names struct_size", strstr(cagecast_last_error(), "struct_size") != NULL);
    cagecast_cage_options_init(&options);
    expect_status("cage_build: NULL skin", cagecast_cage_build(NULL, skeleton, ends, end_count, NULL, NULL, NULL, &cage),
                  CAGECAST_NULL_ARGUMENT);
    expect_status("cage_build: NULL end joints", cagecast_cage_build(skin, skeleton, NULL, end_count, NULL, NULL, NULL, &cage),
                  CAGECAST_NULL_ARGUMENT);
    expect_status("cage_build: NULL out_cage", cagecast_cage_build(skin, skeleton, ends, end_count, NULL, NULL, NULL, NULL),
                  CAGECAST_NULL_ARGUMENT);
    memcpy(bad_ends, ends, end_count * sizeof *ends);
    bad_ends[1] = 100000;
    expect_status("cage_build: end joint out of range",
                  cagecast_cage_build(skin, skeleton, bad_ends, end_count, NULL, NULL, NULL, &cage), CAGECAST_UNKNOWN_END_JOINT);
    bad_ends[1] = bad_ends[0];
    expect_status("cage_build: duplicate end joint", cagecast_cage_build(skin, skeleton, bad_ends, end_count, NULL, NULL, NULL, &cage),
                  CAGECAST_BAD_END_JOINTS);
    options.cross_section = 7;
    expect_status("cage_build: odd cross-section", cagecast_cage_build(skin, skeleton, ends, end_count, &options, NULL, NULL, &cage),
                  CAGECAST_INVALID_ARGUMENT);
    expect_status("cage_build: cancelled", cagecast_cage_build(skin, skeleton, ends, end_count, NULL, cancel_at_once, &calls, &cage),
                  CAGECAST_CANCELLED);
    expect_true("cage_build: progress was called", calls >= 1);
    expect_true("cage_build: out_cage untouched by failures", cage == (cagecast_cage *)UNTOUCHED);
}

/* Repair's argument checks, and a cancel that must leave the cage as it was. */
static void check_repair_refusals(cagecast_cage *cage, const cagecast_mesh *skin) {
    cagecast_repair_report report;
    cagecast_repair_options options;
    size_t n = 3 * cagecast_cage_vertex_count(cage);
    double *before = (double *)malloc(n * sizeof(double));
    double *after = (double *)malloc(n * sizeof(double));
    int calls = 0;
    if (before == NULL || after == NULL) {
        fprintf(stderr, "out of memory\n");
        failures += 1;
    } else {
        expect_status("repair_options_init", cagecast_repair_options_init(&options), CAGECAST_OK);
        expect_status("repair_report_init", cagecast_repair_report_init(&report), CAGECAST_OK);
        expect_status("cage_repair: NULL cage", cagecast_cage_repair(NULL, skin, NULL, NULL, NULL, &report), CAGECAST_NULL_ARGUMENT);
        expect_status("cage_repair: NULL skin", cagecast_cage_repair(cage, NULL, NULL, NULL, NULL, &report), CAGECAST_NULL_ARGUMENT);
        expect_true("repair_options_init: 16 patch steps, folds repaired too", options.patch_steps == 16 && !options.stop_when_solid);
        options.patch_steps = 0;
        expect_status("cage_repair: no patch steps", cagecast_cage_repair(cage, skin, &options, NULL, NULL, &report), CAGECAST_INVALID_ARGUMENT);
        cagecast_repair_options_init(&options);
        options.candidates_per_vertex = 0;
        expect_status("cage_repair: no candidates", cagecast_cage_repair(cage, skin, &options, NULL, NULL, &report), CAGECAST_INVALID_ARGUMENT);
        expect_status("cage positions before", cagecast_cage_copy_positions(cage, before, n), CAGECAST_OK);
        expect_status("cage_repair: cancelled", cagecast_cage_repair(cage, skin, NULL, cancel_at_once, &calls, &report), CAGECAST_CANCELLED);
        expect_status("cage positions after", cagecast_cage_copy_positions(cage, after, n), CAGECAST_OK);
        expect_true("cage_repair: a cancelled repair leaves the cage as it was", calls >= 1 && memcmp(before, after, n * sizeof(double)) == 0);
        cagecast_repair_options_init(&options);
        expect_true("repair_options_init: no round limit", options.max_iterations == 0xFFFFFFFFu);
        options.max_iterations = 0;
        cagecast_repair_report_init(&report);
        expect_status("cage_repair: no rounds allowed", cagecast_cage_repair(cage, skin, &options, NULL, NULL, &report),
                      CAGECAST_REPAIR_INCOMPLETE);
        expect_true("cage_repair: an incomplete repair names the pairs",
                    strstr(cagecast_last_error(), "pairs of cage faces that intersect or touch: faces ") != NULL);
        expect_true("cage_repair: an incomplete repair writes its report",
                    report.intersecting_pairs_after > 0 && report.intersecting_pairs_after == report.intersecting_pairs_before);
    }
    free(before);
    free(after);
}

/* Copies the cage out and writes it as OBJ; also exercises the small-buffer checks. */
static int write_cage(const cagecast_cage *cage, const char *path) {
    size_t vertices = cagecast_cage_vertex_count(cage), triangles = cagecast_cage_triangle_count(cage);
    double *positions = (double *)malloc(3 * vertices * sizeof(double));
    uint32_t *indices = (uint32_t *)malloc(3 * triangles * sizeof(uint32_t));
    uint32_t *joints = (uint32_t *)malloc(vertices * sizeof(uint32_t));
    cagecast_cage_stats stats;
    int written = -1;
    if (positions == NULL || indices == NULL || joints == NULL) {
        fprintf(stderr, "out of memory\n");
        failures += 1;
    } else {
        expect_status("cage_copy_positions: buffer one short", cagecast_cage_copy_positions(cage, positions, 3 * vertices - 1),
                      CAGECAST_BUFFER_TOO_SMALL);
        expect_status("cage_copy_triangles: buffer one short", cagecast_cage_copy_triangles(cage, indices, 3 * triangles - 1),
                      CAGECAST_BUFFER_TOO_SMALL);
        expect_status("cage_copy_sources: buffer one short", cagecast_cage_copy_sources(cage, joints, vertices - 1, NULL, 0, NULL, 0),
                      CAGECAST_BUFFER_TOO_SMALL);
        stats.struct_size = 0;
        expect_status("cage_get_stats: struct_size 0", cagecast_cage_get_stats(cage, &stats), CAGECAST_INVALID_ARGUMENT);
        expect_status("cage_stats_init", cagecast_cage_stats_init(&stats), CAGECAST_OK);
        expect_status("cage_copy_positions", cagecast_cage_copy_positions(cage, positions, 3 * vertices), CAGECAST_OK);
        expect_status("cage_copy_triangles", cagecast_cage_copy_triangles(cage, indices, 3 * triangles), CAGECAST_OK);
        expect_status("cage_copy_sources", cagecast_cage_copy_sources(cage, joints, vertices, NULL, 0, NULL, 0), CAGECAST_OK);
        expect_status("cage_get_stats", cagecast_cage_get_stats(cage, &stats), CAGECAST_OK);
        expect_true("cage stats agree with the counts", stats.vertex_count == vertices && stats.triangle_count == triangles);
        expect_true("closed triangle cage: 2V - 4 = T", 2 * vertices == triangles + 4);
        written = sample_write_triangles_obj(path, positions, vertices, indices, triangles);
        if (written != 0) {
            fprintf(stderr, "FAIL cannot write %s\n", path);
            failures += 1;
        } else {
            printf("cage: %lu vertices, %lu triangles, %lu rays cast, %lu replaced, %lu out of a cavity -> %s\n", (unsigned long)vertices,
                   (unsigned long)triangles, (unsigned long)stats.rays_cast, (unsigned long)stats.rays_replaced,
                   (unsigned long)stats.rays_through_cavities, path);
        }
    }
    free(positions);
    free(indices);
    free(joints);
    return written;
}

/* Largest |a - b| over n doubles. */
static double max_difference(const double *a, const double *b, size_t n) {
    double worst = 0;
    size_t i;
    for (i = 0; i < n; ++i) {
        worst = fmax(worst, fabs(a[i] - b[i]));
    }
    return worst;
}

/* Length of the bounding box diagonal of n points. */
static double diagonal_of(const double *points, size_t n) {
    double low[3], high[3], sum = 0;
    size_t i;
    int k;
    for (k = 0; k < 3; ++k) {
        low[k] = high[k] = points[k];
    }
    for (i = 0; i < n; ++i) {
        for (k = 0; k < 3; ++k) {
            low[k] = fmin(low[k], points[3 * i + k]);
            high[k] = fmax(high[k], points[3 * i + k]);
        }
    }
    for (k = 0; k < 3; ++k) {
        sum += (high[k] - low[k]) * (high[k] - low[k]);
    }
    return sqrt(sum);
}

/* Binding, deformation, the streaming map and measurement, on the skin's own vertices. */
static void check_binding(const cagecast_cage *cage, const cagecast_mesh *skin, const double *points, size_t point_count) {
    cagecast_binding *binding = (cagecast_binding *)UNTOUCHED;
    cagecast_distance_stats stats;
    size_t n = 3 * point_count, cage_values = 3 * cagecast_cage_vertex_count(cage);
    double *deformed = (double *)malloc(n * sizeof(double));
    double *mapped = (double *)malloc(n * sizeof(double));
    double *cage_positions = (double *)malloc(cage_values * sizeof(double));
    double bad_points[6] = {0, 1, 0, 0, 0, 0};
    int calls = 0;
    cagecast_distance_stats_init(&stats);
    if (deformed == NULL || mapped == NULL || cage_positions == NULL) {
        fprintf(stderr, "out of memory\n");
        failures += 1;
        free(deformed);
        free(mapped);
        free(cage_positions);
        return;
    }
    bad_points[4] = nan("");
    expect_status("binding_create: no points", cagecast_binding_create(cage, points, 0, NULL, NULL, &binding), CAGECAST_EMPTY_POINTS);
    expect_status("binding_create: NaN point", cagecast_binding_create(cage, bad_points, 2, NULL, NULL, &binding),
                  CAGECAST_NON_FINITE_POINT);
    expect_status("binding_create: NULL cage", cagecast_binding_create(NULL, points, point_count, NULL, NULL, &binding),
                  CAGECAST_NULL_ARGUMENT);
    expect_status("binding_create: cancelled", cagecast_binding_create(cage, points, point_count, cancel_at_once, &calls, &binding),
                  CAGECAST_CANCELLED);
    expect_true("binding_create: out_binding untouched by failures", binding == (cagecast_binding *)UNTOUCHED);
    expect_status("binding_create: skin vertices", cagecast_binding_create(cage, points, point_count, NULL, NULL, &binding), CAGECAST_OK);
    expect_true("binding_point_count", cagecast_binding_point_count(binding) == point_count && cagecast_binding_point_count(NULL) == 0);
    expect_status("binding_deform: buffer one short", cagecast_binding_deform(binding, cage, deformed, n - 1), CAGECAST_BUFFER_TOO_SMALL);
    expect_status("binding_deform: rest cage", cagecast_binding_deform(binding, cage, deformed, n), CAGECAST_OK);
    /* Bindings store f32 weights; the header's budget is 1e-6 of the cage's size. */
    printf("     rest-cage reproduction error: %.3g of the skin's diagonal\n", max_difference(deformed, points, n) / diagonal_of(points, point_count));
    expect_true("binding_deform: the rest cage reproduces the points (1e-6 of the diagonal)",
                max_difference(deformed, points, n) < 1e-6 * diagonal_of(points, point_count));
    expect_status("cage_copy_positions", cagecast_cage_copy_positions(cage, cage_positions, cage_values), CAGECAST_OK);
    expect_status("binding_deform_positions: one vertex short",
                  cagecast_binding_deform_positions(binding, cage_positions, cage_values / 3 - 1, deformed, n),
                  CAGECAST_CONNECTIVITY_MISMATCH);
    expect_status("binding_deform_positions: rest positions",
                  cagecast_binding_deform_positions(binding, cage_positions, cage_values / 3, deformed, n), CAGECAST_OK);
    expect_status("map_points: rest cage to itself", cagecast_cage_map_points(cage, cage, points, point_count, NULL, NULL, mapped, n),
                  CAGECAST_OK);
    expect_true("map_points equals bind + deform bit for bit", memcmp(mapped, deformed, n * sizeof(double)) == 0);
    expect_status("measure_distance: the skin's vertices to the skin",
                  cagecast_mesh_measure_distance(skin, points, point_count, NULL, NULL, &stats), CAGECAST_OK);
    expect_true("measure_distance: vertices lie on their surface", stats.count == point_count && stats.max < 1e-9);
    expect_status("measure_distance: NaN point", cagecast_mesh_measure_distance(skin, bad_points, 2, NULL, NULL, &stats),
                  CAGECAST_NON_FINITE_POINT);
    cagecast_binding_free(binding);
    cagecast_binding_free(NULL);
    free(deformed);
    free(mapped);
    free(cage_positions);
}

/* The skin fit: refusals; a mapped skin that is the skin itself only pulls points left outside
   it to just under it; a mapped skin 1% too big pulls its vertices back. The points are the
   skin's vertices pushed 1% of the way out from their centroid, then fitted in place. */
static void check_skin_fit(const cagecast_mesh *skin, const double *vertices, size_t vertex_count) {
    size_t n = 3 * vertex_count, i, k;
    double *points = (double *)malloc(n * sizeof(double));
    double *fitted = (double *)malloc(n * sizeof(double));
    double centre[3] = {0, 0, 0}, bad_points[6] = {0, 1, 0, 0, 0, 0};
    cagecast_skin_fit_report report;
    cagecast_distance_stats before, after;
    cagecast_skin_fit_report_init(&report);
    cagecast_distance_stats_init(&before);
    cagecast_distance_stats_init(&after);
    if (points == NULL || fitted == NULL) {
        fprintf(stderr, "out of memory\n");
        failures += 1;
        free(points);
        free(fitted);
        return;
    }
    bad_points[4] = nan("");
    for (i = 0; i < n; ++i) {
        centre[i % 3] += vertices[i] / (double)vertex_count;
    }
    for (i = 0; i < vertex_count; ++i) {
        for (k = 0; k < 3; ++k) {
            points[3 * i + k] = centre[k] + 1.01 * (vertices[3 * i + k] - centre[k]);
        }
    }
    expect_status("skin_fit: NULL skin", cagecast_mesh_fit_points(NULL, vertices, vertex_count, 0.02, points, vertex_count, fitted, n, NULL),
                  CAGECAST_NULL_ARGUMENT);
    expect_status("skin_fit: no points", cagecast_mesh_fit_points(skin, vertices, vertex_count, 0.02, points, 0, fitted, n, NULL), CAGECAST_EMPTY_POINTS);
    expect_status("skin_fit: NaN point", cagecast_mesh_fit_points(skin, vertices, vertex_count, 0.02, bad_points, 2, fitted, n, NULL),
                  CAGECAST_NON_FINITE_POINT);
    expect_status("skin_fit: zero radius", cagecast_mesh_fit_points(skin, vertices, vertex_count, 0.0, points, vertex_count, fitted, n, NULL),
                  CAGECAST_INVALID_ARGUMENT);
    expect_status("skin_fit: buffer one short",
                  cagecast_mesh_fit_points(skin, vertices, vertex_count, 0.02, points, vertex_count, fitted, n - 1, NULL), CAGECAST_BUFFER_TOO_SMALL);
    expect_status("skin_fit: a mapped skin on the skin",
                  cagecast_mesh_fit_points(skin, vertices, vertex_count, CAGECAST_SKIN_FIT_DEFAULT_RADIUS, points, vertex_count, fitted, n, &report),
                  CAGECAST_OK);
    /* No correction, so a point only moves when it is outside the skin (most are: pushed out
       from the centroid), and then to 1% of the radius under the skin, 2e-4 of the diagonal. */
    {
        size_t moved = 0;
        for (i = 0; i < vertex_count; ++i) {
            if (max_difference(points + 3 * i, fitted + 3 * i, 3) > 0.0) {
                for (k = 0; k < 3; ++k) {
                    fitted[3 * moved + k] = fitted[3 * i + k];
                }
                moved += 1;
            }
        }
        expect_status("skin_fit: pulled points to the skin", cagecast_mesh_measure_distance(skin, fitted, moved, NULL, NULL, &after),
                      CAGECAST_OK);
        expect_true("skin_fit: with the mapped skin on the skin, only points outside it move, to just under it",
                    moved == report.moved_points && moved > vertex_count / 2 &&
                        after.max <= 2.0001e-4 * diagonal_of(vertices, vertex_count));
    }
    expect_status("skin_fit: pushed vertices to the skin", cagecast_mesh_measure_distance(skin, points, vertex_count, NULL, NULL, &before), CAGECAST_OK);
    expect_status("skin_fit: in place", cagecast_mesh_fit_points(skin, points, vertex_count, 0.02, points, vertex_count, points, n, &report), CAGECAST_OK);
    expect_status("skin_fit: fitted vertices to the skin", cagecast_mesh_measure_distance(skin, points, vertex_count, NULL, NULL, &after), CAGECAST_OK);
    printf("     skin fit of a skin pushed out by 1%%: mean distance %.3g -> %.3g, %zu points moved\n", before.mean, after.mean, report.moved_points);
    expect_true("skin_fit: a mapped skin 1% too big pulls its own vertices more than halfway back to the skin",
                report.moved_points > 0 && after.mean < 0.5 * before.mean);
    free(points);
    free(fitted);
}

static const char *const end_joint_names[5] = {"hand_l", "hand_r", "foot_l", "foot_r", "head"};

int main(int argc, char **argv) {
    char error[512];
    sample_polygons polygons;
    sample_skeleton rig;
    cagecast_mesh *skin = NULL;
    cagecast_skeleton *skeleton = NULL;
    cagecast_cage *cage = NULL;
    uint32_t ends[5];
    size_t i;

    if (argc != 4) {
        fprintf(stderr, "usage: %s SKIN.obj SKELETON.json OUT_CAGE.obj\n", argv[0]);
        return 2;
    }
    snprintf(error, sizeof error, "%d.%d.%d", CAGECAST_VERSION_MAJOR, CAGECAST_VERSION_MINOR, CAGECAST_VERSION_PATCH);
    expect_true("version macros match cagecast_version()", strcmp(cagecast_version(), error) == 0);
    expect_status("version check against this header", CAGECAST_VERSION_CHECK(), CAGECAST_OK);
    expect_true("version number", cagecast_version_number() == CAGECAST_VERSION_NUMBER);
    expect_true("status names", strcmp(cagecast_status_name(CAGECAST_OPEN_SURFACE), "CAGECAST_OPEN_SURFACE") == 0 &&
                                    strcmp(cagecast_status_name(12345), "unknown status") == 0);
    check_bad_meshes();
    check_small_buffers();
    check_bad_skeletons();

    if (sample_read_obj(argv[1], &polygons, error, sizeof error) != 0 || sample_read_skeleton(argv[2], &rig, error, sizeof error) != 0) {
        fprintf(stderr, "%s\n", error);
        return 2;
    }
    expect_status("mesh_create: skin", make_mesh(polygons.positions, polygons.vertex_count, polygons.face_counts, polygons.face_count,
                                                 polygons.face_indices, polygons.index_count, &skin),
                  CAGECAST_OK);
    expect_status("skeleton_create: rig",
                  cagecast_skeleton_create(rig.positions, rig.parents, rig.joint_count, (const char *const *)rig.names, &skeleton),
                  CAGECAST_OK);
    for (i = 0; i < 5 && skeleton != NULL; ++i) {
        expect_status(end_joint_names[i], cagecast_skeleton_find_joint(skeleton, end_joint_names[i], &ends[i]), CAGECAST_OK);
    }
    if (skin != NULL && skeleton != NULL && failures == 0) {
        check_bad_cage_builds(skin, skeleton, ends, 5);
        cage = build_cage(skin, skeleton, ends, 5);
        if (cage != NULL) {
            write_cage(cage, argv[3]);
            check_binding(cage, skin, polygons.positions, polygons.vertex_count);
            check_skin_fit(skin, polygons.positions, polygons.vertex_count);
            check_repair_refusals(cage, skin);
        }
    }
    cagecast_cage_free(cage);
    cagecast_skeleton_free(skeleton);
    cagecast_mesh_free(skin);
    sample_skeleton_free(&rig);
    sample_polygons_free(&polygons);
    if (failures != 0) {
        fprintf(stderr, "%d check(s) failed\n", failures);
        return 1;
    }
    printf("all checks passed\n");
    return 0;
}
