/*
 * tri_file.h — the triangle text format of fixel-rast (docs/fixel-rast.md).
 *
 * One triangle a line: three vertices of `x y z w r g b a u v` (30 numbers). `#` starts a
 * comment to the end of the line; blank lines are skipped. Every value is range-checked
 * here so that a bad file gives one exact message, never undefined behaviour later.
 */
#ifndef FIXEL_SIM_TRI_FILE_H
#define FIXEL_SIM_TRI_FILE_H

#include <stddef.h>
#include <stdio.h>

#define TRI_FILE_MAX_COORD 8000000.0 /* |x|, |y| in pixels: stays inside int32 at 1/16 px */
#define TRI_FILE_MAX_W 32767.0       /* w and |u|, |v| must fit Q16.16 */
#define TRI_FILE_MIN_W (1.0 / 65536) /* the smallest positive Q16.16 value */

typedef struct tri_vertex {
    double x, y, z, w, r, g, b, a, u, v;
} tri_vertex;

typedef struct tri_list {
    tri_vertex (*tri)[3];
    size_t count, cap;
} tri_list;

/* Reads every triangle of f (named `name` in messages) into list. On a bad line returns
 * -1 and writes "NAME:LINE: what is wrong" (no newline) into err. */
int tri_file_read(FILE *f, const char *name, tri_list *list, char *err, size_t err_size);
void tri_list_free(tri_list *list);

#endif
