/*
 * obj_compare: whether two OBJ files hold the same mesh.
 *
 *   obj_compare A.obj B.obj [RELATIVE_TOLERANCE]
 *
 * The same faces (sizes and vertex indices) and the same number of vertices, each coordinate
 * equal within RELATIVE_TOLERANCE (default 1e-15) of the larger magnitude. Exit status 0 when
 * they match; otherwise the first difference is printed and the status is 1.
 */
#include "sample_io.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int same_faces(const sample_polygons *a, const sample_polygons *b) {
    size_t i;
    if (a->face_count != b->face_count || a->index_count != b->index_count) {
        fprintf(stderr, "different face counts: %lu faces / %lu indices vs %lu / %lu\n", (unsigned long)a->face_count,
                (unsigned long)a->index_count, (unsigned long)b->face_count, (unsigned long)b->index_count);
        return 0;
    }
    for (i = 0; i < a->face_count; ++i) {
        if (a->face_counts[i] != b->face_counts[i]) {
            fprintf(stderr, "face %lu has %u corners vs %u\n", (unsigned long)i, a->face_counts[i], b->face_counts[i]);
            return 0;
        }
    }
    for (i = 0; i < a->index_count; ++i) {
        if (a->face_indices[i] != b->face_indices[i]) {
            fprintf(stderr, "face index %lu: vertex %u vs %u\n", (unsigned long)i, a->face_indices[i], b->face_indices[i]);
            return 0;
        }
    }
    return 1;
}

static int same_positions(const sample_polygons *a, const sample_polygons *b, double tolerance) {
    size_t i;
    if (a->vertex_count != b->vertex_count) {
        fprintf(stderr, "%lu vertices vs %lu\n", (unsigned long)a->vertex_count, (unsigned long)b->vertex_count);
        return 0;
    }
    for (i = 0; i < 3 * a->vertex_count; ++i) {
        double x = a->positions[i], y = b->positions[i];
        if (!(fabs(x - y) <= tolerance * fmax(fabs(x), fabs(y)))) {
            fprintf(stderr, "vertex %lu coordinate %lu: %.17g vs %.17g\n", (unsigned long)(i / 3), (unsigned long)(i % 3), x, y);
            return 0;
        }
    }
    return 1;
}

int main(int argc, char **argv) {
    sample_polygons a, b;
    char error[512];
    double tolerance = argc > 3 ? strtod(argv[3], NULL) : 1e-15;
    int same;
    if (argc < 3 || argc > 4) {
        fprintf(stderr, "usage: %s A.obj B.obj [RELATIVE_TOLERANCE]\n", argv[0]);
        return 2;
    }
    if (sample_read_obj(argv[1], &a, error, sizeof error) != 0) {
        fprintf(stderr, "%s\n", error);
        return 2;
    }
    if (sample_read_obj(argv[2], &b, error, sizeof error) != 0) {
        fprintf(stderr, "%s\n", error);
        sample_polygons_free(&a);
        return 2;
    }
    same = a.face_count > 0 && same_faces(&a, &b) && same_positions(&a, &b, tolerance);
    if (same) {
        printf("%s and %s match: %lu vertices, %lu faces\n", argv[1], argv[2], (unsigned long)a.vertex_count,
               (unsigned long)a.face_count);
    }
    sample_polygons_free(&a);
    sample_polygons_free(&b);
    return same ? 0 : 1;
}
