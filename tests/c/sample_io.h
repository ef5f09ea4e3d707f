/*
 * sample_io: the small readers and writers the C and C++ test programs share.
 *
 * - OBJ: `v x y z` and `f i j k ...` lines (the `i/t/n` forms and negative, relative indices),
 *   `o`/`g` names kept as face ranges. Everything else is ignored, like cagecast's own reader.
 * - Skeleton JSON ("skeleton/v1"): a `joints` array of objects with `name`, `parent` and
 *   `position`; other keys are skipped. Enough JSON for that shape, not a general parser.
 * - OBJ writing of triangle meshes with "%.17g" coordinates (exact round trip of doubles).
 *
 * Every reader returns 0 on success, or -1 with a message naming the file and line in `error`.
 * C99; usable from C++.
 */
#ifndef CAGECAST_SAMPLE_IO_H
#define CAGECAST_SAMPLE_IO_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* A named, contiguous range of faces (an OBJ `o` or `g`). */
typedef struct sample_object {
    char *name;
    size_t first_face;
    size_t face_count;
} sample_object;

/* Polygons as DCCs hand them over: xyz positions, corner counts, flat zero-based indices. */
typedef struct sample_polygons {
    double *positions; /* 3 * vertex_count */
    size_t vertex_count;
    uint32_t *face_counts; /* face_count */
    size_t face_count;
    uint32_t *face_indices; /* index_count, the sum of face_counts */
    size_t index_count;
    sample_object *objects; /* object_count, in file order */
    size_t object_count;
} sample_polygons;

/* A rest skeleton: xyz joint positions, parent indices (-1 for the root) and names. */
typedef struct sample_skeleton {
    double *positions; /* 3 * joint_count */
    int32_t *parents;  /* joint_count */
    char **names;      /* joint_count NUL-terminated names */
    size_t joint_count;
} sample_skeleton;

int sample_read_obj(const char *path, sample_polygons *out, char *error, size_t error_size);
void sample_polygons_free(sample_polygons *polygons);

int sample_read_skeleton(const char *path, sample_skeleton *out, char *error, size_t error_size);
void sample_skeleton_free(sample_skeleton *skeleton);

/* Writes `triangle_count` triangles (zero-based indices) over `vertex_count` positions as OBJ,
 * coordinates printed with "%.17g". Returns 0, or -1 when the file cannot be written. */
int sample_write_triangles_obj(const char *path, const double *positions, size_t vertex_count,
                               const uint32_t *triangles, size_t triangle_count);

/* Writes `polygons`' faces and objects with `positions` (3 * polygons->vertex_count doubles, e.g.
 * the polygons' own or deformed ones) as OBJ, coordinates printed with "%.17g". Returns 0, or -1
 * when the file cannot be written. */
int sample_write_polygons_obj(const char *path, const sample_polygons *polygons, const double *positions);

#ifdef __cplusplus
}
#endif

#endif
