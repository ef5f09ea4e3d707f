/* sample_io: see sample_io.h. */
#include "sample_io.h"

#include <ctype.h>
#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void set_error(char *error, size_t error_size, const char *format, ...) {
    va_list args;
    if (error == NULL || error_size == 0) {
        return;
    }
    va_start(args, format);
    vsnprintf(error, error_size, format, args);
    va_end(args);
}

static char *copy_string(const char *text, size_t length) {
    char *copy = (char *)malloc(length + 1);
    if (copy != NULL) {
        memcpy(copy, text, length);
        copy[length] = '\0';
    }
    return copy;
}

/* Reads a whole file into a NUL-terminated buffer; NULL when it cannot be read. */
static char *read_text_file(const char *path, size_t *out_length) {
    FILE *file = fopen(path, "rb");
    char *text = NULL;
    size_t length = 0, capacity = 0, got;
    if (file == NULL) {
        return NULL;
    }
    do {
        if (capacity - length < 65536) {
            char *grown;
            capacity = capacity * 2 + 65536;
            grown = (char *)realloc(text, capacity + 1);
            if (grown == NULL) {
                free(text);
                fclose(file);
                return NULL;
            }
            text = grown;
        }
        got = fread(text + length, 1, capacity - length, file);
        length += got;
    } while (got > 0);
    if (ferror(file)) {
        free(text);
        fclose(file);
        return NULL;
    }
    fclose(file);
    text[length] = '\0';
    *out_length = length;
    return text;
}

/* A growable array of fixed-size elements. */
typedef struct growable {
    void *data;
    size_t count;
    size_t capacity;
    size_t element_size;
} growable;

static int grow_push(growable *array, const void *element) {
    if (array->count == array->capacity) {
        size_t capacity = array->capacity * 2 + 16;
        void *grown = realloc(array->data, capacity * array->element_size);
        if (grown == NULL) {
            return -1;
        }
        array->data = grown;
        array->capacity = capacity;
    }
    memcpy((char *)array->data + array->count * array->element_size, element, array->element_size);
    array->count += 1;
    return 0;
}

/* ---------------------------------------------------------------- OBJ */

typedef struct obj_state {
    growable positions, face_counts, face_indices, objects;
    const char *path;
    size_t line;
    char *error;
    size_t error_size;
} obj_state;

static const char *next_word(const char *cursor, const char *end, size_t *out_length) {
    const char *start;
    while (cursor < end && isspace((unsigned char)*cursor)) {
        ++cursor;
    }
    start = cursor;
    while (cursor < end && !isspace((unsigned char)*cursor)) {
        ++cursor;
    }
    *out_length = (size_t)(cursor - start);
    return start;
}

static int parse_vertex(obj_state *s, const char *cursor, const char *end) {
    int axis;
    for (axis = 0; axis < 3; ++axis) {
        size_t length;
        const char *word = next_word(cursor, end, &length);
        char buffer[128];
        char *parsed_end;
        double value;
        if (length == 0 || length >= sizeof buffer) {
            set_error(s->error, s->error_size, "%s:%lu: a vertex needs three coordinates", s->path, (unsigned long)s->line);
            return -1;
        }
        memcpy(buffer, word, length);
        buffer[length] = '\0';
        value = strtod(buffer, &parsed_end);
        if (*parsed_end != '\0') {
            set_error(s->error, s->error_size, "%s:%lu: '%s' is not a number", s->path, (unsigned long)s->line, buffer);
            return -1;
        }
        if (grow_push(&s->positions, &value) != 0) {
            return -1;
        }
        cursor = word + length;
    }
    return 0;
}

/* OBJ indices are 1-based; negative ones count back from the last vertex read so far. */
static int resolve_index(long index, size_t vertices_so_far, uint32_t *out) {
    long zero_based;
    if (index > 0) {
        zero_based = index - 1;
    } else if (index < 0) {
        zero_based = (long)vertices_so_far + index;
    } else {
        return -1;
    }
    if (zero_based < 0 || (unsigned long)zero_based >= vertices_so_far || (unsigned long)zero_based > 0xFFFFFFFFul) {
        return -1;
    }
    *out = (uint32_t)zero_based;
    return 0;
}

static int parse_face(obj_state *s, const char *cursor, const char *end) {
    uint32_t corners = 0;
    size_t vertices_so_far = s->positions.count / 3;
    for (;;) {
        size_t length;
        const char *word = next_word(cursor, end, &length);
        char buffer[64];
        char *parsed_end;
        long index;
        uint32_t resolved;
        if (length == 0) {
            break;
        }
        if (length >= sizeof buffer) {
            set_error(s->error, s->error_size, "%s:%lu: a face corner is too long", s->path, (unsigned long)s->line);
            return -1;
        }
        memcpy(buffer, word, length);
        buffer[length] = '\0';
        errno = 0;
        index = strtol(buffer, &parsed_end, 10);
        if (parsed_end == buffer || (*parsed_end != '\0' && *parsed_end != '/') || errno != 0) {
            set_error(s->error, s->error_size, "%s:%lu: '%s' is not a vertex index", s->path, (unsigned long)s->line, buffer);
            return -1;
        }
        if (resolve_index(index, vertices_so_far, &resolved) != 0) {
            set_error(s->error, s->error_size, "%s:%lu: vertex index %ld is out of range", s->path, (unsigned long)s->line, index);
            return -1;
        }
        if (grow_push(&s->face_indices, &resolved) != 0) {
            return -1;
        }
        corners += 1;
        cursor = word + length;
    }
    if (corners < 3) {
        set_error(s->error, s->error_size, "%s:%lu: a face needs at least 3 corners, this one has %u", s->path,
                  (unsigned long)s->line, (unsigned)corners);
        return -1;
    }
    return grow_push(&s->face_counts, &corners);
}

static void close_last_object(obj_state *s) {
    sample_object *objects = (sample_object *)s->objects.data;
    size_t faces = s->face_counts.count;
    if (s->objects.count == 0) {
        return;
    }
    objects[s->objects.count - 1].face_count = faces - objects[s->objects.count - 1].first_face;
    /* An object that received no faces (for example `g` before `o`) carries no geometry. */
    if (objects[s->objects.count - 1].face_count == 0 && faces > 0) {
        free(objects[s->objects.count - 1].name);
        s->objects.count -= 1;
    }
}

static int start_object(obj_state *s, const char *cursor, const char *end) {
    sample_object object;
    while (cursor < end && isspace((unsigned char)*cursor)) {
        ++cursor;
    }
    while (end > cursor && isspace((unsigned char)end[-1])) {
        --end;
    }
    close_last_object(s);
    object.name = copy_string(cursor, (size_t)(end - cursor));
    object.first_face = s->face_counts.count;
    object.face_count = 0;
    if (object.name == NULL || grow_push(&s->objects, &object) != 0) {
        free(object.name);
        return -1;
    }
    return 0;
}

static int parse_obj_line(obj_state *s, const char *line, const char *end) {
    const char *comment = (const char *)memchr(line, '#', (size_t)(end - line));
    size_t length;
    const char *keyword;
    if (comment != NULL) {
        end = comment;
    }
    keyword = next_word(line, end, &length);
    if (length == 1 && keyword[0] == 'v') {
        return parse_vertex(s, keyword + 1, end);
    }
    if (length == 1 && keyword[0] == 'f') {
        return parse_face(s, keyword + 1, end);
    }
    if (length == 1 && (keyword[0] == 'o' || keyword[0] == 'g')) {
        return start_object(s, keyword + 1, end);
    }
    return 0;
}

static void free_objects(sample_object *objects, size_t count) {
    size_t i;
    for (i = 0; i < count; ++i) {
        free(objects[i].name);
    }
    free(objects);
}

int sample_read_obj(const char *path, sample_polygons *out, char *error, size_t error_size) {
    obj_state s;
    size_t length;
    char *text = read_text_file(path, &length);
    const char *line, *end;
    int status = 0;
    if (text == NULL) {
        set_error(error, error_size, "%s: cannot read the file", path);
        return -1;
    }
    memset(&s, 0, sizeof s);
    s.positions.element_size = sizeof(double);
    s.face_counts.element_size = sizeof(uint32_t);
    s.face_indices.element_size = sizeof(uint32_t);
    s.objects.element_size = sizeof(sample_object);
    s.path = path;
    s.error = error;
    s.error_size = error_size;
    set_error(error, error_size, "%s: out of memory", path);
    for (line = text, end = text + length; line < end && status == 0;) {
        const char *newline = (const char *)memchr(line, '\n', (size_t)(end - line));
        const char *line_end = newline != NULL ? newline : end;
        s.line += 1;
        status = parse_obj_line(&s, line, line_end);
        line = line_end + 1;
    }
    free(text);
    if (status == 0) {
        close_last_object(&s);
        out->positions = (double *)s.positions.data;
        out->vertex_count = s.positions.count / 3;
        out->face_counts = (uint32_t *)s.face_counts.data;
        out->face_count = s.face_counts.count;
        out->face_indices = (uint32_t *)s.face_indices.data;
        out->index_count = s.face_indices.count;
        out->objects = (sample_object *)s.objects.data;
        out->object_count = s.objects.count;
        return 0;
    }
    free(s.positions.data);
    free(s.face_counts.data);
    free(s.face_indices.data);
    free_objects((sample_object *)s.objects.data, s.objects.count);
    return -1;
}

void sample_polygons_free(sample_polygons *polygons) {
    if (polygons == NULL) {
        return;
    }
    free(polygons->positions);
    free(polygons->face_counts);
    free(polygons->face_indices);
    free_objects(polygons->objects, polygons->object_count);
    memset(polygons, 0, sizeof *polygons);
}

int sample_write_triangles_obj(const char *path, const double *positions, size_t vertex_count,
                               const uint32_t *triangles, size_t triangle_count) {
    FILE *file = fopen(path, "w");
    size_t i;
    int failed;
    if (file == NULL) {
        return -1;
    }
    fprintf(file, "# cagecast cage\n");
    for (i = 0; i < vertex_count; ++i) {
        fprintf(file, "v %.17g %.17g %.17g\n", positions[3 * i], positions[3 * i + 1], positions[3 * i + 2]);
    }
    for (i = 0; i < triangle_count; ++i) {
        fprintf(file, "f %lu %lu %lu\n", (unsigned long)triangles[3 * i] + 1, (unsigned long)triangles[3 * i + 1] + 1,
                (unsigned long)triangles[3 * i + 2] + 1);
    }
    failed = ferror(file);
    return (fclose(file) != 0 || failed) ? -1 : 0;
}

static void write_faces(FILE *file, const sample_polygons *polygons, const size_t *offsets, size_t first, size_t count) {
    size_t face;
    uint32_t k;
    for (face = first; face < first + count; ++face) {
        fputc('f', file);
        for (k = 0; k < polygons->face_counts[face]; ++k) {
            fprintf(file, " %lu", (unsigned long)polygons->face_indices[offsets[face] + k] + 1);
        }
        fputc('\n', file);
    }
}

int sample_write_polygons_obj(const char *path, const sample_polygons *polygons, const double *positions) {
    FILE *file;
    size_t *offsets = (size_t *)malloc((polygons->face_count + 1) * sizeof(size_t));
    size_t i;
    int failed;
    if (offsets == NULL) {
        return -1;
    }
    offsets[0] = 0;
    for (i = 0; i < polygons->face_count; ++i) {
        offsets[i + 1] = offsets[i] + polygons->face_counts[i];
    }
    file = fopen(path, "w");
    if (file == NULL) {
        free(offsets);
        return -1;
    }
    for (i = 0; i < polygons->vertex_count; ++i) {
        fprintf(file, "v %.17g %.17g %.17g\n", positions[3 * i], positions[3 * i + 1], positions[3 * i + 2]);
    }
    if (polygons->object_count == 0) {
        write_faces(file, polygons, offsets, 0, polygons->face_count);
    }
    for (i = 0; i < polygons->object_count; ++i) {
        fprintf(file, "o %s\n", polygons->objects[i].name);
        write_faces(file, polygons, offsets, polygons->objects[i].first_face, polygons->objects[i].face_count);
    }
    free(offsets);
    failed = ferror(file);
    return (fclose(file) != 0 || failed) ? -1 : 0;
}

/* ---------------------------------------------------------------- skeleton JSON */

typedef struct json_reader {
    const char *text;
    const char *cursor;
    const char *path;
    char *error;
    size_t error_size;
} json_reader;

static unsigned long line_of(const json_reader *r) {
    unsigned long line = 1;
    const char *c;
    for (c = r->text; c < r->cursor; ++c) {
        line += (*c == '\n');
    }
    return line;
}

static int json_fail(json_reader *r, const char *what) {
    set_error(r->error, r->error_size, "%s:%lu: %s", r->path, line_of(r), what);
    return -1;
}

static void skip_space(json_reader *r) {
    while (*r->cursor != '\0' && isspace((unsigned char)*r->cursor)) {
        ++r->cursor;
    }
}

static int expect(json_reader *r, char c) {
    skip_space(r);
    if (*r->cursor != c) {
        char message[32];
        snprintf(message, sizeof message, "expected '%c'", c);
        return json_fail(r, message);
    }
    ++r->cursor;
    return 0;
}

/* Whether the next non-space character is `c`; consumes it if so. */
static int accept(json_reader *r, char c) {
    skip_space(r);
    if (*r->cursor == c) {
        ++r->cursor;
        return 1;
    }
    return 0;
}

/* A JSON string without \u escapes (the skeleton files use plain ASCII names). */
static int parse_string(json_reader *r, char **out) {
    growable chars;
    char nul = '\0';
    memset(&chars, 0, sizeof chars);
    chars.element_size = 1;
    if (expect(r, '"') != 0) {
        return -1;
    }
    while (*r->cursor != '"') {
        char c = *r->cursor;
        if (c == '\0') {
            free(chars.data);
            return json_fail(r, "unterminated string");
        }
        if (c == '\\') {
            ++r->cursor;
            c = *r->cursor;
            if (c == 'n') {
                c = '\n';
            } else if (c == 't') {
                c = '\t';
            } else if (c != '"' && c != '\\' && c != '/') {
                free(chars.data);
                return json_fail(r, "unsupported escape in string");
            }
        }
        if (grow_push(&chars, &c) != 0) {
            free(chars.data);
            return json_fail(r, "out of memory");
        }
        ++r->cursor;
    }
    ++r->cursor;
    if (grow_push(&chars, &nul) != 0) {
        free(chars.data);
        return json_fail(r, "out of memory");
    }
    *out = (char *)chars.data;
    return 0;
}

static int parse_number(json_reader *r, double *out) {
    char *end;
    skip_space(r);
    *out = strtod(r->cursor, &end);
    if (end == r->cursor) {
        return json_fail(r, "expected a number");
    }
    r->cursor = end;
    return 0;
}

/* Skips any JSON value. */
static int skip_value(json_reader *r) {
    skip_space(r);
    if (*r->cursor == '"') {
        char *ignored;
        if (parse_string(r, &ignored) != 0) {
            return -1;
        }
        free(ignored);
        return 0;
    }
    if (*r->cursor == '{' || *r->cursor == '[') {
        char close = *r->cursor == '{' ? '}' : ']';
        ++r->cursor;
        if (accept(r, close)) {
            return 0;
        }
        do {
            if (close == '}') {
                char *key;
                if (parse_string(r, &key) != 0) {
                    return -1;
                }
                free(key);
                if (expect(r, ':') != 0) {
                    return -1;
                }
            }
            if (skip_value(r) != 0) {
                return -1;
            }
        } while (accept(r, ','));
        return expect(r, close);
    }
    if (strncmp(r->cursor, "true", 4) == 0 || strncmp(r->cursor, "null", 4) == 0) {
        r->cursor += 4;
        return 0;
    }
    if (strncmp(r->cursor, "false", 5) == 0) {
        r->cursor += 5;
        return 0;
    }
    {
        double ignored;
        return parse_number(r, &ignored);
    }
}

typedef struct joint {
    char *name;
    double parent;
    double position[3];
} joint;

static int parse_position(json_reader *r, double position[3]) {
    int axis;
    if (expect(r, '[') != 0) {
        return -1;
    }
    for (axis = 0; axis < 3; ++axis) {
        if ((axis > 0 && expect(r, ',') != 0) || parse_number(r, &position[axis]) != 0) {
            return -1;
        }
    }
    return expect(r, ']');
}

/* Reads the value of the member `key` of an object; returns 0, or -1 after json_fail. */
typedef int (*member_reader)(json_reader *r, const char *key, void *context);

/* A JSON object, `{"key": value, ...}`: `read_member` reads each value, with `context`.
 * `{}` is accepted only when `allow_empty`. */
static int parse_object(json_reader *r, int allow_empty, member_reader read_member, void *context) {
    if (expect(r, '{') != 0) {
        return -1;
    }
    if (allow_empty && accept(r, '}')) {
        return 0;
    }
    do {
        char *key;
        int status;
        if (parse_string(r, &key) != 0) {
            return -1;
        }
        status = expect(r, ':') == 0 ? read_member(r, key, context) : -1;
        free(key);
        if (status != 0) {
            return -1;
        }
    } while (accept(r, ','));
    return expect(r, '}');
}

typedef struct joint_fields {
    joint *out;
    int has_parent;
    int has_position;
} joint_fields;

static int read_joint_member(json_reader *r, const char *key, void *context) {
    joint_fields *fields = (joint_fields *)context;
    if (strcmp(key, "name") == 0) {
        /* A repeated "name": the later one wins; the pointer must not dangle if it fails. */
        free(fields->out->name);
        fields->out->name = NULL;
        return parse_string(r, &fields->out->name);
    }
    if (strcmp(key, "parent") == 0) {
        fields->has_parent = 1;
        return parse_number(r, &fields->out->parent);
    }
    if (strcmp(key, "position") == 0) {
        fields->has_position = 1;
        return parse_position(r, fields->out->position);
    }
    return skip_value(r);
}

static int parse_joint(json_reader *r, joint *out) {
    joint_fields fields;
    out->name = NULL;
    fields.out = out;
    fields.has_parent = 0;
    fields.has_position = 0;
    if (parse_object(r, 1, read_joint_member, &fields) != 0) {
        return -1;
    }
    if (out->name == NULL || !fields.has_parent || !fields.has_position) {
        return json_fail(r, "a joint needs a name, a parent and a position");
    }
    if (out->parent != (double)(int32_t)out->parent) {
        return json_fail(r, "a joint's parent must be a whole number");
    }
    return 0;
}

static int parse_joints(json_reader *r, growable *joints) {
    if (expect(r, '[') != 0) {
        return -1;
    }
    if (accept(r, ']')) {
        return 0;
    }
    do {
        joint j;
        if (parse_joint(r, &j) != 0) {
            free(j.name);
            return -1;
        }
        if (grow_push(joints, &j) != 0) {
            free(j.name);
            return json_fail(r, "out of memory");
        }
    } while (accept(r, ','));
    return expect(r, ']');
}

typedef struct skeleton_fields {
    growable *joints;
    int has_joints;
} skeleton_fields;

static int read_skeleton_member(json_reader *r, const char *key, void *context) {
    skeleton_fields *fields = (skeleton_fields *)context;
    if (strcmp(key, "joints") == 0) {
        fields->has_joints = 1;
        return parse_joints(r, fields->joints);
    }
    return skip_value(r);
}

static int parse_skeleton_document(json_reader *r, growable *joints) {
    skeleton_fields fields;
    fields.joints = joints;
    fields.has_joints = 0;
    if (parse_object(r, 0, read_skeleton_member, &fields) != 0) {
        return -1;
    }
    return fields.has_joints ? 0 : json_fail(r, "no \"joints\" array");
}

static int fill_skeleton(const joint *joints, size_t count, sample_skeleton *out) {
    size_t i;
    out->positions = (double *)malloc(3 * count * sizeof(double) + 1);
    out->parents = (int32_t *)malloc(count * sizeof(int32_t) + 1);
    out->names = (char **)malloc(count * sizeof(char *) + 1);
    out->joint_count = count;
    if (out->positions == NULL || out->parents == NULL || out->names == NULL) {
        free(out->positions);
        free(out->parents);
        free(out->names);
        return -1;
    }
    for (i = 0; i < count; ++i) {
        memcpy(&out->positions[3 * i], joints[i].position, sizeof joints[i].position);
        out->parents[i] = (int32_t)joints[i].parent;
        out->names[i] = joints[i].name;
    }
    return 0;
}

int sample_read_skeleton(const char *path, sample_skeleton *out, char *error, size_t error_size) {
    size_t length, i;
    char *text = read_text_file(path, &length);
    json_reader reader;
    growable joints;
    int status;
    if (text == NULL) {
        set_error(error, error_size, "%s: cannot read the file", path);
        return -1;
    }
    memset(&joints, 0, sizeof joints);
    joints.element_size = sizeof(joint);
    reader.text = text;
    reader.cursor = text;
    reader.path = path;
    reader.error = error;
    reader.error_size = error_size;
    status = parse_skeleton_document(&reader, &joints);
    if (status == 0 && fill_skeleton((const joint *)joints.data, joints.count, out) != 0) {
        set_error(error, error_size, "%s: out of memory", path);
        status = -1;
    }
    if (status != 0) {
        for (i = 0; i < joints.count; ++i) {
            free(((joint *)joints.data)[i].name);
        }
    }
    free(joints.data);
    free(text);
    return status;
}

void sample_skeleton_free(sample_skeleton *skeleton) {
    size_t i;
    if (skeleton == NULL) {
        return;
    }
    for (i = 0; i < skeleton->joint_count; ++i) {
        free(skeleton->names[i]);
    }
    free(skeleton->names);
    free(skeleton->positions);
    free(skeleton->parents);
    memset(skeleton, 0, sizeof *skeleton);
}
