/*
 * fx_board_py.c — fixel._board: the board's own .fxa loader for the host tools (the .c
 * files of firmware/core/src/asset/, compiled unchanged into this extension by
 * host_tools/setup.py), so that `fixel inspect` accepts and refuses exactly what
 * fx_asset_open does on the board.
 *
 *   open(data, size=None, skip_crc=False) -> int   fx_asset_open_flags' status (0 = valid)
 *       data: any bytes-like object; size: how many of its bytes the loader is given
 *       (a prefix, without copying: what a truncated file looks like), default all.
 *   strerror(status) -> str                        fx_asset_strerror's text
 *
 * The loader needs a 4-byte aligned buffer; a file has no alignment, so a misaligned
 * buffer is copied to an aligned one first (Python's buffers normally are aligned).
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>

#include <stdint.h>
#include <string.h>

#include "fixel/fx_asset.h"

static PyObject *board_open(PyObject *self, PyObject *args, PyObject *kw)
{
    static char *names[] = {"data", "size", "skip_crc", NULL};
    Py_buffer buf;
    PyObject *size_arg = Py_None;
    Py_ssize_t size;
    int skip_crc = 0;
    const void *bytes;
    void *copy = NULL;
    fx_asset asset;
    fx_asset_status st;
    (void)self;

    if (!PyArg_ParseTupleAndKeywords(args, kw, "y*|Op", names, &buf, &size_arg, &skip_crc))
        return NULL;
    size = size_arg == Py_None ? buf.len : PyNumber_AsSsize_t(size_arg, PyExc_OverflowError);
    if (size == -1 && PyErr_Occurred()) {
        PyBuffer_Release(&buf);
        return NULL;
    }
    if (size < 0 || size > buf.len) {
        PyBuffer_Release(&buf);
        return PyErr_Format(PyExc_ValueError, "size %zd is outside 0..%zd", size, buf.len);
    }
    bytes = buf.buf;
    if (((uintptr_t)bytes & 3u) != 0) {
        copy = PyMem_Malloc(size > 0 ? (size_t)size : 1u); /* malloc: aligned for any type */
        if (copy == NULL) {
            PyBuffer_Release(&buf);
            return PyErr_NoMemory();
        }
        memcpy(copy, bytes, (size_t)size);
        bytes = copy;
    }
    st = fx_asset_open_flags(bytes, (size_t)size, skip_crc ? FX_ASSET_OPEN_SKIP_CRC : 0u, &asset);
    PyMem_Free(copy);
    PyBuffer_Release(&buf);
    return PyLong_FromLong((long)st);
}

static PyObject *board_strerror(PyObject *self, PyObject *arg)
{
    long code = PyLong_AsLong(arg);
    (void)self;
    if (code == -1 && PyErr_Occurred())
        return NULL;
    return PyUnicode_FromString(fx_asset_strerror((fx_asset_status)code));
}

static PyMethodDef board_methods[] = {
    {"open", (PyCFunction)(void (*)(void))board_open, METH_VARARGS | METH_KEYWORDS,
     "open(data, size=None, skip_crc=False) -> the status of fx_asset_open_flags (0: valid)"},
    {"strerror", board_strerror, METH_O, "strerror(status) -> fx_asset_strerror(status)"},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef board_module = {
    PyModuleDef_HEAD_INIT, "fixel._board",
    "The board's .fxa loader (fx_asset_open) for the host tools.", -1, board_methods,
    NULL, NULL, NULL, NULL,
};

PyMODINIT_FUNC PyInit__board(void) { return PyModule_Create(&board_module); }
