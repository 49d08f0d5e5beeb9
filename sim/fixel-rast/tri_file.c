/* tri_file.c — parser of the fixel-rast triangle format (see tri_file.h). */
#define _POSIX_C_SOURCE 200809L
#include "tri_file.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

static const char *const field_names[10] = {"x", "y", "z", "w", "r", "g", "b", "a", "u", "v"};

static void fail(char *err, size_t n, const char *name, long line, const char *fmt, ...) {
    int k = snprintf(err, n, "%s:%ld: ", name, line);
    va_list ap;
    va_start(ap, fmt);
    if (k >= 0 && (size_t)k < n) vsnprintf(err + k, n - (size_t)k, fmt, ap);
    va_end(ap);
}

/* Range of field f (0..9); returns a message when v is outside it, else NULL. */
static const char *check_range(int f, double v) {
    switch (f) {
    case 0: case 1: return fabs(v) <= TRI_FILE_MAX_COORD ? NULL : "must be within +-8000000 pixels";
    case 2: return v >= 0.0 && v <= 1.0 ? NULL : "must be in [0, 1]";
    case 3:
        if (!(v > 0.0)) return "must be > 0";
        if (v < TRI_FILE_MIN_W) return "is too small (the least w is 1/65536)";
        return v <= TRI_FILE_MAX_W ? NULL : "must be at most 32767";
    case 4: case 5: case 6: case 7: return v >= 0.0 && v <= 255.0 ? NULL : "must be in [0, 255]";
    default: return fabs(v) <= TRI_FILE_MAX_W ? NULL : "must be within +-32767";
    }
}

static int push(tri_list *list, tri_vertex t[3]) {
    if (list->count == list->cap) {
        size_t cap = list->cap ? list->cap * 2 : 64;
        void *p = realloc(list->tri, cap * sizeof *list->tri);
        if (!p) return -1;
        list->tri = p;
        list->cap = cap;
    }
    memcpy(list->tri[list->count++], t, sizeof(tri_vertex) * 3);
    return 0;
}

int tri_file_read(FILE *f, const char *name, tri_list *list, char *err, size_t err_size) {
    char *buf = NULL;
    size_t cap = 0;
    long line = 0;
    int rc = 0;
    for (;;) {
        errno = 0;
        ssize_t len = getline(&buf, &cap, f);
        if (len < 0) {
            if (errno && !feof(f)) {
                fail(err, err_size, name, line + 1, "read error: %s", strerror(errno));
                rc = -1;
            }
            break;
        }
        ++line;
        if (memchr(buf, '\0', (size_t)len)) {
            fail(err, err_size, name, line, "contains a NUL byte (not a text file?)");
            rc = -1;
            break;
        }
        char *hash = strchr(buf, '#');
        if (hash) *hash = '\0';
        double val[30];
        int n = 0;
        char *save = NULL;
        for (char *tok = strtok_r(buf, " \t\r\n\v\f", &save); tok; tok = strtok_r(NULL, " \t\r\n\v\f", &save)) {
            if (n == 30) { n++; break; }
            char *end = NULL;
            errno = 0;
            double v = strtod(tok, &end);
            if (end == tok || *end != '\0' || !isfinite(v)) {
                fail(err, err_size, name, line, "'%.40s' is not a number (vertex %d, field %s)", tok,
                     n / 10 + 1, field_names[n % 10]);
                rc = -1;
                goto done;
            }
            const char *why = check_range(n % 10, v);
            if (why) {
                fail(err, err_size, name, line, "vertex %d: %s = %.40s %s", n / 10 + 1, field_names[n % 10], tok, why);
                rc = -1;
                goto done;
            }
            val[n++] = v;
        }
        if (n == 0) continue; /* blank or comment */
        if (n != 30) {
            fail(err, err_size, name, line,
                 "expected 30 numbers (3 vertices of x y z w r g b a u v), got %s%d", n > 30 ? "more than " : "",
                 n > 30 ? 30 : n);
            rc = -1;
            break;
        }
        tri_vertex t[3];
        for (int k = 0; k < 3; ++k) {
            const double *p = val + 10 * k;
            t[k] = (tri_vertex){p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7], p[8], p[9]};
        }
        if (push(list, t)) {
            fail(err, err_size, name, line, "out of memory");
            rc = -1;
            break;
        }
    }
done:
    free(buf);
    return rc;
}

void tri_list_free(tri_list *list) {
    free(list->tri);
    list->tri = NULL;
    list->count = list->cap = 0;
}
