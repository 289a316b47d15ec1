/* drcore's two C helpers: the batch row writer (splice) and the column reader (floats).
 *
 * splice: fill report templates with numbers that are already JSON text.
 *
 * drcore.report_json serializes a block of reports' numbers as one matrix (orjson, or the
 * standard library: "[[a,b,...],[c,d,...]]") and then writes each row as its template's literal
 * pieces with the row's numbers and tokens between them. In Python that means one bytes object
 * per number (bytes.split) and a %-format per row, most of a large batch's time. Here each row
 * is measured, allocated once and copied into: no object per number.
 *
 * splice(numbers, templates, choice, before, after, sep=None) -> list[bytes] | bytes
 *
 *   numbers    bytes: a JSON array of m arrays of k numbers (or of null), no whitespace, as
 *              a serializer wrote it: the structure is checked, the numbers are not parsed.
 *   templates  list of sequences of P bytes: a row's literal pieces, P = B + k + A + 1.
 *   choice     list of m ints: the template of each row.
 *   before     tuple (or list) of B lists of m bytes: tokens between the first B + 1 pieces.
 *   after      tuple (or list) of A lists of m bytes: tokens between the last A + 1 pieces.
 *   sep        None: a list of the m rows; bytes: the rows joined by sep, as one bytes.
 *
 * Row r is  p[0] before[0][r] p[1] ... p[B] x[r,0] p[B+1] ... x[r,k-1] p[B+k] after[0][r]
 * ... p[P-1],  the same bytes as the pure-Python path in report_json produces.
 *
 * The input is checked and every row measured first, with the GIL; the copying is then done
 * without it, so that the event loop can send the previous block meanwhile.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <stdint.h>
#include <string.h>
#if defined(__SSE2__) && defined(__GNUC__)
#include <emmintrin.h>
#define SPLICE_SSE2 1
#endif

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

typedef struct {
    Py_ssize_t start; /* the row's numbers begin at numbers[start] */
    Py_ssize_t size;  /* the row's text */
    Py_ssize_t tmpl;
} row_plan;

/* The offsets (from row) of the commas in row[0:len], at most cap of them stored; the count
 * of all of them returned. Sixteen bytes at a time where SSE2 is there: a report's row is some
 * 2.6 kB of numbers with a comma every 17 bytes or so. */
static Py_ssize_t
find_commas(const char *row, Py_ssize_t len, int32_t *offs, Py_ssize_t cap)
{
    Py_ssize_t count = 0, i = 0;
#ifdef SPLICE_SSE2
    const __m128i comma = _mm_set1_epi8(',');
    for (; i + 16 <= len; i += 16) {
        __m128i v = _mm_loadu_si128((const __m128i *)(row + i));
        unsigned mask = (unsigned)_mm_movemask_epi8(_mm_cmpeq_epi8(v, comma));
        while (mask) {
            if (count < cap) {
                offs[count] = (int32_t)(i + __builtin_ctz(mask));
            }
            count++;
            mask &= mask - 1;
        }
    }
#endif
    for (; i < len; i++) {
        if (row[i] == ',') {
            if (count < cap) {
                offs[count] = (int32_t)i;
            }
            count++;
        }
    }
    return count;
}

/* Copy n bytes. Where both sides have room to spare, a fixed 32-byte copy (two vector moves)
 * rather than a call: most pieces and all numbers are shorter. Pass 2 writes strictly forward
 * and fills its output to the last byte, so every overshoot is overwritten. Pass 2 runs
 * without the GIL: what it reads is held (the tokens by references taken in pass 1, the
 * pieces in an arena of ours, numbers and sep by the call's arguments) and what it writes is
 * new bytes that no other code can reach yet (no list holds them, not even for the
 * collector, until pass 2 is done). */
static inline char *
put(char *w, const char *wend, const char *src, const char *send, Py_ssize_t n)
{
    if (n <= 32 && wend - w >= 32 && send - src >= 32) {
        memcpy(w, src, 32);
    }
    else {
        memcpy(w, src, (size_t)n);
    }
    return w + n;
}

static PyObject *
splice(PyObject *module, PyObject *args)
{
    PyObject *numbers;
    PyObject *templates, *choice, *before, *after, *sep = Py_None;
    PyObject **bcols = NULL, **acols = NULL, **keep = NULL;
    Py_ssize_t B = 0, A = 0, P = -1, held = 0;
    span *pieces = NULL, *tokens = NULL;
    char *arena = NULL;
    PyObject **texts = NULL;
    Py_ssize_t made = 0; /* texts made, not yet in the result */
    Py_ssize_t *literal = NULL;
    int32_t *offs = NULL;
    row_plan *plan = NULL;
    PyObject *result = NULL;

    /* numbers must be bytes, immutable: pass 2 reads it without the GIL. */
    if (!PyArg_ParseTuple(args, "SO!O!OO|O:splice", &numbers, &PyList_Type, &templates,
                          &PyList_Type, &choice, &before, &after, &sep)) {
        return NULL;
    }
    const char *s = PyBytes_AS_STRING(numbers);
    const Py_ssize_t n = PyBytes_GET_SIZE(numbers);
    const Py_ssize_t m = PyList_GET_SIZE(choice);
    const Py_ssize_t T = PyList_GET_SIZE(templates);
    Py_ssize_t pos = 0, total = 0;
    if (sep != Py_None && !PyBytes_Check(sep)) {
        PyErr_SetString(PyExc_TypeError, "splice: sep must be bytes or None");
        goto done;
    }
    /* No Python code runs in pass 1 (no allocation of a container that could start a
     * collection, no finalizer), so the lists checked below stay as they were checked. */
    if (token_columns(before, m, &bcols, &B, "before") < 0 ||
        token_columns(after, m, &acols, &A, "after") < 0) {
        goto done;
    }
    if (T == 0) {
        PyErr_SetString(PyExc_ValueError, "splice: no templates");
        goto done;
    }

    /* The templates' pieces, copied into one arena with room for put()'s overshoot. */
    Py_ssize_t arena_size = 32;
    for (Py_ssize_t t = 0; t < T; t++) {
        PyObject *tmpl = PyList_GET_ITEM(templates, t);
        if (!PyTuple_Check(tmpl)) {
            PyErr_SetString(PyExc_TypeError, "splice: each template must be a tuple of bytes");
            goto done;
        }
        if (P < 0) {
            P = PyTuple_GET_SIZE(tmpl);
            if (P < B + A + 2) {
                PyErr_Format(PyExc_ValueError,
                             "splice: a template has %zd pieces; it needs at least %zd", P,
                             B + A + 2);
                goto done;
            }
            pieces = PyMem_Malloc(T * P * sizeof(span));
            literal = PyMem_Malloc(T * sizeof(Py_ssize_t));
            if (pieces == NULL || literal == NULL) {
                PyErr_NoMemory();
                goto done;
            }
        }
        else if (PyTuple_GET_SIZE(tmpl) != P) {
            PyErr_SetString(PyExc_ValueError, "splice: templates differ in length");
            goto done;
        }
        literal[t] = 0;
        for (Py_ssize_t i = 0; i < P; i++) {
            if (bytes_span(PyTuple_GET_ITEM(tmpl, i), &pieces[t * P + i], "a template piece") <
                0) {
                goto done;
            }
            literal[t] += pieces[t * P + i].len;
        }
        arena_size += literal[t];
    }
    arena = PyMem_Malloc(arena_size);
    if (arena == NULL) {
        PyErr_NoMemory();
        goto done;
    }
    char *a = arena;
    for (Py_ssize_t i = 0; i < T * P; i++) {
        memcpy(a, pieces[i].ptr, (size_t)pieces[i].len);
        pieces[i].ptr = a;
        a += pieces[i].len;
    }
    memset(a, 0, 32);
    const char *arena_end = arena + arena_size;

    const Py_ssize_t k = P - 1 - B - A;
    const Py_ssize_t BA = B + A;
    plan = PyMem_Malloc((m ? m : 1) * sizeof(row_plan));
    tokens = PyMem_Malloc((m * BA > 0 ? m * BA : 1) * sizeof(span));
    offs = PyMem_Malloc((m * k > 0 ? m * k : 1) * sizeof(int32_t));
    if (plan == NULL || tokens == NULL || offs == NULL) {
        PyErr_NoMemory();
        goto done;
    }

    /* Pass 1: check the structure, find the numbers and measure every row. */
    if (n < 2 || s[0] != '[') {
        goto malformed;
    }
    pos = 1;
    if (m == 0 && (n != 2 || s[1] != ']')) {
        goto malformed;
    }
    for (Py_ssize_t r = 0; r < m; r++) {
        PyObject *c = PyList_GET_ITEM(choice, r);
        if (!PyLong_CheckExact(c)) {
            PyErr_SetString(PyExc_TypeError, "splice: choice must be a list of int");
            goto done;
        }
        long t = PyLong_AsLong(c); /* an exact int: no Python code runs */
        if (t == -1 && PyErr_Occurred()) {
            goto done;
        }
        if (t < 0 || t >= T) {
            PyErr_Format(PyExc_ValueError, "splice: choice[%zd] is %ld; there are %zd templates",
                         r, t, T);
            goto done;
        }
        if (pos >= n || s[pos] != '[') {
            goto malformed;
        }
        const char *row = s + pos + 1;
        const char *end = memchr(row, ']', (size_t)(n - pos - 1));
        if (end == NULL) {
            goto malformed;
        }
        const Py_ssize_t len = end - row;
        if (len >= INT32_MAX) { /* offsets, and one past them, fit in int32 */
            PyErr_SetString(PyExc_ValueError, "splice: a row of numbers is too long");
            goto done;
        }
        /* A row's numbers hold no ',' or ']': k numbers are k - 1 commas, none of them
         * empty. offs[j] is where number j ends (the last ends at len). */
        int32_t *o = offs + r * k;
        Py_ssize_t commas = find_commas(row, len, o, k - 1);
        if (commas != k - 1) {
            PyErr_Format(PyExc_ValueError, "splice: row %zd has %zd numbers; expected %zd", r,
                         commas + 1, k);
            goto done;
        }
        o[k - 1] = (int32_t)len;
        for (Py_ssize_t j = 0, from = 0; j < k; from = o[j] + 1, j++) {
            if (o[j] == from) {
                pos = (row - s) + from;
                goto malformed;
            }
        }
        Py_ssize_t size = literal[t] + len - commas;
        span *tok = tokens + r * BA;
        for (Py_ssize_t i = 0; i < BA; i++) {
            PyObject *col = i < B ? bcols[i] : acols[i - B];
            if (bytes_span(PyList_GET_ITEM(col, r), &tok[i], "a token") < 0) {
                goto done;
            }
            size += tok[i].len;
        }
        plan[r] = (row_plan){row - s, size, t};
        total += size;
        pos = (end - s) + 1;
        if (pos >= n || s[pos] != (r + 1 < m ? ',' : ']')) {
            goto malformed;
        }
        pos++;
    }
    if (m > 0 && pos != n) {
        goto malformed;
    }

    /* References to the tokens, taken before anything below can run Python code (a list's
     * allocation can start a collection) and before the GIL is released: either could change
     * the callers' lists and drop the last reference to a token. */
    keep = PyMem_Malloc((m * BA > 0 ? m * BA : 1) * sizeof(PyObject *));
    texts = PyMem_Malloc((m ? m : 1) * sizeof(PyObject *));
    if (keep == NULL || texts == NULL) {
        PyErr_NoMemory();
        goto done;
    }
    for (Py_ssize_t r = 0; r < m; r++) {
        for (Py_ssize_t i = 0; i < BA; i++) {
            keep[held++] = Py_NewRef(PyList_GET_ITEM(i < B ? bcols[i] : acols[i - B], r));
        }
    }
    /* The outputs: the rows, each its own bytes, or the rows joined by sep in one bytes.
     * Bytes only until pass 2 is done: a list is tracked by the collector, and another thread
     * could reach it through the gc module and free its items while they are being written. */
    const Py_ssize_t seplen = sep == Py_None ? 0 : PyBytes_GET_SIZE(sep);
    PyObject *joined = NULL;
    if (sep == Py_None) {
        for (; made < m; made++) {
            texts[made] = PyBytes_FromStringAndSize(NULL, plan[made].size);
            if (texts[made] == NULL) {
                goto done;
            }
        }
    }
    else {
        joined = PyBytes_FromStringAndSize(NULL, total + (m ? (m - 1) * seplen : 0));
        if (joined == NULL) {
            goto done;
        }
    }

    /* Pass 2: copy (numbers and sep are held by the call's arguments). */
    const char *sepbuf = sep == Py_None ? NULL : PyBytes_AS_STRING(sep);
    char *w = joined == NULL ? NULL : PyBytes_AS_STRING(joined);
    const char *wend = joined == NULL ? NULL : w + PyBytes_GET_SIZE(joined);
    const char *send = s + n;
    Py_BEGIN_ALLOW_THREADS
    for (Py_ssize_t r = 0; r < m; r++) {
        const span *tok = tokens + r * BA;
        const span *p = pieces + plan[r].tmpl * P;
        const char *row = s + plan[r].start;
        const int32_t *o = offs + r * k;
        char *x = joined == NULL ? PyBytes_AS_STRING(texts[r]) : w;
        const char *xend = joined == NULL ? x + plan[r].size : wend;
        Py_ssize_t slot = 0;
        for (Py_ssize_t i = 0; i < B; i++, slot++) {
            x = put(x, xend, p[slot].ptr, arena_end, p[slot].len);
            x = put(x, xend, tok[i].ptr, tok[i].ptr + tok[i].len, tok[i].len);
        }
        for (Py_ssize_t j = 0, from = 0; j < k; from = o[j] + 1, j++, slot++) {
            x = put(x, xend, p[slot].ptr, arena_end, p[slot].len);
            x = put(x, xend, row + from, send, o[j] - from);
        }
        for (Py_ssize_t i = 0; i < A; i++, slot++) {
            x = put(x, xend, p[slot].ptr, arena_end, p[slot].len);
            x = put(x, xend, tok[B + i].ptr, tok[B + i].ptr + tok[B + i].len, tok[B + i].len);
        }
        x = put(x, xend, p[slot].ptr, arena_end, p[slot].len);
        if (joined != NULL) {
            if (r + 1 < m) {
                memcpy(x, sepbuf, (size_t)seplen);
                x += seplen;
            }
            w = x;
        }
    }
    Py_END_ALLOW_THREADS
    if (joined != NULL) {
        result = joined;
        goto done;
    }
    result = PyList_New(m);
    if (result != NULL) {
        for (Py_ssize_t r = 0; r < m; r++) {
            PyList_SET_ITEM(result, r, texts[r]); /* the list takes the reference */
        }
        made = 0;
    }
    goto done;

malformed:
    PyErr_Format(PyExc_ValueError,
                 "splice: numbers must be a JSON array of %zd arrays of numbers; the text "
                 "departs from that at byte %zd",
                 m, pos);
done:
    for (Py_ssize_t i = 0; i < made; i++) {
        Py_DECREF(texts[i]);
    }
    for (Py_ssize_t i = 0; i < held; i++) {
        Py_DECREF(keep[i]);
    }
    PyMem_Free(bcols);
    PyMem_Free(acols);
    PyMem_Free(keep);
    PyMem_Free(texts);
    PyMem_Free(pieces);
    PyMem_Free(arena);
    PyMem_Free(literal);
    PyMem_Free(offs);
    PyMem_Free(plan);
    PyMem_Free(tokens);
    return result;
}

/* floats(items, out) -> bool
 *
 * A parsed JSON column into doubles: when every item of the list is an exact float, or an exact
 * int within int64 (which NumPy would also hold as int64 before converting), write them to
 * ``out`` (a writable C-contiguous buffer of len(items) doubles) and return True. Anything else
 * (a bool, None, a string, a float subclass, a larger int) returns False, ``out`` partly
 * written: the caller's Python path then decides, with its messages. One pass, no object
 * made; NumPy's asarray after a type scan costs some 40 ns an item, this about 2.
 */
static int
native_double(const char *format)
{
    if (format == NULL) {
        return 0;
    }
    if (*format == '@' || *format == '=' || (PY_LITTLE_ENDIAN && *format == '<') ||
        (!PY_LITTLE_ENDIAN && *format == '>')) {
        format++;
    }
    return format[0] == 'd' && format[1] == '\0';
}

static PyObject *
floats(PyObject *module, PyObject *args)
{
    PyObject *items, *target;
    if (!PyArg_ParseTuple(args, "O!O:floats", &PyList_Type, &items, &target)) {
        return NULL;
    }
    Py_buffer view;
    if (PyObject_GetBuffer(target, &view, PyBUF_WRITABLE | PyBUF_FORMAT | PyBUF_C_CONTIGUOUS)) {
        return NULL;
    }
    PyObject *result = NULL;
    Py_ssize_t n = PyList_GET_SIZE(items);
    if (!native_double(view.format) || view.len != n * (Py_ssize_t)sizeof(double)) {
        PyErr_Format(PyExc_ValueError,
                     "floats: out must be a contiguous buffer of %zd doubles, got %zd bytes of "
                     "format '%.20s'",
                     n, view.len, view.format ? view.format : "B");
        goto done;
    }
    double *out = (double *)view.buf;
    int plain = 1;
    /* No Python code runs in this loop (exact types only), so the list cannot change under it. */
    for (Py_ssize_t i = 0; i < n; i++) {
        PyObject *x = PyList_GET_ITEM(items, i);
        if (PyFloat_CheckExact(x)) {
            out[i] = PyFloat_AS_DOUBLE(x);
        }
        else if (PyLong_CheckExact(x)) {
            int overflow = 0;
            long long v = PyLong_AsLongLongAndOverflow(x, &overflow);
            if (overflow) {
                plain = 0;
                break;
            }
            out[i] = (double)v;
        }
        else {
            plain = 0;
            break;
        }
    }
    result = PyBool_FromLong(plain);
done:
    PyBuffer_Release(&view);
    return result;
}

static PyMethodDef methods[] = {
    {"splice", splice, METH_VARARGS,
     "splice(numbers, templates, choice, before, after, sep=None) -> list[bytes] | bytes\n\n"
     "Each row's template pieces with its tokens and its numbers (JSON text) between them."},
    {"floats", floats, METH_VARARGS,
     "floats(items, out) -> bool\n\n"
     "A list of exact floats and int64-range ints written into out as doubles; False, and "
     "out partly written, if any item is anything else."},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {
    PyModuleDef_HEAD_INIT,
    .m_name = "drcore._splice",
    .m_doc = "Report templates filled with JSON numbers, and JSON columns read as doubles, "
              "without an object per number.",
    .m_size = -1,
    .m_methods = methods,
};

PyMODINIT_FUNC
PyInit__splice(void)
{
    return PyModule_Create(&module);
}
