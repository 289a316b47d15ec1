/* Fill report templates with numbers that are already JSON text.
 *
 * drcore.report_json serializes a block of reports' numbers as one matrix (orjson, or the
 * standard library: "[[a,b,...],[c,d,...]]") and then writes each row as its template's literal
 * pieces with the row's numbers and tokens between them. In Python that means one bytes object
 * per number (bytes.split) and a %-format per row, most of a large batch's time. Here each row
 * is measured, allocated once and copied into: no object per number.
 *
 * splice(numbers, templates, choice, before, after) -> list[bytes]
 *
 *   numbers    bytes: a JSON array of m arrays of k numbers (or of null), no whitespace, as
 *              a serializer wrote it: the structure is checked, the numbers are not parsed.
 *   templates  list of sequences of P bytes: a row's literal pieces, P = B + k + A + 1.
 *   choice     list of m ints: the template of each row.
 *   before     tuple (or list) of B lists of m bytes: tokens between the first B + 1 pieces.
 *   after      tuple (or list) of A lists of m bytes: tokens between the last A + 1 pieces.
 *
 * Row r is  p[0] before[0][r] p[1] ... p[B] x[r,0] p[B+1] ... x[r,k-1] p[B+k] after[0][r]
 * ... p[P-1],  the same bytes as the pure-Python path in report_json produces.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <string.h>

typedef struct {
    const char *ptr;
    Py_ssize_t len;
} span;

static int
bytes_span(PyObject *obj, span *out, const char *what)
{
    if (!PyBytes_Check(obj)) {
        PyErr_Format(PyExc_TypeError, "splice: %s must be bytes, got %.100s", what,
                     Py_TYPE(obj)->tp_name);
        return -1;
    }
    out->ptr = PyBytes_AS_STRING(obj);
    out->len = PyBytes_GET_SIZE(obj);
    return 0;
}

/* Token columns: a sequence of lists, each of m bytes. Fills cols[i] with the list objects. */
static int
token_columns(PyObject *seq, Py_ssize_t m, PyObject ***cols, Py_ssize_t *count, const char *what)
{
    /* A list or tuple only: for them PySequence_Fast runs no Python code. */
    if (!PyList_Check(seq) && !PyTuple_Check(seq)) {
        PyErr_Format(PyExc_TypeError, "splice: %s must be a tuple or list of lists", what);
        return -1;
    }
    PyObject *fast = PySequence_Fast(seq, "splice: token columns must be a sequence");
    if (fast == NULL) {
        return -1;
    }
    Py_ssize_t n = PySequence_Fast_GET_SIZE(fast);
    PyObject **items = PySequence_Fast_ITEMS(fast);
    *cols = PyMem_Malloc((n ? n : 1) * sizeof(PyObject *));
    if (*cols == NULL) {
        Py_DECREF(fast);
        PyErr_NoMemory();
        return -1;
    }
    for (Py_ssize_t i = 0; i < n; i++) {
        if (!PyList_Check(items[i]) || PyList_GET_SIZE(items[i]) != m) {
            PyErr_Format(PyExc_ValueError, "splice: %s[%zd] must be a list of %zd bytes", what,
                         i, m);
            PyMem_Free(*cols);
            *cols = NULL;
            Py_DECREF(fast);
            return -1;
        }
        (*cols)[i] = items[i];
    }
    *count = n;
    /* The lists stay alive through the caller's reference to seq. */
    Py_DECREF(fast);
    return 0;
}

static PyObject *
splice(PyObject *module, PyObject *args)
{
    Py_buffer numbers;
    PyObject *templates, *choice, *before, *after;
    PyObject **bcols = NULL, **acols = NULL;
    Py_ssize_t B = 0, A = 0;
    span *pieces = NULL;
    Py_ssize_t *literal = NULL;
    PyObject *result = NULL;

    if (!PyArg_ParseTuple(args, "y*O!O!OO:splice", &numbers, &PyList_Type, &templates,
                          &PyList_Type, &choice, &before, &after)) {
        return NULL;
    }
    const char *s = numbers.buf;
    const Py_ssize_t n = numbers.len;
    const Py_ssize_t m = PyList_GET_SIZE(choice);
    const Py_ssize_t T = PyList_GET_SIZE(templates);

    /* Allocated first: after the checks below no Python code runs (no collection, no
     * finalizer) that could change the lists they looked at. */
    result = PyList_New(m);
    if (result == NULL) {
        goto done;
    }
    if (token_columns(before, m, &bcols, &B, "before") < 0 ||
        token_columns(after, m, &acols, &A, "after") < 0) {
        goto fail;
    }
    if (T == 0) {
        PyErr_SetString(PyExc_ValueError, "splice: no templates");
        goto fail;
    }
    Py_ssize_t P = -1;
    for (Py_ssize_t t = 0; t < T; t++) {
        PyObject *tmpl = PyList_GET_ITEM(templates, t);
        if (!PyTuple_Check(tmpl)) {
            PyErr_SetString(PyExc_TypeError, "splice: each template must be a tuple of bytes");
            goto fail;
        }
        if (P < 0) {
            P = PyTuple_GET_SIZE(tmpl);
            if (P < B + A + 2) {
                PyErr_Format(PyExc_ValueError,
                             "splice: a template has %zd pieces; it needs at least %zd", P,
                             B + A + 2);
                goto fail;
            }
            pieces = PyMem_Malloc(T * P * sizeof(span));
            literal = PyMem_Malloc(T * sizeof(Py_ssize_t));
            if (pieces == NULL || literal == NULL) {
                PyErr_NoMemory();
                goto fail;
            }
        }
        else if (PyTuple_GET_SIZE(tmpl) != P) {
            PyErr_SetString(PyExc_ValueError, "splice: templates differ in length");
            goto fail;
        }
        literal[t] = 0;
        for (Py_ssize_t i = 0; i < P; i++) {
            if (bytes_span(PyTuple_GET_ITEM(tmpl, i), &pieces[t * P + i], "a template piece") <
                0) {
                goto fail;
            }
            literal[t] += pieces[t * P + i].len;
        }
    }
    const Py_ssize_t k = P - 1 - B - A;
    Py_ssize_t pos = 0;
    if (n < 2 || s[0] != '[') {
        goto malformed;
    }
    pos = 1;
    if (m == 0) {
        if (n != 2 || s[1] != ']') {
            goto malformed;
        }
        goto done;
    }
    for (Py_ssize_t r = 0; r < m; r++) {
        PyObject *c = PyList_GET_ITEM(choice, r);
        if (!PyLong_CheckExact(c)) {
            PyErr_SetString(PyExc_TypeError, "splice: choice must be a list of int");
            goto fail;
        }
        long t = PyLong_AsLong(c); /* an exact int: no Python code runs */
        if (t == -1 && PyErr_Occurred()) {
            goto fail;
        }
        if (t < 0 || t >= T) {
            PyErr_Format(PyExc_ValueError, "splice: choice[%zd] is %ld; there are %zd templates",
                         r, t, T);
            goto fail;
        }
        if (pos >= n || s[pos] != '[') {
            goto malformed;
        }
        const char *row = s + pos + 1;
        const char *end = memchr(row, ']', n - pos - 1);
        if (end == NULL) {
            goto malformed;
        }
        /* A row's numbers hold no ',' or ']': k numbers are k - 1 commas. */
        Py_ssize_t commas = 0;
        for (const char *c = row; (c = memchr(c, ',', end - c)) != NULL; c++) {
            commas++;
        }
        if (commas != k - 1) {
            PyErr_Format(PyExc_ValueError, "splice: row %zd has %zd numbers; expected %zd", r,
                         commas + 1, k);
            goto fail;
        }
        Py_ssize_t size = literal[t] + (end - row) - commas;
        span tok;
        for (Py_ssize_t i = 0; i < B; i++) {
            if (bytes_span(PyList_GET_ITEM(bcols[i], r), &tok, "a token") < 0) {
                goto fail;
            }
            size += tok.len;
        }
        for (Py_ssize_t i = 0; i < A; i++) {
            if (bytes_span(PyList_GET_ITEM(acols[i], r), &tok, "a token") < 0) {
                goto fail;
            }
            size += tok.len;
        }
        PyObject *text = PyBytes_FromStringAndSize(NULL, size);
        if (text == NULL) {
            goto fail;
        }
        PyList_SET_ITEM(result, r, text);
        char *w = PyBytes_AS_STRING(text);
        const span *p = pieces + t * P;
        Py_ssize_t slot = 0;
#define PUT(ptr, len)            \
    do {                         \
        memcpy(w, (ptr), (len)); \
        w += (len);              \
    } while (0)
        for (Py_ssize_t i = 0; i < B; i++, slot++) {
            PUT(p[slot].ptr, p[slot].len);
            PUT(PyBytes_AS_STRING(PyList_GET_ITEM(bcols[i], r)),
                PyBytes_GET_SIZE(PyList_GET_ITEM(bcols[i], r)));
        }
        const char *x = row;
        for (Py_ssize_t j = 0; j < k; j++, slot++) {
            PUT(p[slot].ptr, p[slot].len);
            const char *stop = j + 1 < k ? memchr(x, ',', end - x) : end;
            if (stop == x) {
                pos = x - s;
                goto malformed; /* an empty number */
            }
            PUT(x, stop - x);
            x = stop + 1;
        }
        for (Py_ssize_t i = 0; i < A; i++, slot++) {
            PUT(p[slot].ptr, p[slot].len);
            PUT(PyBytes_AS_STRING(PyList_GET_ITEM(acols[i], r)),
                PyBytes_GET_SIZE(PyList_GET_ITEM(acols[i], r)));
        }
        PUT(p[slot].ptr, p[slot].len);
#undef PUT
        pos = (end - s) + 1;
        if (pos >= n || s[pos] != (r + 1 < m ? ',' : ']')) {
            goto malformed;
        }
        pos++;
    }
    if (pos != n) {
        goto malformed;
    }
    goto done;

malformed:
    PyErr_Format(PyExc_ValueError,
                 "splice: numbers must be a JSON array of %zd arrays of numbers; the text "
                 "departs from that at byte %zd",
                 m, pos);
fail:
    Py_CLEAR(result);
done:
    PyBuffer_Release(&numbers);
    PyMem_Free(bcols);
    PyMem_Free(acols);
    PyMem_Free(pieces);
    PyMem_Free(literal);
    return result;
}

static PyMethodDef methods[] = {
    {"splice", splice, METH_VARARGS,
     "splice(numbers, templates, choice, before, after) -> list[bytes]\n\n"
     "Each row's template pieces with its tokens and its numbers (JSON text) between them."},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {
    PyModuleDef_HEAD_INIT,
    .m_name = "drcore._splice",
    .m_doc = "Report templates filled with JSON numbers, without an object per number.",
    .m_size = -1,
    .m_methods = methods,
};

PyMODINIT_FUNC
PyInit__splice(void)
{
    return PyModule_Create(&module);
}
