/* _msd.c - the CPython extension of the msd Python package (python/msd/__init__.py wraps it).
 *
 * Two types: Model (an msd_model, built from NumPy arrays or loaded from URDF) and Sim (one
 * state of a model with its constant loads, joint controller, gravity, integrator options and
 * workspace). Every array argument is converted with NumPy's safe casting to a C-contiguous
 * float64 (or integer) copy and its shape checked exactly before the library sees it; every
 * msd_status other than MSD_OK becomes msd.Error. Frames and units are msd.h's; the docstrings
 * repeat them. This file is not part of the library (src/): it uses the heap and Python. */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#define NPY_NO_DEPRECATED_API NPY_1_7_API_VERSION
#include <numpy/arrayobject.h>

#include "msd.h"
#include "msd_control.h"
#include "msd_gravity.h"
#include "msd_robotics.h"
#include "msd_urdf.h"

#include <limits.h>
#include <math.h>
#include <string.h>

static PyObject *MsdError; /* msd.Error */

/* ---- errors ---- */

/* Raise msd.Error(message) with .status (the enum name), .code (int), .line (URDF line or
 * None), .function and .body (the body a model build failed on, or None). */
static PyObject *raise_msd(msd_status st, const char *function, const char *message, int line,
                           int body)
{
    PyObject *msg;
    if (message != NULL && message[0] != '\0') {
        msg = PyUnicode_FromString(message);
    } else if (body >= 0) {
        msg = PyUnicode_FromFormat("%s: %s (body %d)", function, msd_status_str(st), body);
    } else {
        msg = PyUnicode_FromFormat("%s: %s", function, msd_status_str(st));
    }
    if (msg == NULL) {
        return NULL;
    }
    PyObject *exc = PyObject_CallOneArg(MsdError, msg);
    Py_DECREF(msg);
    if (exc == NULL) {
        return NULL;
    }
    PyObject *name = PyUnicode_FromString(msd_status_name(st));
    PyObject *code = PyLong_FromLong((long)st);
    PyObject *fn = PyUnicode_FromString(function);
    PyObject *ln = line > 0 ? PyLong_FromLong(line) : Py_NewRef(Py_None);
    PyObject *bd = body >= 0 ? PyLong_FromLong(body) : Py_NewRef(Py_None);
    if (name && code && fn && ln && bd) {
        PyObject_SetAttrString(exc, "status", name);
        PyObject_SetAttrString(exc, "code", code);
        PyObject_SetAttrString(exc, "function", fn);
        PyObject_SetAttrString(exc, "line", ln);
        PyObject_SetAttrString(exc, "body", bd);
        PyErr_SetObject(MsdError, exc);
    }
    Py_XDECREF(name);
    Py_XDECREF(code);
    Py_XDECREF(fn);
    Py_XDECREF(ln);
    Py_XDECREF(bd);
    Py_DECREF(exc);
    return NULL;
}

static PyObject *raise_st(msd_status st, const char *function)
{
    return raise_msd(st, function, NULL, 0, -1);
}

#define CHECK(call, name)                                                                          \
    do {                                                                                           \
        msd_status st_ = (call);                                                                   \
        if (st_ != MSD_OK) {                                                                       \
            return raise_st(st_, name);                                                            \
        }                                                                                          \
    } while (0)

/* ---- argument conversion ---- */

static void shape_str(char *buf, size_t size, int nd, const npy_intp *d)
{
    size_t used = 0;
    buf[0] = '\0';
    used += (size_t)snprintf(buf, size, "(");
    for (int i = 0; i < nd && used < size; ++i) {
        used += (size_t)snprintf(buf + used, size - used, i + 1 < nd || nd > 1 ? "%ld, " : "%ld,",
                                 (long)d[i]);
    }
    if (nd > 1 && used >= 2 && used < size) {
        used -= 2;
        buf[used] = '\0';
    }
    if (used < size) {
        snprintf(buf + used, size - used, ")");
    }
}

/* obj as a new C-contiguous array of type `type` (safe casting) with exactly the shape dims
 * (nd entries; -1: any extent), or NULL with TypeError / ValueError set. */
static PyArrayObject *as_array(PyObject *obj, const char *name, int type, int nd,
                               const npy_intp *dims)
{
    if (obj == NULL || obj == Py_None) {
        PyErr_Format(PyExc_TypeError, "%s: an array is required, not None", name);
        return NULL;
    }
    PyArray_Descr *descr = PyArray_DescrFromType(type);
    if (descr == NULL) {
        return NULL;
    }
    PyArrayObject *a = (PyArrayObject *)PyArray_FromAny(
        obj, descr, 0, 0, NPY_ARRAY_C_CONTIGUOUS | NPY_ARRAY_ALIGNED, NULL);
    if (a == NULL) {
        if (PyErr_ExceptionMatches(PyExc_TypeError) || PyErr_ExceptionMatches(PyExc_ValueError) ||
            PyErr_ExceptionMatches(PyExc_OverflowError)) {
            PyObject *t, *v, *tb;
            PyErr_Fetch(&t, &v, &tb);
            PyErr_NormalizeException(&t, &v, &tb);
            PyErr_Format(PyExc_TypeError, "%s: cannot be read as an array of %s: %S", name,
                         type == NPY_DOUBLE ? "float64" : "integers", v ? v : Py_None);
            Py_XDECREF(t);
            Py_XDECREF(v);
            Py_XDECREF(tb);
        }
        return NULL;
    }
    int ok = PyArray_NDIM(a) == nd;
    for (int i = 0; ok && i < nd; ++i) {
        ok = dims[i] < 0 || PyArray_DIMS(a)[i] == dims[i];
    }
    if (!ok) {
        char want[96], got[96];
        shape_str(want, sizeof(want), nd, dims);
        shape_str(got, sizeof(got), PyArray_NDIM(a), PyArray_DIMS(a));
        PyErr_Format(PyExc_ValueError, "%s: expected shape %s, got %s", name, want, got);
        Py_DECREF(a);
        return NULL;
    }
    return a;
}

/* Read exactly rows x cols doubles (cols < 0: a vector of rows entries) into out with row
 * stride ld. None: leave out as it is when optional, else TypeError. */
static int get_doubles(PyObject *obj, const char *name, npy_intp rows, npy_intp cols, double *out,
                       npy_intp ld, int optional)
{
    if ((obj == NULL || obj == Py_None) && optional) {
        return 0;
    }
    npy_intp dims[2] = {rows, cols};
    PyArrayObject *a = as_array(obj, name, NPY_DOUBLE, cols < 0 ? 1 : 2, dims);
    if (a == NULL) {
        return -1;
    }
    const double *src = (const double *)PyArray_DATA(a);
    if (cols < 0) {
        if (rows > 0) {
            memcpy(out, src, (size_t)rows * sizeof(double));
        }
    } else {
        for (npy_intp i = 0; i < rows; ++i) {
            for (npy_intp j = 0; j < cols; ++j) {
                out[i * ld + j] = src[i * cols + j];
            }
        }
    }
    Py_DECREF(a);
    return 0;
}

static int get_vec(PyObject *obj, const char *name, npy_intp n, double *out, int optional)
{
    return get_doubles(obj, name, n, -1, out, 0, optional);
}

/* n integers (each within int) into out. */
static int get_ints(PyObject *obj, const char *name, npy_intp n, int *out)
{
    npy_intp dims[1] = {n};
    PyArrayObject *a = as_array(obj, name, NPY_LONGLONG, 1, dims);
    if (a == NULL) {
        return -1;
    }
    const long long *src = (const long long *)PyArray_DATA(a);
    for (npy_intp i = 0; i < n; ++i) {
        if (src[i] < INT_MIN || src[i] > INT_MAX) {
            Py_DECREF(a);
            PyErr_Format(PyExc_ValueError, "%s: entry %zd out of range", name, (Py_ssize_t)i);
            return -1;
        }
        out[i] = (int)src[i];
    }
    Py_DECREF(a);
    return 0;
}

/* ---- output arrays ---- */

static PyObject *arr1(npy_intp n, const double *src)
{
    npy_intp d[1] = {n};
    PyObject *a = PyArray_SimpleNew(1, d, NPY_DOUBLE);
    if (a != NULL && n > 0) {
        memcpy(PyArray_DATA((PyArrayObject *)a), src, (size_t)n * sizeof(double));
    }
    return a;
}

/* rows x cols from src with row stride ld */
static PyObject *arr2(npy_intp rows, npy_intp cols, const double *src, npy_intp ld)
{
    npy_intp d[2] = {rows, cols};
    PyObject *a = PyArray_SimpleNew(2, d, NPY_DOUBLE);
    if (a != NULL) {
        double *dst = (double *)PyArray_DATA((PyArrayObject *)a);
        for (npy_intp i = 0; i < rows; ++i) {
            for (npy_intp j = 0; j < cols; ++j) {
                dst[i * cols + j] = src[i * ld + j];
            }
        }
    }
    return a;
}

static PyObject *arr3(npy_intp a0, npy_intp a1, npy_intp a2, const double *src)
{
    npy_intp d[3] = {a0, a1, a2};
    PyObject *a = PyArray_SimpleNew(3, d, NPY_DOUBLE);
    if (a != NULL && a0 * a1 * a2 > 0) {
        memcpy(PyArray_DATA((PyArrayObject *)a), src, (size_t)(a0 * a1 * a2) * sizeof(double));
    }
    return a;
}

static PyObject *empty2(npy_intp rows, npy_intp cols)
{
    npy_intp d[2] = {rows, cols};
    return PyArray_ZEROS(2, d, NPY_DOUBLE, 0);
}

/* dict from alternating (const char *key, PyObject *value stolen) pairs ended by NULL; NULL if
 * any value is NULL (all are released). */
static PyObject *make_dict(const char *key, ...)
{
    va_list ap;
    va_start(ap, key);
    PyObject *d = PyDict_New();
    int fail = d == NULL;
    while (key != NULL) {
        PyObject *v = va_arg(ap, PyObject *);
        if (v == NULL) {
            fail = 1;
        } else {
            if (!fail && PyDict_SetItemString(d, key, v) < 0) {
                fail = 1;
            }
            Py_DECREF(v);
        }
        key = va_arg(ap, const char *);
    }
    va_end(ap);
    if (fail) {
        Py_XDECREF(d);
        if (!PyErr_Occurred()) {
            PyErr_NoMemory();
        }
        return NULL;
    }
    return d;
}

static int parse_form(PyObject *obj, msd_form *form)
{
    if (PyUnicode_Check(obj)) {
        if (PyUnicode_CompareWithASCIIString(obj, "paper") == 0) {
            *form = MSD_FORM_PAPER;
            return 0;
        }
        if (PyUnicode_CompareWithASCIIString(obj, "orbit") == 0) {
            *form = MSD_FORM_ORBIT;
            return 0;
        }
    }
    PyErr_SetString(PyExc_ValueError, "form: 'paper' or 'orbit'");
    return -1;
}

static const char *form_name(msd_form f)
{
    return f == MSD_FORM_ORBIT ? "orbit" : f == MSD_FORM_PAPER ? "paper" : "unknown";
}

/* ---- Model ---- */

typedef struct {
    PyObject_HEAD msd_model m;
    PyObject *warnings; /* tuple of str (URDF load warnings) */
} ModelObject;

static PyTypeObject ModelType;

static void Model_dealloc(ModelObject *self)
{
    Py_XDECREF(self->warnings);
    Py_TYPE(self)->tp_free((PyObject *)self);
}

static int copy_name(PyObject *seq, Py_ssize_t i, const char *what, char *dst)
{
    PyObject *item = PySequence_GetItem(seq, i);
    if (item == NULL) {
        return -1;
    }
    if (!PyUnicode_Check(item)) {
        Py_DECREF(item);
        PyErr_Format(PyExc_TypeError, "%s: entry %zd is not a str", what, i);
        return -1;
    }
    Py_ssize_t len;
    const char *s = PyUnicode_AsUTF8AndSize(item, &len);
    if (s == NULL) {
        Py_DECREF(item);
        return -1;
    }
    if (len >= MSD_NAME_MAX || (Py_ssize_t)strlen(s) != len) {
        Py_DECREF(item);
        PyErr_Format(PyExc_ValueError, "%s: entry %zd longer than %d bytes or holds a NUL", what,
                     i, MSD_NAME_MAX - 1);
        return -1;
    }
    memcpy(dst, s, (size_t)len + 1);
    Py_DECREF(item);
    return 0;
}

static int get_names(PyObject *obj, const char *what, Py_ssize_t count, char *first,
                     size_t stride)
{
    if (obj == NULL || obj == Py_None) {
        return 0;
    }
    if (!PySequence_Check(obj) || PyUnicode_Check(obj)) {
        PyErr_Format(PyExc_TypeError, "%s: a sequence of str", what);
        return -1;
    }
    Py_ssize_t len = PySequence_Size(obj);
    if (len < 0) {
        return -1;
    }
    if (len != count) {
        PyErr_Format(PyExc_ValueError, "%s: expected %zd names, got %zd", what, count, len);
        return -1;
    }
    for (Py_ssize_t i = 0; i < count; ++i) {
        if (copy_name(obj, i, what, first + (size_t)i * stride) < 0) {
            return -1;
        }
    }
    return 0;
}

static int Model_fill(ModelObject *self, PyObject *args, PyObject *kw)
{
    static char *kwlist[] = {"mass",     "com",      "inertia",       "b",        "q",
                             "axis",     "joint_type", "parent",      "spring_k", "spring_theta0",
                             "damper_c", "names",    "joint_names",   NULL};
    PyObject *o_mass, *o_com, *o_inertia, *o_b = NULL, *o_q = NULL, *o_axis = NULL,
                                           *o_type = NULL, *o_parent = NULL, *o_k = NULL,
                                           *o_t0 = NULL, *o_c = NULL, *o_names = NULL,
                                           *o_jnames = NULL;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "OOO|OOOOOOOOOO", kwlist, &o_mass, &o_com,
                                     &o_inertia, &o_b, &o_q, &o_axis, &o_type, &o_parent, &o_k,
                                     &o_t0, &o_c, &o_names, &o_jnames)) {
        return -1;
    }
    npy_intp any[1] = {-1};
    PyArrayObject *am = as_array(o_mass, "mass", NPY_DOUBLE, 1, any);
    if (am == NULL) {
        return -1;
    }
    npy_intp nb = PyArray_DIMS(am)[0];
    Py_DECREF(am);
    if (nb < 1 || nb > MSD_MAX_LINKS + 1) {
        raise_msd(MSD_ERR_LINK_COUNT, "Model", NULL, 0, -1);
        return -1;
    }
    const int n = (int)nb - 1;
    /* on the stack (8 KB): a conversion may run Python code (__array__) that builds
     * another model meanwhile */
    msd_body bodies[MSD_MAX_LINKS + 1];
    msd_link links[MSD_MAX_LINKS];
    int parent[MSD_MAX_LINKS];
    double tmp[MSD_MAX_LINKS + 1][9];
    memset(bodies, 0, sizeof(bodies));
    memset(links, 0, sizeof(links));
    double mass[MSD_MAX_LINKS + 1];
    if (get_vec(o_mass, "mass", nb, mass, 0) < 0) {
        return -1;
    }
    for (int k = 0; k <= n; ++k) {
        bodies[k].mass = mass[k];
    }
    if (get_doubles(o_com, "com", nb, 3, &tmp[0][0], 9, 0) < 0) {
        return -1;
    }
    for (int k = 0; k <= n; ++k) {
        memcpy(bodies[k].com, tmp[k], sizeof(bodies[k].com));
    }
    {
        npy_intp d3[3] = {nb, 3, 3};
        PyArrayObject *ai = as_array(o_inertia, "inertia", NPY_DOUBLE, 3, d3);
        if (ai == NULL) {
            return -1;
        }
        const double *src = (const double *)PyArray_DATA(ai);
        for (int k = 0; k <= n; ++k) {
            memcpy(bodies[k].inertia, src + 9 * k, sizeof(bodies[k].inertia));
        }
        Py_DECREF(ai);
    }
    for (int k = 0; k < n; ++k) {
        links[k].q[0] = 1.0;
        links[k].axis[2] = 1.0;
        parent[k] = k;
    }
    if (n > 0) {
        if (o_b != NULL && o_b != Py_None) {
            if (get_doubles(o_b, "b", n, 3, &tmp[0][0], 9, 0) < 0) {
                return -1;
            }
            for (int k = 0; k < n; ++k) {
                memcpy(links[k].b, tmp[k], sizeof(links[k].b));
            }
        }
        if (o_q != NULL && o_q != Py_None) {
            if (get_doubles(o_q, "q", n, 4, &tmp[0][0], 9, 0) < 0) {
                return -1;
            }
            for (int k = 0; k < n; ++k) {
                memcpy(links[k].q, tmp[k], sizeof(links[k].q));
            }
        }
        if (o_axis != NULL && o_axis != Py_None) {
            if (get_doubles(o_axis, "axis", n, 3, &tmp[0][0], 9, 0) < 0) {
                return -1;
            }
            for (int k = 0; k < n; ++k) {
                memcpy(links[k].axis, tmp[k], sizeof(links[k].axis));
            }
        }
        if (o_type != NULL && o_type != Py_None) {
            int ty[MSD_MAX_LINKS];
            if (get_ints(o_type, "joint_type", n, ty) < 0) {
                return -1;
            }
            for (int k = 0; k < n; ++k) {
                links[k].type = (msd_joint_type)ty[k];
            }
        }
        if (o_parent != NULL && o_parent != Py_None && get_ints(o_parent, "parent", n, parent) < 0) {
            return -1;
        }
        double v[MSD_MAX_LINKS];
        if (o_k != NULL && o_k != Py_None) {
            if (get_vec(o_k, "spring_k", n, v, 0) < 0) {
                return -1;
            }
            for (int k = 0; k < n; ++k) {
                links[k].spring_k = v[k];
            }
        }
        if (o_t0 != NULL && o_t0 != Py_None) {
            if (get_vec(o_t0, "spring_theta0", n, v, 0) < 0) {
                return -1;
            }
            for (int k = 0; k < n; ++k) {
                links[k].spring_theta0 = v[k];
            }
        }
        if (o_c != NULL && o_c != Py_None) {
            if (get_vec(o_c, "damper_c", n, v, 0) < 0) {
                return -1;
            }
            for (int k = 0; k < n; ++k) {
                links[k].damper_c = v[k];
            }
        }
    }
    if (get_names(o_names, "names", nb, bodies[0].name, sizeof(msd_body)) < 0) {
        return -1;
    }
    if (n > 0 && get_names(o_jnames, "joint_names", n, links[0].joint_name, sizeof(msd_link)) < 0) {
        return -1;
    }
    for (int k = 0; k < n; ++k) {
        links[k].body = bodies[k + 1];
    }
    msd_status st = msd_model_build_tree(&self->m, &bodies[0], links, parent, n);
    if (st != MSD_OK) {
        int body = -1;
        (void)msd_model_diagnose(&bodies[0], links, parent, n, &body);
        raise_msd(st, "Model", NULL, 0, body);
        return -1;
    }
    Py_XSETREF(self->warnings, PyTuple_New(0));
    return self->warnings == NULL ? -1 : 0;
}


static PyObject *Model_new(PyTypeObject *type, PyObject *args, PyObject *kw)
{
    ModelObject *self = (ModelObject *)type->tp_alloc(type, 0);
    if (self != NULL && Model_fill(self, args, kw) < 0) {
        Py_CLEAR(self);
    }
    return (PyObject *)self;
}

PyDoc_STRVAR(Model_doc,
"Model(mass, com, inertia, b=None, q=None, axis=None, joint_type=None, parent=None,\n"
"      spring_k=None, spring_theta0=None, damper_c=None, names=None, joint_names=None)\n\n"
"A validated msd model (msd_model_build_tree): body 0 is the free-flying base, links 1..n\n"
"follow. Per-body arrays have n + 1 rows (row 0 = base, row k = link k); per-link arrays n\n"
"rows (row k-1 = link k / joint k). SI units throughout.\n"
"  mass (n+1,)        kg, > 0 (a link may be an all-zero gimbal frame, msd.h)\n"
"  com (n+1, 3)       centre of mass from the body-frame origin O_k, body frame, m\n"
"  inertia (n+1,3,3)  about the centre of mass, body axes, kg m^2\n"
"  b (n, 3)           joint location O_k from the parent's origin, parent frame, m (0)\n"
"  q (n, 4)           fixed rotation parent <- link at theta = 0, scalar first (identity)\n"
"  axis (n, 3)        joint axis in the link frame, normalised ((0, 0, 1))\n"
"  joint_type (n,)    0 = revolute (msd.REVOLUTE, default), 1 = prismatic (msd.PRISMATIC)\n"
"  parent (n,)        parent body of link k, 0..k-1 (None: serial chain, parent k-1)\n"
"  spring_k, spring_theta0, damper_c (n,)  joint spring N m/rad (N/m), neutral angle rad\n"
"                     (m), viscous damper N m s/rad (N s/m); 0 by default\n"
"  names (n+1 str), joint_names (n str): optional, < 48 bytes each\n"
"Raises msd.Error (status e.g. 'MSD_ERR_INERTIA', .body = the body at fault), TypeError or\n"
"ValueError (shapes, dtypes). Model.from_urdf loads a URDF file or string.");

static PyObject *Model_from_urdf(PyObject *cls, PyObject *args, PyObject *kw)
{
    static char *kwlist[] = {"path", "text", "mimic_error", NULL};
    PyObject *o_path = Py_None, *o_text = Py_None;
    int mimic_error = 0;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "|OO$p", kwlist, &o_path, &o_text, &mimic_error)) {
        return NULL;
    }
    if ((o_path == Py_None) == (o_text == Py_None)) {
        PyErr_SetString(PyExc_TypeError, "from_urdf: give exactly one of path and text");
        return NULL;
    }
    PyObject *path_bytes = NULL;
    const char *text = NULL;
    Py_ssize_t text_len = 0;
    if (o_path != Py_None) {
        if (!PyUnicode_FSConverter(o_path, &path_bytes)) {
            return NULL;
        }
    } else {
        if (!PyUnicode_Check(o_text)) {
            PyErr_SetString(PyExc_TypeError, "from_urdf: text must be a str");
            return NULL;
        }
        text = PyUnicode_AsUTF8AndSize(o_text, &text_len);
        if (text == NULL) {
            return NULL;
        }
    }
    msd_urdf_parser *p = PyMem_Malloc(sizeof(msd_urdf_parser));
    if (p == NULL) {
        Py_XDECREF(path_bytes);
        return PyErr_NoMemory();
    }
    ModelObject *self = (ModelObject *)((PyTypeObject *)cls)->tp_alloc((PyTypeObject *)cls, 0);
    if (self == NULL) {
        PyMem_Free(p);
        Py_XDECREF(path_bytes);
        return NULL;
    }
    msd_urdf_options opt;
    memset(&opt, 0, sizeof(opt));
    opt.mimic_error = mimic_error;
    msd_urdf_error err;
    memset(&err, 0, sizeof(err));
    msd_status st;
    if (path_bytes != NULL) {
        const char *path = PyBytes_AS_STRING(path_bytes);
        if ((Py_ssize_t)strlen(path) != PyBytes_GET_SIZE(path_bytes)) {
            st = MSD_ERR_IO;
            snprintf(err.message, sizeof(err.message), "from_urdf: path holds a NUL byte");
        } else {
            st = msd_urdf_load_file_opt(p, path, &opt, &self->m, &err);
        }
    } else {
        st = msd_urdf_load_string_opt(p, text, (size_t)text_len, &opt, &self->m, &err);
    }
    Py_XDECREF(path_bytes);
    if (st != MSD_OK) {
        PyMem_Free(p);
        Py_DECREF(self);
        return raise_msd(st, "from_urdf", err.message, err.line, -1);
    }
    int nw = msd_urdf_warning_count(p);
    if (nw > MSD_URDF_MAX_WARNINGS) {
        nw = MSD_URDF_MAX_WARNINGS;
    }
    self->warnings = PyTuple_New(nw);
    for (int i = 0; self->warnings != NULL && i < nw; ++i) {
        PyObject *s = PyUnicode_DecodeUTF8(msd_urdf_warning(p, i),
                                           (Py_ssize_t)strlen(msd_urdf_warning(p, i)), "replace");
        if (s == NULL) {
            Py_CLEAR(self->warnings);
            break;
        }
        PyTuple_SET_ITEM(self->warnings, i, s);
    }
    PyMem_Free(p);
    if (self->warnings == NULL) {
        Py_DECREF(self);
        return NULL;
    }
    return (PyObject *)self;
}

static PyObject *Model_arrays(ModelObject *self, PyObject *Py_UNUSED(ignored))
{
    const msd_model *m = &self->m;
    const int n = m->n;
    double mass[MSD_MAX_LINKS + 1], com[MSD_MAX_LINKS + 1][3], J[MSD_MAX_LINKS + 1][3][3];
    double b[MSD_MAX_LINKS][3], q[MSD_MAX_LINKS][4], ax[MSD_MAX_LINKS][3];
    double sk[MSD_MAX_LINKS], st0[MSD_MAX_LINKS], dc[MSD_MAX_LINKS];
    npy_intp dn[1] = {n};
    PyObject *type = PyArray_ZEROS(1, dn, NPY_LONGLONG, 0);
    PyObject *parent = PyArray_ZEROS(1, dn, NPY_LONGLONG, 0);
    PyObject *names = PyList_New(n + 1), *jnames = PyList_New(n);
    if (!type || !parent || !names || !jnames) {
        Py_XDECREF(type);
        Py_XDECREF(parent);
        Py_XDECREF(names);
        Py_XDECREF(jnames);
        return NULL;
    }
    for (int k = 0; k <= n; ++k) {
        const msd_body *bd = k == 0 ? &m->base : &m->link[k - 1].body;
        mass[k] = bd->mass;
        memcpy(com[k], bd->com, sizeof(com[k]));
        memcpy(J[k], bd->inertia, sizeof(J[k]));
        PyList_SET_ITEM(names, k, PyUnicode_DecodeUTF8(bd->name, (Py_ssize_t)strlen(bd->name),
                                                       "replace"));
    }
    for (int k = 0; k < n; ++k) {
        const msd_link *l = &m->link[k];
        memcpy(b[k], l->b, sizeof(b[k]));
        memcpy(q[k], l->q, sizeof(q[k]));
        memcpy(ax[k], l->axis, sizeof(ax[k]));
        sk[k] = l->spring_k;
        st0[k] = l->spring_theta0;
        dc[k] = l->damper_c;
        ((long long *)PyArray_DATA((PyArrayObject *)type))[k] = (long long)l->type;
        ((long long *)PyArray_DATA((PyArrayObject *)parent))[k] = (long long)m->parent[k + 1];
        PyList_SET_ITEM(jnames, k, PyUnicode_DecodeUTF8(l->joint_name,
                                                        (Py_ssize_t)strlen(l->joint_name),
                                                        "replace"));
    }
    return make_dict("mass", arr1(n + 1, mass), "com", arr2(n + 1, 3, &com[0][0], 3), "inertia",
                     arr3(n + 1, 3, 3, &J[0][0][0]), "b", arr2(n, 3, &b[0][0], 3), "q",
                     arr2(n, 4, &q[0][0], 4), "axis", arr2(n, 3, &ax[0][0], 3), "joint_type",
                     type, "parent", parent, "spring_k", arr1(n, sk), "spring_theta0",
                     arr1(n, st0), "damper_c", arr1(n, dc), "names", names, "joint_names", jnames,
                     NULL);
}

static PyObject *Model_add_wheel(ModelObject *self, PyObject *args, PyObject *kw)
{
    static char *kwlist[] = {"axis", "inertia", "friction", NULL};
    PyObject *o_axis;
    double inertia, friction = 0.0;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "Od|d", kwlist, &o_axis, &inertia, &friction)) {
        return NULL;
    }
    double axis[3];
    if (get_vec(o_axis, "axis", 3, axis, 0) < 0) {
        return NULL;
    }
    CHECK(msd_model_add_wheel(&self->m, axis, inertia, friction), "add_wheel");
    Py_RETURN_NONE;
}

static PyObject *Model_joint_rotation(ModelObject *self, PyObject *args)
{
    int k;
    double theta;
    if (!PyArg_ParseTuple(args, "id", &k, &theta)) {
        return NULL;
    }
    double A[3][3];
    CHECK(msd_joint_rotation(&self->m, k, theta, A), "joint_rotation");
    return arr2(3, 3, &A[0][0], 3);
}

static PyObject *Model_to_urdf(ModelObject *self, PyObject *args, PyObject *kw)
{
    static char *kwlist[] = {"robot_name", NULL};
    const char *name = NULL;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "|z", kwlist, &name)) {
        return NULL;
    }
    size_t len = 0;
    CHECK(msd_urdf_write_string(&self->m, name, NULL, 0, &len), "to_urdf");
    char *buf = PyMem_Malloc(len + 1);
    if (buf == NULL) {
        return PyErr_NoMemory();
    }
    msd_status st = msd_urdf_write_string(&self->m, name, buf, len + 1, &len);
    if (st != MSD_OK) {
        PyMem_Free(buf);
        return raise_st(st, "to_urdf");
    }
    PyObject *s = PyUnicode_DecodeUTF8(buf, (Py_ssize_t)len, "replace");
    PyMem_Free(buf);
    return s;
}

static PyObject *Model_write_urdf(ModelObject *self, PyObject *args, PyObject *kw)
{
    static char *kwlist[] = {"path", "robot_name", NULL};
    PyObject *path_bytes = NULL;
    const char *name = NULL;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "O&|z", kwlist, PyUnicode_FSConverter, &path_bytes,
                                     &name)) {
        return NULL;
    }
    const char *path = PyBytes_AS_STRING(path_bytes);
    if ((Py_ssize_t)strlen(path) != PyBytes_GET_SIZE(path_bytes)) {
        Py_DECREF(path_bytes);
        PyErr_SetString(PyExc_ValueError, "write_urdf: path holds a NUL byte");
        return NULL;
    }
    msd_status st = msd_urdf_write_file(&self->m, name, path);
    Py_DECREF(path_bytes);
    if (st != MSD_OK) {
        return raise_st(st, "write_urdf");
    }
    Py_RETURN_NONE;
}

static PyObject *Model_get_n(ModelObject *self, void *c)
{
    (void)c;
    return PyLong_FromLong(self->m.n);
}
static PyObject *Model_get_frame_snap(ModelObject *self, void *c)
{
    (void)c;
    return PyFloat_FromDouble(self->m.frame_snap);
}
static PyObject *Model_get_dof(ModelObject *self, void *c)
{
    (void)c;
    return PyLong_FromLong(6 + self->m.n);
}
static PyObject *Model_get_mass(ModelObject *self, void *c)
{
    (void)c;
    return PyFloat_FromDouble(msd_model_mass(&self->m));
}
static PyObject *Model_get_warnings(ModelObject *self, void *c)
{
    (void)c;
    return Py_NewRef(self->warnings ? self->warnings : Py_None);
}
static PyObject *Model_get_form(ModelObject *self, void *c)
{
    (void)c;
    return PyUnicode_FromString(form_name(self->m.form));
}
static int Model_set_form(ModelObject *self, PyObject *v, void *c)
{
    (void)c;
    msd_form f;
    if (v == NULL || parse_form(v, &f) < 0) {
        if (v == NULL) {
            PyErr_SetString(PyExc_AttributeError, "cannot delete form");
        }
        return -1;
    }
    msd_status st = msd_model_set_form(&self->m, f);
    if (st != MSD_OK) {
        raise_st(st, "form");
        return -1;
    }
    return 0;
}
static PyObject *Model_get_rates_method(ModelObject *self, void *c)
{
    (void)c;
    return PyUnicode_FromString(self->m.rates_method == MSD_RATES_ARTICULATED ? "articulated"
                                                                               : "cholesky");
}
static int Model_set_rates_method(ModelObject *self, PyObject *v, void *c)
{
    (void)c;
    msd_rates_method r;
    if (v != NULL && PyUnicode_Check(v) && PyUnicode_CompareWithASCIIString(v, "auto") == 0) {
        r = MSD_RATES_AUTO;
    } else if (v != NULL && PyUnicode_Check(v) &&
               PyUnicode_CompareWithASCIIString(v, "cholesky") == 0) {
        r = MSD_RATES_CHOLESKY;
    } else if (v != NULL && PyUnicode_Check(v) &&
               PyUnicode_CompareWithASCIIString(v, "articulated") == 0) {
        r = MSD_RATES_ARTICULATED;
    } else {
        PyErr_SetString(PyExc_ValueError, "rates_method: 'auto', 'cholesky' or 'articulated'");
        return -1;
    }
    msd_status st = msd_model_set_rates_method(&self->m, r);
    if (st != MSD_OK) {
        raise_st(st, "rates_method");
        return -1;
    }
    return 0;
}
static PyObject *Model_get_wheels(ModelObject *self, void *c)
{
    (void)c;
    const msd_model *m = &self->m;
    return make_dict("axis", arr2(m->n_wheels, 3, &m->wheel_axis[0][0], 3), "inertia",
                     arr1(m->n_wheels, m->wheel_inertia), "friction",
                     arr1(m->n_wheels, m->wheel_friction), NULL);
}

static PyMethodDef Model_methods[] = {
    {"from_urdf", (PyCFunction)(void (*)(void))Model_from_urdf,
     METH_VARARGS | METH_KEYWORDS | METH_CLASS,
     "Model.from_urdf(path=None, text=None, *, mimic_error=False)\n\n"
     "Load a URDF file (path) or string (text) (msd_urdf.h: what is read, link order, fixed\n"
     "joints merged). Errors raise msd.Error whose message is the library's one line\n"
     "'file.urdf:12: ...' and whose .line is the line. Warnings (a <mimic> loaded as an\n"
     "independent joint) are in model.warnings; mimic_error=True makes them errors."},
    {"arrays", (PyCFunction)Model_arrays, METH_NOARGS,
     "The model's bodies and links as arrays, keyed as Model()'s arguments (Model(**m.arrays())\n"
     "rebuilds it): mass, com, inertia (n+1 rows, row 0 the base), b, q, axis, joint_type,\n"
     "parent, spring_k, spring_theta0, damper_c (n rows), names, joint_names."},
    {"add_wheel", (PyCFunction)(void (*)(void))Model_add_wheel, METH_VARARGS | METH_KEYWORDS,
     "add_wheel(axis, inertia, friction=0.0): a reaction wheel on the base; spin axis in the\n"
     "base frame, axial inertia kg m^2 (> 0; the base inertia holds its transverse inertia),\n"
     "viscous friction N m s (>= 0). Before states are made."},
    {"joint_rotation", (PyCFunction)Model_joint_rotation, METH_VARARGS,
     "joint_rotation(k, theta) -> (3, 3): A_k = R(q_k) Rot(axis_k, theta), link k -> parent."},
    {"to_urdf", (PyCFunction)(void (*)(void))Model_to_urdf, METH_VARARGS | METH_KEYWORDS,
     "to_urdf(robot_name=None) -> str: the model as URDF (loads back bit for bit)."},
    {"write_urdf", (PyCFunction)(void (*)(void))Model_write_urdf, METH_VARARGS | METH_KEYWORDS,
     "write_urdf(path, robot_name=None): msd_urdf_write_file (the old file or the whole new\n"
     "one, never a part: written to path.tmp and renamed; MSD_ERR_IO on failure)."},
    {NULL, NULL, 0, NULL}};

static PyGetSetDef Model_getset[] = {
    {"n", (getter)Model_get_n, NULL, "number of links (joints)", NULL},
    {"frame_snap", (getter)Model_get_frame_snap, NULL,
     "largest change snapping made to a cosine or sine of the internal joint frames (<= 4 ulp of "
     "1; msd.h, THE MODEL AS GIVEN)", NULL},
    {"dof", (getter)Model_get_dof, NULL, "degrees of freedom, 6 + n", NULL},
    {"total_mass", (getter)Model_get_mass, NULL, "total mass, kg", NULL},
    {"warnings", (getter)Model_get_warnings, NULL, "warnings of the URDF load (tuple of str)",
     NULL},
    {"form", (getter)Model_get_form, (setter)Model_set_form,
     "'paper' or 'orbit': the momentum form given to new states (msd_model_set_form)", NULL},
    {"rates_method", (getter)Model_get_rates_method, (setter)Model_set_rates_method,
     "'cholesky' or 'articulated' (set 'auto' to let msd choose)", NULL},
    {"wheels", (getter)Model_get_wheels, NULL,
     "reaction wheels: dict of axis (base frame), inertia (kg m^2), friction (N m s)", NULL},
    {NULL, NULL, NULL, NULL, NULL}};

static PyTypeObject ModelType = {
    PyVarObject_HEAD_INIT(NULL, 0).tp_name = "msd.Model",
    .tp_basicsize = sizeof(ModelObject),
    .tp_dealloc = (destructor)Model_dealloc,
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_doc = Model_doc,
    .tp_methods = Model_methods,
    .tp_getset = Model_getset,
    .tp_new = Model_new,
};

/* ---- Sim ---- */

typedef struct {
    PyObject_HEAD ModelObject *model;
    int running; /* run() is stepping without the GIL */
    int control_on, gravity_on;
    msd_state state;
    msd_loads loads; /* the constant loads; callback set by sync_callback */
    msd_step_options opts;
    msd_step_info info;
    msd_gravity grav;
    msd_control ctrl;
    msd_work work;
} SimObject;

static PyTypeObject SimType;

static void sync_callback(SimObject *s)
{
    if (s->control_on) {
        s->loads.callback = msd_control_load_callback;
        s->loads.user = &s->ctrl;
        (void)msd_control_set_chain(&s->ctrl, s->gravity_on ? msd_gravity_load_callback : NULL,
                                    s->gravity_on ? (void *)&s->grav : NULL);
    } else if (s->gravity_on) {
        s->loads.callback = msd_gravity_load_callback;
        s->loads.user = &s->grav;
    } else {
        s->loads.callback = NULL;
        s->loads.user = NULL;
    }
    /* gravity alone: its derivatives in closed form for linearize and second_order (the
     * controller's are its own; the two chained take the general path, differenced) */
    s->loads.tangent = !s->control_on && s->gravity_on ? msd_gravity_load_tangent : NULL;
}

static void Sim_dealloc(SimObject *self)
{
    Py_XDECREF(self->model);
    Py_TYPE(self)->tp_free((PyObject *)self);
}

/* msd_state_set from keyword arrays; t_default used when t is None. */
static int set_state_kw(SimObject *self, PyObject *o_r, PyObject *o_q, PyObject *o_theta,
                        PyObject *o_v, PyObject *o_w, PyObject *o_td, PyObject *o_wr,
                        PyObject *o_t, double t_default, const char *fn)
{
    const msd_model *m = &self->model->m;
    double r[3] = {0, 0, 0}, q[4] = {1, 0, 0, 0}, theta[MSD_MAX_LINKS];
    msd_rates v;
    memset(&v, 0, sizeof(v));
    memset(theta, 0, sizeof(theta));
    double t = t_default;
    if (get_vec(o_r, "r", 3, r, 1) < 0 || get_vec(o_q, "q", 4, q, 1) < 0 ||
        get_vec(o_theta, "theta", m->n, theta, 1) < 0 || get_vec(o_v, "v_base", 3, v.v_base, 1) < 0 ||
        get_vec(o_w, "w_base", 3, v.w_base, 1) < 0 ||
        get_vec(o_td, "thetadot", m->n, v.thetadot, 1) < 0 ||
        get_vec(o_wr, "wheel_rate", m->n_wheels, v.wheel_rate, 1) < 0) {
        return -1;
    }
    if (o_t != NULL && o_t != Py_None) {
        t = PyFloat_AsDouble(o_t);
        if (t == -1.0 && PyErr_Occurred()) {
            return -1;
        }
    }
    msd_status st = msd_state_set(m, r, q, theta, &v, t, &self->state);
    if (st != MSD_OK) {
        raise_st(st, fn);
        return -1;
    }
    return 0;
}

static int Sim_fill(SimObject *self, PyObject *args, PyObject *kw)
{
    static char *kwlist[] = {"model", "r", "q", "theta", "v_base", "w_base", "thetadot",
                             "wheel_rate", "t", NULL};
    PyObject *o_model, *o_r = NULL, *o_q = NULL, *o_theta = NULL, *o_v = NULL, *o_w = NULL,
                       *o_td = NULL, *o_wr = NULL, *o_t = NULL;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "O!|OOOOOOOO", kwlist, &ModelType, &o_model, &o_r,
                                     &o_q, &o_theta, &o_v, &o_w, &o_td, &o_wr, &o_t)) {
        return -1;
    }
    Py_INCREF(o_model);
    Py_XSETREF(self->model, (ModelObject *)o_model);
    if (set_state_kw(self, o_r, o_q, o_theta, o_v, o_w, o_td, o_wr, o_t, 0.0, "Sim") < 0) {
        return -1;
    }
    (void)msd_loads_zero(&self->loads);
    self->opts = msd_step_options_default();
    memset(&self->info, 0, sizeof(self->info));
    self->control_on = 0;
    self->gravity_on = 0;
    (void)msd_gravity_earth(&self->grav);
    msd_status st = msd_control_init(&self->ctrl, &self->model->m, &self->state);
    if (st != MSD_OK) {
        raise_st(st, "Sim");
        return -1;
    }
    sync_callback(self);
    return 0;
}


static PyObject *Sim_new(PyTypeObject *type, PyObject *args, PyObject *kw)
{
    SimObject *self = (SimObject *)type->tp_alloc(type, 0);
    if (self != NULL && Sim_fill(self, args, kw) < 0) {
        Py_CLEAR(self);
    }
    return (PyObject *)self;
}

#define SIM_MODEL(self) (&(self)->model->m)

static PyObject *Sim_set_state(SimObject *self, PyObject *args, PyObject *kw)
{
    static char *kwlist[] = {"r", "q", "theta", "v_base", "w_base", "thetadot", "wheel_rate", "t",
                             NULL};
    PyObject *o_r = NULL, *o_q = NULL, *o_theta = NULL, *o_v = NULL, *o_w = NULL, *o_td = NULL,
             *o_wr = NULL, *o_t = NULL;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "|$OOOOOOOO", kwlist, &o_r, &o_q, &o_theta, &o_v,
                                     &o_w, &o_td, &o_wr, &o_t)) {
        return NULL;
    }
    if (set_state_kw(self, o_r, o_q, o_theta, o_v, o_w, o_td, o_wr, o_t, self->state.t,
                     "set_state") < 0) {
        return NULL;
    }
    Py_RETURN_NONE;
}

/* state and load fields as arrays */
enum {
    F_P0, F_H0, F_HA, F_R, F_Q, F_THETA, F_HW, L_FORCE, L_MOMENT, L_U, L_ACCEL, L_UWHEEL
};

static double *field_ptr(SimObject *s, int id, npy_intp *rows, npy_intp *cols)
{
    const msd_model *m = SIM_MODEL(s);
    *cols = -1;
    switch (id) {
    case F_P0: *rows = 3; return s->state.P0;
    case F_H0: *rows = 3; return s->state.H0;
    case F_HA: *rows = m->n; return s->state.Ha;
    case F_R: *rows = 3; return s->state.r_inertial;
    case F_Q: *rows = 4; return s->state.q_base;
    case F_THETA: *rows = m->n; return s->state.theta;
    case F_HW: *rows = m->n_wheels; return s->state.hw;
    case L_FORCE: *rows = m->n + 1; *cols = 3; return &s->loads.force[0][0];
    case L_MOMENT: *rows = m->n + 1; *cols = 3; return &s->loads.moment[0][0];
    case L_U: *rows = m->n; return s->loads.u;
    case L_ACCEL: *rows = 3; return s->loads.accel_inertial;
    default: *rows = m->n_wheels; return s->loads.u_wheel;
    }
}

static PyObject *Sim_get_field(SimObject *self, void *closure)
{
    npy_intp rows, cols;
    const double *p = field_ptr(self, (int)(intptr_t)closure, &rows, &cols);
    return cols < 0 ? arr1(rows, p) : arr2(rows, cols, p, cols);
}

static int Sim_set_field(SimObject *self, PyObject *v, void *closure)
{
    if (v == NULL) {
        PyErr_SetString(PyExc_AttributeError, "cannot delete a state or load field");
        return -1;
    }
    npy_intp rows, cols;
    double *p = field_ptr(self, (int)(intptr_t)closure, &rows, &cols);
    double tmp[(MSD_MAX_LINKS + 1) * 3];
    if (get_doubles(v, "value", rows, cols, tmp, cols < 0 ? 0 : cols, 0) < 0) {
        return -1;
    }
    memcpy(p, tmp, (size_t)(rows * (cols < 0 ? 1 : cols)) * sizeof(double));
    return 0;
}

static PyObject *Sim_get_t(SimObject *self, void *c)
{
    (void)c;
    return PyFloat_FromDouble(self->state.t);
}
static int Sim_set_t(SimObject *self, PyObject *v, void *c)
{
    (void)c;
    if (v == NULL) {
        PyErr_SetString(PyExc_AttributeError, "cannot delete t");
        return -1;
    }
    double t = PyFloat_AsDouble(v);
    if (t == -1.0 && PyErr_Occurred()) {
        return -1;
    }
    self->state.t = t;
    self->state.t_lo = 0.0; /* msd.h, THE CLOCK: the time is then t exactly */
    return 0;
}
static PyObject *Sim_get_t_lo(SimObject *self, void *c)
{
    (void)c;
    return PyFloat_FromDouble(self->state.t_lo);
}
static PyObject *Sim_get_form(SimObject *self, void *c)
{
    (void)c;
    return PyUnicode_FromString(form_name(self->state.form));
}
static int Sim_set_form(SimObject *self, PyObject *v, void *c)
{
    (void)c;
    msd_form f;
    if (v == NULL || parse_form(v, &f) < 0) {
        if (v == NULL) {
            PyErr_SetString(PyExc_AttributeError, "cannot delete form");
        }
        return -1;
    }
    msd_status st = msd_state_convert(SIM_MODEL(self), &self->state, f);
    if (st != MSD_OK) {
        raise_st(st, "form");
        return -1;
    }
    return 0;
}
static PyObject *Sim_get_model(SimObject *self, void *c)
{
    (void)c;
    return Py_NewRef((PyObject *)self->model);
}
static PyObject *Sim_get_flag(SimObject *self, void *c)
{
    return PyBool_FromLong(c == NULL ? self->control_on : self->gravity_on);
}
static int Sim_set_flag(SimObject *self, PyObject *v, void *c)
{
    if (v == NULL) {
        PyErr_SetString(PyExc_AttributeError, "cannot delete");
        return -1;
    }
    int on = PyObject_IsTrue(v);
    if (on < 0) {
        return -1;
    }
    if (c == NULL) {
        self->control_on = on;
    } else {
        self->gravity_on = on;
    }
    sync_callback(self);
    return 0;
}
static PyObject *Sim_get_info(SimObject *self, void *c)
{
    (void)c;
    const msd_step_info *i = &self->info;
    return Py_BuildValue("{s:i,s:i,s:i,s:i,s:d,s:d}", "evaluations", i->evaluations, "substeps",
                         i->substeps, "rejected", i->rejected, "cap_hit", i->cap_hit, "err_norm",
                         i->err_norm, "err_max", i->err_max);
}

/* The state's integrated fields in msd_linearize's order. */
static int state_vector_len(const msd_model *m)
{
    return 13 + 2 * m->n + m->n_wheels;
}
static void state_to_vec(const msd_model *m, const msd_state *s, double *x)
{
    int i = 0;
    for (int k = 0; k < 3; ++k) x[i++] = s->P0[k];
    for (int k = 0; k < 3; ++k) x[i++] = s->H0[k];
    for (int k = 0; k < m->n; ++k) x[i++] = s->Ha[k];
    for (int k = 0; k < 3; ++k) x[i++] = s->r_inertial[k];
    for (int k = 0; k < 4; ++k) x[i++] = s->q_base[k];
    for (int k = 0; k < m->n; ++k) x[i++] = s->theta[k];
    for (int k = 0; k < m->n_wheels; ++k) x[i++] = s->hw[k];
}
static void vec_to_state(const msd_model *m, const double *x, msd_state *s)
{
    int i = 0;
    for (int k = 0; k < 3; ++k) s->P0[k] = x[i++];
    for (int k = 0; k < 3; ++k) s->H0[k] = x[i++];
    for (int k = 0; k < m->n; ++k) s->Ha[k] = x[i++];
    for (int k = 0; k < 3; ++k) s->r_inertial[k] = x[i++];
    for (int k = 0; k < 4; ++k) s->q_base[k] = x[i++];
    for (int k = 0; k < m->n; ++k) s->theta[k] = x[i++];
    for (int k = 0; k < m->n_wheels; ++k) s->hw[k] = x[i++];
}

static PyObject *Sim_state_vector(SimObject *self, PyObject *Py_UNUSED(ignored))
{
    double x[MSD_LIN_MAX_X];
    state_to_vec(SIM_MODEL(self), &self->state, x);
    return arr1(state_vector_len(SIM_MODEL(self)), x);
}

static PyObject *Sim_set_state_vector(SimObject *self, PyObject *arg)
{
    double x[MSD_LIN_MAX_X];
    if (get_vec(arg, "x", state_vector_len(SIM_MODEL(self)), x, 0) < 0) {
        return NULL;
    }
    vec_to_state(SIM_MODEL(self), x, &self->state);
    Py_RETURN_NONE;
}

static PyObject *state_dict(const msd_model *m, const msd_state *s)
{
    return make_dict("t", PyFloat_FromDouble(s->t), "t_lo", PyFloat_FromDouble(s->t_lo), "form",
                     PyUnicode_FromString(form_name(s->form)), "P0", arr1(3, s->P0), "H0",
                     arr1(3, s->H0), "Ha", arr1(m->n, s->Ha), "r_inertial", arr1(3, s->r_inertial),
                     "q_base", arr1(4, s->q_base), "theta", arr1(m->n, s->theta), "hw",
                     arr1(m->n_wheels, s->hw), NULL);
}

static PyObject *Sim_get_state(SimObject *self, PyObject *Py_UNUSED(ignored))
{
    return state_dict(SIM_MODEL(self), &self->state);
}

static PyObject *Sim_copy(SimObject *self, PyObject *Py_UNUSED(ignored))
{
    SimObject *c = (SimObject *)SimType.tp_alloc(&SimType, 0);
    if (c == NULL) {
        return NULL;
    }
    const size_t off = offsetof(SimObject, control_on);
    memcpy((char *)c + off, (const char *)self + off, sizeof(SimObject) - off);
    c->model = (ModelObject *)Py_NewRef((PyObject *)self->model);
    sync_callback(c);
    return (PyObject *)c;
}

/* ---- loads ---- */

static PyObject *Sim_zero_loads(SimObject *self, PyObject *Py_UNUSED(ignored))
{
    (void)msd_loads_zero(&self->loads);
    sync_callback(self);
    Py_RETURN_NONE;
}

static PyObject *Sim_add_force(SimObject *self, PyObject *args)
{
    int body;
    PyObject *o_p, *o_f;
    if (!PyArg_ParseTuple(args, "iOO", &body, &o_p, &o_f)) {
        return NULL;
    }
    double p[3] = {0, 0, 0}, f[3];
    if (get_vec(o_p, "point", 3, p, 1) < 0 || get_vec(o_f, "force", 3, f, 0) < 0) {
        return NULL;
    }
    CHECK(msd_loads_add_force(&self->loads, SIM_MODEL(self), body, p, f), "add_force");
    Py_RETURN_NONE;
}

static PyObject *Sim_add_couple(SimObject *self, PyObject *args)
{
    int body;
    PyObject *o_c;
    if (!PyArg_ParseTuple(args, "iO", &body, &o_c)) {
        return NULL;
    }
    double c[3];
    if (get_vec(o_c, "couple", 3, c, 0) < 0) {
        return NULL;
    }
    CHECK(msd_loads_add_couple(&self->loads, SIM_MODEL(self), body, c), "add_couple");
    Py_RETURN_NONE;
}

/* ---- integration ---- */

static PyObject *Sim_set_integrator(SimObject *self, PyObject *args, PyObject *kw)
{
    static char *kwlist[] = {"method", "adaptive", "tol", "max_substeps", NULL};
    const char *method = "rk4";
    int adaptive = 0, max_sub = 0;
    double tol = 0.0;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "|spdi", kwlist, &method, &adaptive, &tol,
                                     &max_sub)) {
        return NULL;
    }
    msd_step_options o;
    memset(&o, 0, sizeof(o));
    if (strcmp(method, "rk4") == 0) {
        o.method = MSD_RK4;
    } else if (strcmp(method, "rk45") == 0) {
        o.method = MSD_RK45;
    } else {
        PyErr_SetString(PyExc_ValueError, "method: 'rk4' or 'rk45'");
        return NULL;
    }
    o.adaptive = adaptive;
    o.tol = tol;
    o.max_substeps = max_sub;
    self->opts = o;
    Py_RETURN_NONE;
}

static PyObject *step_error(SimObject *self, msd_status st, const char *fn)
{
    if (st == MSD_ERR_CALLBACK && self->control_on && self->ctrl.callback_status != MSD_OK) {
        char msg[256];
        snprintf(msg, sizeof(msg), "%s: %s (the load callback: %s)", fn, msd_status_str(st),
                 msd_status_str(self->ctrl.callback_status));
        return raise_msd(st, fn, msg, 0, -1);
    }
    return raise_st(st, fn);
}

static int busy(SimObject *self)
{
    if (self->running) {
        PyErr_SetString(PyExc_RuntimeError, "this Sim is running (run) in another thread");
        return 1;
    }
    return 0;
}

static PyObject *Sim_step(SimObject *self, PyObject *arg)
{
    if (busy(self)) {
        return NULL;
    }
    const double dt = PyFloat_AsDouble(arg);
    if (dt == -1.0 && PyErr_Occurred()) {
        return NULL;
    }
    const msd_status st = msd_step(&self->model->m, &self->state, &self->loads, dt, &self->opts,
                                   &self->work, &self->info);
    if (st != MSD_OK) {
        return step_error(self, st, "step");
    }
    Py_RETURN_NONE;
}

/* The trajectory columns of run(). */
typedef struct {
    PyObject *t, *r, *q, *theta, *P0, *H0, *Ha, *hw, *v, *w, *td, *wr, *u;
} traj_arrays;

static PyObject *traj_dict(traj_arrays *a, npy_intp rows)
{
    PyObject *all[13] = {a->t, a->r, a->q, a->theta, a->P0, a->H0, a->Ha, a->hw,
                         a->v, a->w, a->td, a->wr, a->u};
    static const char *keys[13] = {"t", "r_inertial", "q_base", "theta", "P0", "H0", "Ha",
                                   "hw", "v_base", "w_base", "thetadot", "wheel_rate", "u"};
    PyObject *d = PyDict_New();
    for (int i = 0; i < 13; ++i) {
        if (all[i] == NULL) {
            continue;
        }
        PyObject *v = all[i];
        if (d != NULL && rows < PyArray_DIMS((PyArrayObject *)v)[0]) {
            PyObject *stop = PyLong_FromSsize_t((Py_ssize_t)rows);
            PyObject *sl = stop ? PySlice_New(NULL, stop, NULL) : NULL;
            v = sl ? PyObject_GetItem(all[i], sl) : NULL;
            Py_XDECREF(sl);
            Py_XDECREF(stop);
        } else {
            Py_INCREF(v);
        }
        if (d != NULL && (v == NULL || PyDict_SetItemString(d, keys[i], v) < 0)) {
            Py_CLEAR(d);
        }
        Py_XDECREF(v);
    }
    return d;
}

static void traj_free(traj_arrays *a)
{
    PyObject **p = (PyObject **)a;
    for (size_t i = 0; i < sizeof(*a) / sizeof(PyObject *); ++i) {
        Py_CLEAR(p[i]);
    }
}

#define ROW(arr, width, row) ((double *)PyArray_DATA((PyArrayObject *)(arr)) + (row) * (width))

static msd_status record_row(SimObject *self, traj_arrays *a, npy_intp i)
{
    const msd_model *m = SIM_MODEL(self);
    const msd_state *s = &self->state;
    const int n = m->n, nw = m->n_wheels;
    ROW(a->t, 1, i)[0] = s->t;
    memcpy(ROW(a->r, 3, i), s->r_inertial, 3 * sizeof(double));
    memcpy(ROW(a->q, 4, i), s->q_base, 4 * sizeof(double));
    memcpy(ROW(a->P0, 3, i), s->P0, 3 * sizeof(double));
    memcpy(ROW(a->H0, 3, i), s->H0, 3 * sizeof(double));
    if (n > 0) {
        memcpy(ROW(a->theta, n, i), s->theta, (size_t)n * sizeof(double));
        memcpy(ROW(a->Ha, n, i), s->Ha, (size_t)n * sizeof(double));
    }
    if (nw > 0) {
        memcpy(ROW(a->hw, nw, i), s->hw, (size_t)nw * sizeof(double));
    }
    if (a->v == NULL) {
        return MSD_OK;
    }
    msd_rates v;
    msd_status st = msd_rates_get(m, s, &self->work, &v);
    if (st != MSD_OK) {
        return st;
    }
    memcpy(ROW(a->v, 3, i), v.v_base, 3 * sizeof(double));
    memcpy(ROW(a->w, 3, i), v.w_base, 3 * sizeof(double));
    if (nw > 0) {
        memcpy(ROW(a->wr, nw, i), v.wheel_rate, (size_t)nw * sizeof(double));
    }
    if (n > 0) {
        memcpy(ROW(a->td, n, i), v.thetadot, (size_t)n * sizeof(double));
        double *u = ROW(a->u, n, i);
        if (self->control_on) {
            st = msd_control_torques(&self->ctrl, m, s, &v, u);
            if (st != MSD_OK) {
                return st;
            }
        } else {
            memset(u, 0, (size_t)n * sizeof(double));
        }
        for (int k = 0; k < n; ++k) {
            u[k] += self->loads.u[k];
        }
    }
    return MSD_OK;
}

static PyObject *Sim_run(SimObject *self, PyObject *args, PyObject *kw)
{
    static char *kwlist[] = {"dt", "steps", "every", "rates", NULL};
    double dt;
    Py_ssize_t steps, every = 1;
    int rates = 1;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "dn|np", kwlist, &dt, &steps, &every, &rates)) {
        return NULL;
    }
    if (steps < 0 || every < 1) {
        PyErr_SetString(PyExc_ValueError, "run: steps >= 0 and every >= 1");
        return NULL;
    }
    if (busy(self)) {
        return NULL;
    }
    const msd_model *m = SIM_MODEL(self);
    const npy_intp rows = (npy_intp)(steps / every + 1), n = m->n, nw = m->n_wheels;
    traj_arrays a;
    memset(&a, 0, sizeof(a));
    npy_intp d1[1] = {rows};
    a.t = PyArray_SimpleNew(1, d1, NPY_DOUBLE);
    a.r = empty2(rows, 3);
    a.q = empty2(rows, 4);
    a.theta = empty2(rows, n);
    a.P0 = empty2(rows, 3);
    a.H0 = empty2(rows, 3);
    a.Ha = empty2(rows, n);
    a.hw = empty2(rows, nw);
    int fail = !a.t || !a.r || !a.q || !a.theta || !a.P0 || !a.H0 || !a.Ha || !a.hw;
    if (rates && !fail) {
        a.v = empty2(rows, 3);
        a.w = empty2(rows, 3);
        a.td = empty2(rows, n);
        a.wr = empty2(rows, nw);
        a.u = empty2(rows, n);
        fail = !a.v || !a.w || !a.td || !a.wr || !a.u;
    }
    if (fail) {
        traj_free(&a);
        return NULL;
    }
    const char *fn = "run";
    msd_status st = record_row(self, &a, 0);
    npy_intp row = 1;
    /* the steps run without the GIL, in chunks of 8192 between which signals are checked
     * (Ctrl-C): record_row writes only into the arrays made above, which no other thread
     * can see yet, and calls no Python API */
    Py_ssize_t i = 1;
    while (st == MSD_OK && i <= steps) {
        const Py_ssize_t end = steps - i < 8191 ? steps : i + 8191;
        self->running = 1;
        Py_BEGIN_ALLOW_THREADS
        for (; i <= end; ++i) {
            st = msd_step(m, &self->state, &self->loads, dt, &self->opts, &self->work,
                          &self->info);
            if (st != MSD_OK) {
                break;
            }
            if (i % every == 0) {
                st = record_row(self, &a, row);
                if (st != MSD_OK) {
                    break;
                }
                ++row;
            }
        }
        Py_END_ALLOW_THREADS
        self->running = 0;
        if (st == MSD_OK && PyErr_CheckSignals() < 0) {
            traj_free(&a);
            return NULL;
        }
    }
    if (st != MSD_OK) {
        step_error(self, st, fn);
        PyObject *t, *v, *tb;
        PyErr_Fetch(&t, &v, &tb);
        PyErr_NormalizeException(&t, &v, &tb);
        PyObject *d = traj_dict(&a, row);
        if (d != NULL && v != NULL) {
            PyObject_SetAttrString(v, "trajectory", d);
        }
        Py_XDECREF(d);
        PyErr_Restore(t, v, tb);
        traj_free(&a);
        return NULL;
    }
    PyObject *d = traj_dict(&a, rows);
    traj_free(&a);
    return d;
}

/* ---- control ---- */

static PyObject *ctrl_done(SimObject *self, msd_status st, const char *fn)
{
    if (st != MSD_OK) {
        return raise_st(st, fn);
    }
    self->control_on = 1;
    sync_callback(self);
    Py_RETURN_NONE;
}

static PyObject *Sim_control_reset(SimObject *self, PyObject *Py_UNUSED(ignored))
{
    msd_status st = msd_control_init(&self->ctrl, SIM_MODEL(self), &self->state);
    if (st != MSD_OK) {
        return raise_st(st, "control_reset");
    }
    sync_callback(self);
    Py_RETURN_NONE;
}

static PyObject *Sim_control_gains(SimObject *self, PyObject *args, PyObject *kw)
{
    static char *kwlist[] = {"k_theta", "k_w", "joint", NULL};
    double a, b;
    int joint = MSD_CONTROL_ALL;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "dd|i", kwlist, &a, &b, &joint)) {
        return NULL;
    }
    return ctrl_done(self, msd_control_set_gains(&self->ctrl, joint, a, b), "control_gains");
}

static PyObject *Sim_control_natural(SimObject *self, PyObject *args, PyObject *kw)
{
    static char *kwlist[] = {"wn", "zeta", "joint", NULL};
    double a, b;
    int joint = MSD_CONTROL_ALL;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "dd|i", kwlist, &a, &b, &joint)) {
        return NULL;
    }
    return ctrl_done(self, msd_control_set_natural(&self->ctrl, joint, a, b), "control_natural");
}

static PyObject *Sim_control_limits(SimObject *self, PyObject *args, PyObject *kw)
{
    static char *kwlist[] = {"u_max", "rate_max", "accel_max", "joint", NULL};
    double u = INFINITY, r = INFINITY, acc = INFINITY;
    int joint = MSD_CONTROL_ALL;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "|dddi", kwlist, &u, &r, &acc, &joint)) {
        return NULL;
    }
    return ctrl_done(self, msd_control_set_limits(&self->ctrl, joint, u, r, acc),
                     "control_limits");
}

static PyObject *Sim_control_enable_joint(SimObject *self, PyObject *args, PyObject *kw)
{
    static char *kwlist[] = {"joint", "enabled", NULL};
    int joint, on = 1;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "i|p", kwlist, &joint, &on)) {
        return NULL;
    }
    return ctrl_done(self, msd_control_enable(&self->ctrl, joint, on), "control_enable_joint");
}

static int get_time(PyObject *o_t, double dflt, double *t)
{
    *t = dflt;
    if (o_t != NULL && o_t != Py_None) {
        *t = PyFloat_AsDouble(o_t);
        if (*t == -1.0 && PyErr_Occurred()) {
            return -1;
        }
    }
    return 0;
}

static PyObject *Sim_control_set_point(SimObject *self, PyObject *args, PyObject *kw)
{
    static char *kwlist[] = {"joint", "theta", "t", "move", NULL};
    int joint, move = 0;
    double theta, t;
    PyObject *o_t = NULL;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "id|Op", kwlist, &joint, &theta, &o_t, &move) ||
        get_time(o_t, self->state.t, &t) < 0) {
        return NULL;
    }
    return ctrl_done(self,
                     msd_control_set_point(&self->ctrl, joint, theta, t,
                                           move ? MSD_CONTROL_MOVE : MSD_CONTROL_STEP),
                     "control_set_point");
}

static PyObject *Sim_control_set_points(SimObject *self, PyObject *args, PyObject *kw)
{
    static char *kwlist[] = {"theta", "t", "move", NULL};
    int move = 0;
    double t, theta[MSD_MAX_LINKS];
    PyObject *o_theta, *o_t = NULL;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "O|Op", kwlist, &o_theta, &o_t, &move) ||
        get_time(o_t, self->state.t, &t) < 0 ||
        get_vec(o_theta, "theta", SIM_MODEL(self)->n, theta, 0) < 0) {
        return NULL;
    }
    return ctrl_done(self,
                     msd_control_set_points(&self->ctrl, theta, t,
                                            move ? MSD_CONTROL_MOVE : MSD_CONTROL_STEP),
                     "control_set_points");
}

static PyObject *Sim_control_script(SimObject *self, PyObject *args, PyObject *kw)
{
    static char *kwlist[] = {"times", "theta", "move", NULL};
    PyObject *o_times, *o_theta, *o_move = Py_True;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "OO|O", kwlist, &o_times, &o_theta, &o_move)) {
        return NULL;
    }
    npy_intp any[1] = {-1};
    PyArrayObject *at = as_array(o_times, "times", NPY_DOUBLE, 1, any);
    if (at == NULL) {
        return NULL;
    }
    const npy_intp count = PyArray_DIMS(at)[0];
    Py_DECREF(at);
    if (count < 1 || count > MSD_CONTROL_MAX_POINTS) {
        return raise_st(MSD_ERR_CAPACITY, "control_script");
    }
    const int n = SIM_MODEL(self)->n;
    double times[MSD_CONTROL_MAX_POINTS];
    msd_control_point pts[MSD_CONTROL_MAX_POINTS];
    double th[MSD_CONTROL_MAX_POINTS * MSD_MAX_LINKS];
    int mv[MSD_CONTROL_MAX_POINTS];
    memset(pts, 0, sizeof(pts));
    if (get_vec(o_times, "times", count, times, 0) < 0 ||
        get_doubles(o_theta, "theta", count, n, th, n, 0) < 0) {
        return NULL;
    }
    if (PyBool_Check(o_move)) {
        for (npy_intp i = 0; i < count; ++i) {
            mv[i] = o_move == Py_True;
        }
    } else if (get_ints(o_move, "move", count, mv) < 0) {
        return NULL;
    }
    for (npy_intp i = 0; i < count; ++i) {
        pts[i].t = times[i];
        memcpy(pts[i].theta, th + i * n, (size_t)n * sizeof(double));
        pts[i].transition = mv[i] ? MSD_CONTROL_MOVE : MSD_CONTROL_STEP;
    }
    return ctrl_done(self, msd_control_set_script(&self->ctrl, pts, (int)count),
                     "control_script");
}

static PyObject *Sim_control_reference(SimObject *self, PyObject *args)
{
    PyObject *o_t = NULL;
    double t, a[MSD_MAX_LINKS], b[MSD_MAX_LINKS], c[MSD_MAX_LINKS];
    if (!PyArg_ParseTuple(args, "|O", &o_t) || get_time(o_t, self->state.t, &t) < 0) {
        return NULL;
    }
    CHECK(msd_control_reference(&self->ctrl, t, a, b, c), "control_reference");
    const int n = SIM_MODEL(self)->n;
    return Py_BuildValue("NNN", arr1(n, a), arr1(n, b), arr1(n, c));
}

static PyObject *Sim_control_end_time(SimObject *self, PyObject *args)
{
    int joint = MSD_CONTROL_ALL;
    double t;
    if (!PyArg_ParseTuple(args, "|i", &joint)) {
        return NULL;
    }
    CHECK(msd_control_end_time(&self->ctrl, joint, &t), "control_end_time");
    return PyFloat_FromDouble(t);
}

static PyObject *Sim_control_torques(SimObject *self, PyObject *Py_UNUSED(ignored))
{
    msd_rates v;
    double u[MSD_MAX_LINKS];
    CHECK(msd_rates_get(SIM_MODEL(self), &self->state, &self->work, &v), "control_torques");
    CHECK(msd_control_torques(&self->ctrl, SIM_MODEL(self), &self->state, &v, u),
          "control_torques");
    return arr1(SIM_MODEL(self)->n, u);
}

static PyObject *Sim_get_control_last(SimObject *self, void *c)
{
    (void)c;
    const msd_control *k = &self->ctrl;
    const int n = k->n;
    npy_intp dn[1] = {n};
    PyObject *flags = PyArray_ZEROS(1, dn, NPY_LONGLONG, 0);
    if (flags != NULL) {
        for (int i = 0; i < n; ++i) {
            ((long long *)PyArray_DATA((PyArrayObject *)flags))[i] = k->flags_last[i];
        }
    }
    return make_dict("has_last", PyBool_FromLong(k->has_last), "t", PyFloat_FromDouble(k->t_last),
                     "u", arr1(n, k->u_last), "theta_d", arr1(n, k->theta_d_last), "thetadot_d",
                     arr1(n, k->thetadot_d_last), "thetaddot_d", arr1(n, k->thetaddot_d_last),
                     "rate_cmd", arr1(n, k->rate_cmd_last), "Ja", arr1(n, k->Ja_last), "flags",
                     flags, NULL);
}

/* ---- gravity ---- */

static PyObject *Sim_set_gravity(SimObject *self, PyObject *args, PyObject *kw)
{
    static char *kwlist[] = {"mu", "radius", "j2", "use_j2", NULL};
    msd_gravity g;
    (void)msd_gravity_earth(&g);
    int use = 0;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "|dddp", kwlist, &g.mu, &g.radius, &g.j2, &use)) {
        return NULL;
    }
    g.use_j2 = use;
    /* the checks of the gravity part (mu, radius, j2), made on a probe point */
    const double probe[3] = {1.0, 2.0, 3.0};
    double a[3];
    CHECK(msd_gravity_acceleration(&g, probe, a), "set_gravity");
    if (!isfinite(g.j2)) {
        return raise_st(MSD_ERR_NONFINITE, "set_gravity");
    }
    self->grav = g;
    self->gravity_on = 1;
    sync_callback(self);
    Py_RETURN_NONE;
}

static PyObject *Sim_get_gravity(SimObject *self, void *c)
{
    (void)c;
    return Py_BuildValue("{s:d,s:d,s:d,s:O}", "mu", self->grav.mu, "radius", self->grav.radius,
                         "j2", self->grav.j2, "use_j2", self->grav.use_j2 ? Py_True : Py_False);
}

static PyObject *Sim_gravity_acceleration(SimObject *self, PyObject *arg)
{
    double r[3], a[3];
    if (get_vec(arg, "r", 3, r, 0) < 0) {
        return NULL;
    }
    CHECK(msd_gravity_acceleration(&self->grav, r, a), "gravity_acceleration");
    return arr1(3, a);
}

static PyObject *Sim_gravity_torque(SimObject *self, PyObject *Py_UNUSED(ignored))
{
    double t[3], r[3];
    CHECK(msd_gravity_torque_about_com(&self->grav, SIM_MODEL(self), &self->state, t, r),
          "gravity_torque");
    return Py_BuildValue("NN", arr1(3, t), arr1(3, r));
}

static PyObject *Sim_gravity_loads(SimObject *self, PyObject *Py_UNUSED(ignored))
{
    msd_loads l;
    (void)msd_loads_zero(&l);
    CHECK(msd_gravity_loads(&self->grav, SIM_MODEL(self), &self->state, &l), "gravity_loads");
    const int n = SIM_MODEL(self)->n;
    return make_dict("force", arr2(n + 1, 3, &l.force[0][0], 3), "moment",
                     arr2(n + 1, 3, &l.moment[0][0], 3), NULL);
}

/* ---- dynamics and diagnostics at the current state ---- */

static const msd_loads *use_loads(SimObject *self, int on)
{
    return on ? &self->loads : NULL;
}

static PyObject *rates_dict(const msd_model *m, const msd_rates *v)
{
    double V[MSD_MAX_DOF];
    memcpy(V, v->v_base, 3 * sizeof(double));
    memcpy(V + 3, v->w_base, 3 * sizeof(double));
    memcpy(V + 6, v->thetadot, (size_t)m->n * sizeof(double));
    return make_dict("v_base", arr1(3, v->v_base), "w_base", arr1(3, v->w_base), "thetadot",
                     arr1(m->n, v->thetadot), "wheel_rate", arr1(m->n_wheels, v->wheel_rate), "V",
                     arr1(6 + m->n, V), NULL);
}

static PyObject *Sim_rates(SimObject *self, PyObject *Py_UNUSED(ignored))
{
    msd_rates v;
    CHECK(msd_rates_get(SIM_MODEL(self), &self->state, &self->work, &v), "rates");
    return rates_dict(SIM_MODEL(self), &v);
}

static PyObject *Sim_derivatives(SimObject *self, PyObject *args, PyObject *kw)
{
    static char *kwlist[] = {"loads", NULL};
    int on = 1;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "|p", kwlist, &on)) {
        return NULL;
    }
    msd_state d;
    msd_status st = msd_derivatives(SIM_MODEL(self), &self->state, use_loads(self, on),
                                    &self->work, &d);
    if (st != MSD_OK) {
        return step_error(self, st, "derivatives");
    }
    return state_dict(SIM_MODEL(self), &d);
}

static PyObject *Sim_kinetic_energy(SimObject *self, PyObject *Py_UNUSED(ignored))
{
    double e;
    CHECK(msd_kinetic_energy(SIM_MODEL(self), &self->state, &self->work, &e), "kinetic_energy");
    return PyFloat_FromDouble(e);
}

static PyObject *Sim_momentum_inertial(SimObject *self, PyObject *Py_UNUSED(ignored))
{
    double p[3], h[3];
    CHECK(msd_momentum_inertial(SIM_MODEL(self), &self->state, p, h), "momentum_inertial");
    return Py_BuildValue("NN", arr1(3, p), arr1(3, h));
}

static PyObject *Sim_center_of_mass(SimObject *self, PyObject *Py_UNUSED(ignored))
{
    double r[3], v[3];
    CHECK(msd_center_of_mass(SIM_MODEL(self), &self->state, &self->work, r, v), "center_of_mass");
    return Py_BuildValue("NN", arr1(3, r), arr1(3, v));
}

static PyObject *Sim_axial_inertias(SimObject *self, PyObject *Py_UNUSED(ignored))
{
    double J[MSD_MAX_LINKS];
    CHECK(msd_axial_inertias(SIM_MODEL(self), &self->state, &self->work, J), "axial_inertias");
    return arr1(SIM_MODEL(self)->n, J);
}

static PyObject *Sim_mass_matrix(SimObject *self, PyObject *Py_UNUSED(ignored))
{
    double M[MSD_MAX_DOF * MSD_MAX_DOF];
    const int dof = 6 + SIM_MODEL(self)->n;
    CHECK(msd_mass_matrix(SIM_MODEL(self), &self->state, &self->work, M), "mass_matrix");
    return arr2(dof, dof, M, dof);
}

static PyObject *Sim_mass_matrix_condition(SimObject *self, PyObject *Py_UNUSED(ignored))
{
    double ks = 0.0, k = 0.0;
    CHECK(msd_mass_matrix_condition(SIM_MODEL(self), &self->state, &self->work, &ks, &k),
          "mass_matrix_condition");
    return make_dict("scaled", PyFloat_FromDouble(ks), "unscaled", PyFloat_FromDouble(k), NULL);
}

static PyObject *Sim_base_position(SimObject *self, PyObject *Py_UNUSED(ignored))
{
    double r[3];
    CHECK(msd_base_position(SIM_MODEL(self), &self->state, &self->work, r), "base_position");
    return arr1(3, r);
}

static PyObject *Sim_kinematics(SimObject *self, PyObject *Py_UNUSED(ignored))
{
    msd_kinematics k;
    CHECK(msd_kinematics_compute(SIM_MODEL(self), &self->state, &k), "kinematics");
    const int n = SIM_MODEL(self)->n;
    return make_dict("R", arr3(n + 1, 3, 3, &k.R[0].m[0][0]), "r", arr2(n + 1, 3, &k.r[0][0], 3),
                     "axis", arr2(n + 1, 3, &k.axis[0][0], 3), NULL);
}

static int body_point(PyObject *args, const char *fmt, int *body, double p[3], const double **pp)
{
    PyObject *o_p = Py_None;
    if (!PyArg_ParseTuple(args, fmt, body, &o_p)) {
        return -1;
    }
    *pp = NULL;
    if (o_p != Py_None) {
        if (get_vec(o_p, "point", 3, p, 0) < 0) {
            return -1;
        }
        *pp = p;
    }
    return 0;
}

static PyObject *Sim_point_pose(SimObject *self, PyObject *args)
{
    int body;
    double p[3], r[3], R[3][3];
    const double *pp;
    if (body_point(args, "i|O", &body, p, &pp) < 0) {
        return NULL;
    }
    CHECK(msd_point_pose(SIM_MODEL(self), &self->state, body, pp, r, R), "point_pose");
    return Py_BuildValue("NN", arr1(3, r), arr2(3, 3, &R[0][0], 3));
}

static PyObject *Sim_point_velocity(SimObject *self, PyObject *args)
{
    int body;
    double p[3], v[3], w[3];
    const double *pp;
    if (body_point(args, "i|O", &body, p, &pp) < 0) {
        return NULL;
    }
    CHECK(msd_point_velocity(SIM_MODEL(self), &self->state, body, pp, v, w), "point_velocity");
    return Py_BuildValue("NN", arr1(3, v), arr1(3, w));
}

static PyObject *Sim_point_jacobian(SimObject *self, PyObject *args)
{
    int body;
    double p[3], Jb[6][6], J[6][MSD_MAX_LINKS];
    const double *pp;
    if (body_point(args, "i|O", &body, p, &pp) < 0) {
        return NULL;
    }
    CHECK(msd_point_jacobian(SIM_MODEL(self), &self->state, body, pp, Jb, J), "point_jacobian");
    return Py_BuildValue("NN", arr2(6, 6, &Jb[0][0], 6),
                         arr2(6, SIM_MODEL(self)->n, &J[0][0], MSD_MAX_LINKS));
}

static PyObject *Sim_generalized_jacobian(SimObject *self, PyObject *args)
{
    int body;
    double p[3];
    const double *pp;
    msd_free_floating ff;
    if (body_point(args, "i|O", &body, p, &pp) < 0) {
        return NULL;
    }
    CHECK(msd_generalized_jacobian(SIM_MODEL(self), &self->state, body, pp, &ff),
          "generalized_jacobian");
    const int n = SIM_MODEL(self)->n;
    return make_dict("Jg", arr2(6, n, &ff.Jg[0][0], MSD_MAX_LINKS), "drift", arr1(6, ff.drift),
                     "base_map", arr2(6, n, &ff.base_map[0][0], MSD_MAX_LINKS), "base_drift",
                     arr1(6, ff.base_drift), NULL);
}

static PyObject *Sim_inverse_dynamics(SimObject *self, PyObject *args, PyObject *kw)
{
    static char *kwlist[] = {"accel", "loads", NULL};
    PyObject *o_a;
    int on = 1;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "O|p", kwlist, &o_a, &on)) {
        return NULL;
    }
    const int n = SIM_MODEL(self)->n;
    double V[MSD_MAX_DOF], q[MSD_MAX_DOF];
    if (get_vec(o_a, "accel", 6 + n, V, 0) < 0) {
        return NULL;
    }
    msd_rates a;
    memset(&a, 0, sizeof(a));
    memcpy(a.v_base, V, 3 * sizeof(double));
    memcpy(a.w_base, V + 3, 3 * sizeof(double));
    memcpy(a.thetadot, V + 6, (size_t)n * sizeof(double));
    CHECK(msd_inverse_dynamics(SIM_MODEL(self), &self->state, &a, use_loads(self, on), q),
          "inverse_dynamics");
    return arr1(6 + n, q);
}

static PyObject *Sim_inverse_dynamics_free_floating(SimObject *self, PyObject *args, PyObject *kw)
{
    static char *kwlist[] = {"thetaddot", "loads", NULL};
    PyObject *o_a;
    int on = 1;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "O|p", kwlist, &o_a, &on)) {
        return NULL;
    }
    const int n = SIM_MODEL(self)->n;
    double a[MSD_MAX_LINKS], base[6], u[MSD_MAX_LINKS];
    if (get_vec(o_a, "thetaddot", n, a, 0) < 0) {
        return NULL;
    }
    CHECK(msd_inverse_dynamics_free_floating(SIM_MODEL(self), &self->state, a,
                                             use_loads(self, on), base, u),
          "inverse_dynamics_free_floating");
    return Py_BuildValue("NN", arr1(6, base), arr1(n, u));
}

static PyObject *Sim_mass_matrix_derivative(SimObject *self, PyObject *args)
{
    int k;
    if (!PyArg_ParseTuple(args, "i", &k)) {
        return NULL;
    }
    double dM[MSD_MAX_DOF * MSD_MAX_DOF];
    const int dof = 6 + SIM_MODEL(self)->n;
    CHECK(msd_mass_matrix_derivative(SIM_MODEL(self), &self->state, k, dM),
          "mass_matrix_derivative");
    return arr2(dof, dof, dM, dof);
}

static PyObject *Sim_coriolis_matrix(SimObject *self, PyObject *Py_UNUSED(ignored))
{
    double C[MSD_MAX_DOF * MSD_MAX_DOF], Md[MSD_MAX_DOF * MSD_MAX_DOF];
    const int dof = 6 + SIM_MODEL(self)->n;
    CHECK(msd_coriolis_matrix(SIM_MODEL(self), &self->state, C, Md), "coriolis_matrix");
    return Py_BuildValue("NN", arr2(dof, dof, C, dof), arr2(dof, dof, Md, dof));
}

/* method='auto' | 'exact' | 'difference' (msd_linearize_method); -1 with ValueError */
static int linearize_method(const char *name, msd_linearize_method *out)
{
    static const char *names[3] = {"auto", "exact", "difference"};
    static const msd_linearize_method values[3] = {MSD_LINEARIZE_AUTO, MSD_LINEARIZE_EXACT,
                                                   MSD_LINEARIZE_DIFFERENCE};
    for (int i = 0; i < 3; ++i) {
        if (strcmp(name, names[i]) == 0) {
            *out = values[i];
            return 0;
        }
    }
    PyErr_Format(PyExc_ValueError, "method must be 'auto', 'exact' or 'difference', not '%.40s'",
                 name);
    return -1;
}

static PyObject *Sim_linearize(SimObject *self, PyObject *args, PyObject *kw)
{
    static char *kwlist[] = {"loads", "method", NULL};
    int on = 1;
    const char *how = "auto";
    msd_linearize_method method;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "|ps", kwlist, &on, &how) ||
        linearize_method(how, &method) != 0) {
        return NULL;
    }
    int nx, nu;
    CHECK(msd_linear_sizes(SIM_MODEL(self), &nx, &nu), "linearize");
    double *A = PyMem_Malloc(sizeof(double) * (size_t)(nx * nx + nx * nu + nx));
    if (A == NULL) {
        return PyErr_NoMemory();
    }
    double *B = A + nx * nx, *f = B + nx * nu;
    msd_status st =
        msd_linearize_by(SIM_MODEL(self), &self->state, use_loads(self, on), method, A, B, f);
    if (st != MSD_OK) {
        PyMem_Free(A);
        return step_error(self, st, "linearize");
    }
    PyObject *r = Py_BuildValue("NNN", arr2(nx, nx, A, nx), arr2(nx, nu, B, nu), arr1(nx, f));
    PyMem_Free(A);
    return r;
}

static PyObject *Sim_step_jacobians(SimObject *self, PyObject *args, PyObject *kw)
{
    static char *kwlist[] = {"dt", "loads", "method", NULL};
    double dt;
    int on = 1;
    const char *how = "auto";
    msd_linearize_method method;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "d|ps", kwlist, &dt, &on, &how) ||
        linearize_method(how, &method) != 0) {
        return NULL;
    }
    if (busy(self)) {
        return NULL;
    }
    int nx, nu;
    CHECK(msd_linear_sizes(SIM_MODEL(self), &nx, &nu), "step_jacobians");
    /* the workspace (about 270 KB) and the outputs, for this call */
    msd_step_jacobian_work *jw = PyMem_Malloc(sizeof(*jw));
    double *Phi = PyMem_Malloc(sizeof(double) * (size_t)(nx * nx + nx * nu + nx));
    if (jw == NULL || Phi == NULL) {
        PyMem_Free(jw);
        PyMem_Free(Phi);
        return PyErr_NoMemory();
    }
    double *Gamma = Phi + nx * nx, *x = Gamma + nx * nu;
    msd_state next;
    msd_status st = msd_step_jacobians(SIM_MODEL(self), &self->state, use_loads(self, on), dt,
                                       &self->opts, method, jw, Phi, Gamma, &next);
    PyMem_Free(jw);
    if (st != MSD_OK) {
        PyMem_Free(Phi);
        return step_error(self, st, "step_jacobians");
    }
    state_to_vec(SIM_MODEL(self), &next, x);
    PyObject *r = Py_BuildValue("NNN", arr2(nx, nx, Phi, nx), arr2(nx, nu, Gamma, nu),
                                arr1(nx, x));
    PyMem_Free(Phi);
    return r;
}

static PyObject *so_dict(const msd_second_order *so)
{
    const int f = so->f;
    return make_dict("f", PyLong_FromLong(f), "omega", arr1(3, so->omega), "M",
                     arr2(f, f, &so->M[0][0], MSD_SO_MAX), "D", arr2(f, f, &so->D[0][0], MSD_SO_MAX),
                     "G", arr2(f, f, &so->G[0][0], MSD_SO_MAX), "K",
                     arr2(f, f, &so->K[0][0], MSD_SO_MAX), "N", arr2(f, f, &so->N[0][0], MSD_SO_MAX),
                     "H", arr2(f, so->nu, &so->H[0][0], 6 + MSD_MAX_LINKS), "h0", arr1(f, so->h0),
                     NULL);
}

static PyObject *Sim_second_order(SimObject *self, PyObject *args, PyObject *kw)
{
    static char *kwlist[] = {"loads", NULL};
    int on = 1;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "|p", kwlist, &on)) {
        return NULL;
    }
    msd_second_order *so = PyMem_Malloc(sizeof(*so));
    if (so == NULL) {
        return PyErr_NoMemory();
    }
    msd_status st = msd_second_order_form(SIM_MODEL(self), &self->state, use_loads(self, on), so);
    if (st != MSD_OK) {
        PyMem_Free(so);
        return step_error(self, st, "second_order");
    }
    PyObject *d = so_dict(so);
    PyMem_Free(so);
    return d;
}

/* ---- module functions ---- */

static PyObject *complex_values(int n, const double *re, const double *im)
{
    npy_intp d[1] = {n};
    PyObject *a = PyArray_SimpleNew(1, d, NPY_CDOUBLE);
    if (a != NULL) {
        double *z = (double *)PyArray_DATA((PyArrayObject *)a);
        for (int i = 0; i < n; ++i) {
            z[2 * i] = re[i];
            z[2 * i + 1] = im[i];
        }
    }
    return a;
}

static PyObject *mod_eigenvalues(PyObject *mod, PyObject *arg)
{
    (void)mod;
    npy_intp any[2] = {-1, -1};
    PyArrayObject *a = as_array(arg, "A", NPY_DOUBLE, 2, any);
    if (a == NULL) {
        return NULL;
    }
    const npy_intp n = PyArray_DIMS(a)[0];
    if (n != PyArray_DIMS(a)[1] || n < 1 || n > MSD_EIG_MAX) {
        Py_DECREF(a);
        return raise_st(MSD_ERR_SIZE, "eigenvalues");
    }
    double re[MSD_EIG_MAX], im[MSD_EIG_MAX];
    msd_status st = msd_eigenvalues((const double *)PyArray_DATA(a), (int)n, (int)n, re, im);
    Py_DECREF(a);
    if (st != MSD_OK) {
        return raise_st(st, "eigenvalues");
    }
    return complex_values((int)n, re, im);
}

static PyObject *mod_singular_values(PyObject *mod, PyObject *arg)
{
    (void)mod;
    npy_intp any[2] = {-1, -1};
    PyArrayObject *a = as_array(arg, "A", NPY_DOUBLE, 2, any);
    if (a == NULL) {
        return NULL;
    }
    const npy_intp r = PyArray_DIMS(a)[0], c = PyArray_DIMS(a)[1];
    if (r < 1 || c < 1 || r > MSD_MAX_DOF || c > MSD_MAX_DOF) {
        Py_DECREF(a);
        return raise_st(MSD_ERR_SIZE, "singular_values");
    }
    double s[MSD_MAX_DOF];
    msd_status st = msd_singular_values((const double *)PyArray_DATA(a), (int)r, (int)c, (int)c, s);
    Py_DECREF(a);
    if (st != MSD_OK) {
        return raise_st(st, "singular_values");
    }
    return arr1(r < c ? r : c, s);
}

static PyObject *mod_second_order_eigenvalues(PyObject *mod, PyObject *args, PyObject *kw)
{
    (void)mod;
    static char *kwlist[] = {"M", "D", "G", "K", "N", NULL};
    PyObject *o[5];
    if (!PyArg_ParseTupleAndKeywords(args, kw, "OOOOO", kwlist, &o[0], &o[1], &o[2], &o[3],
                                     &o[4])) {
        return NULL;
    }
    npy_intp any[2] = {-1, -1};
    PyArrayObject *a = as_array(o[0], "M", NPY_DOUBLE, 2, any);
    if (a == NULL) {
        return NULL;
    }
    const npy_intp f = PyArray_DIMS(a)[0];
    Py_DECREF(a);
    if (f < 1 || f > MSD_SO_MAX) {
        return raise_st(MSD_ERR_SIZE, "second_order_eigenvalues");
    }
    msd_second_order *so = PyMem_Calloc(1, sizeof(*so));
    if (so == NULL) {
        return PyErr_NoMemory();
    }
    so->f = (int)f;
    so->nu = 0;
    double *mats[5] = {&so->M[0][0], &so->D[0][0], &so->G[0][0], &so->K[0][0], &so->N[0][0]};
    static const char *names[5] = {"M", "D", "G", "K", "N"};
    for (int i = 0; i < 5; ++i) {
        if (get_doubles(o[i], names[i], f, f, mats[i], MSD_SO_MAX, 0) < 0) {
            PyMem_Free(so);
            return NULL;
        }
    }
    double re[2 * MSD_SO_MAX], im[2 * MSD_SO_MAX];
    msd_status st = msd_second_order_eigenvalues(so, re, im);
    PyMem_Free(so);
    if (st != MSD_OK) {
        return raise_st(st, "second_order_eigenvalues");
    }
    return complex_values(2 * (int)f, re, im);
}

static PyObject *mod_status_name(PyObject *mod, PyObject *arg)
{
    (void)mod;
    long c = PyLong_AsLong(arg);
    if (c == -1 && PyErr_Occurred()) {
        return NULL;
    }
    return PyUnicode_FromString(msd_status_name(c < 0 || c > INT_MAX ? MSD_STATUS_COUNT
                                                                      : (msd_status)c));
}

/* ---- tables ---- */

#define M_NOARGS(name, doc) {#name, (PyCFunction)Sim_##name, METH_NOARGS, doc}
#define M_ARGS(name, doc) {#name, (PyCFunction)Sim_##name, METH_VARARGS, doc}
#define M_KW(name, doc) {#name, (PyCFunction)(void (*)(void))Sim_##name, METH_VARARGS | METH_KEYWORDS, doc}

static PyMethodDef Sim_methods[] = {
    M_KW(set_state,
         "set_state(*, r=None, q=None, theta=None, v_base=None, w_base=None, thetadot=None,\n"
         "          wheel_rate=None, t=None)\n\n"
         "msd_state_set: position of O_0 (inertial, m; default 0), attitude inertial <- base\n"
         "(scalar first, normalised; default identity), joint angles (n; rad, prismatic m;\n"
         "default 0), rates: v_base (inertial velocity of O_0, base frame, m/s), w_base (inertial\n"
         "angular velocity, base frame, rad/s), thetadot (n; rad/s or m/s), wheel_rate (wheel\n"
         "spin relative to the base, rad/s); default rest; t (s; default: the current time).\n"
         "The momenta are computed in the model's form."),
    M_NOARGS(get_state, "The state's fields as a dict of arrays (t, t_lo, form, P0, H0, Ha, r_inertial,\n"
                        "q_base, theta, hw): see the properties of the same names."),
    M_NOARGS(state_vector, "The integrated fields in msd_linearize's order x = [P0; H0; Ha;\n"
                           "r_inertial; q_base; theta; hw] (13 + 2 n + wheels)."),
    {"set_state_vector", (PyCFunction)Sim_set_state_vector, METH_O,
     "set_state_vector(x): the inverse of state_vector (the form and t are kept)."},
    M_NOARGS(copy, "An independent copy: same model object, state, loads, controller, gravity, "
                   "integrator."),
    M_NOARGS(zero_loads, "Zero the constant loads (force, moment, u, accel_inertial, u_wheel)."),
    M_ARGS(add_force, "add_force(body, point, force): a force (N) on body k (0 = base) at a point\n"
                      "(from O_k; None = O_k), both in body-k frame (msd_loads_add_force)."),
    M_ARGS(add_couple, "add_couple(body, couple): a free moment (N m) on body k, body-k frame."),
    M_KW(set_integrator,
         "set_integrator(method='rk4', adaptive=False, tol=0.0, max_substeps=0): msd_step's\n"
         "options; 'rk45' is Dormand-Prince, adaptive with tol in (0, 1) (msd.h)."),
    {"step", (PyCFunction)Sim_step, METH_O,
     "step(dt): advance the state by exactly dt (s) with msd_step, the constant loads, the\n"
     "controller (if control_on) and gravity (if gravity_on). Raises msd.Error; on error the\n"
     "state is untouched. sim.info: what the step did."},
    M_KW(run,
         "run(dt, steps, every=1, rates=True) -> dict of arrays\n\n"
         "steps calls of msd_step in C (as step(dt)), recording the initial state and every\n"
         "`every`-th step's end state: t (s), r_inertial (O_0 in the PAPER form, the centre of\n"
         "mass in the ORBIT form; inertial, m), q_base (inertial <- base), theta, P0, H0, Ha, hw;\n"
         "with rates=True also v_base, w_base (base frame), thetadot, wheel_rate (msd_rates_get)\n"
         "and u: the joint motor torque at the recorded state (the constant loads' u plus the\n"
         "controller's msd_control_torques; N m, prismatic N). A failing step raises msd.Error\n"
         "with .trajectory (the rows recorded so far); the state is the last good one.\n"
         "The steps run without the GIL: distinct Sims may run in threads at once (do not use\n"
         "this Sim, or change its Model, from another thread meanwhile). Ctrl-C stops it\n"
         "(KeyboardInterrupt) within 8192 steps, the state then where it was."),
    M_NOARGS(control_reset, "msd_control_init: every joint enabled, gains 0, no limits, holding\n"
                            "the current joint angles from the current time."),
    M_KW(control_gains, "control_gains(k_theta, k_w, joint=0): K_theta (1/s^2), K_w (1/s) of joint\n"
                        "k (1..n; 0 = all). Turns control_on."),
    M_KW(control_natural, "control_natural(wn, zeta, joint=0): K_theta = wn^2, K_w = 2 zeta wn\n"
                          "(wn rad/s). Turns control_on."),
    M_KW(control_limits, "control_limits(u_max=inf, rate_max=inf, accel_max=inf, joint=0): torque\n"
                         "N m (N), rate rad/s (m/s), acceleration rad/s^2 (m/s^2) limits."),
    M_KW(control_enable_joint, "control_enable_joint(joint, enabled=True)."),
    M_KW(control_set_point, "control_set_point(joint, theta, t=None, move=False): joint k goes to\n"
                            "theta (rad, prismatic m) from t (default now) by a step or a\n"
                            "trapezoidal move under rate_max and accel_max."),
    M_KW(control_set_points, "control_set_points(theta, t=None, move=False): every joint (n\n"
                             "values)."),
    M_KW(control_script, "control_script(times, theta, move=True): a scripted sequence: point i\n"
                         "takes effect at times[i] (strictly increasing) with set points\n"
                         "theta[i] (count x n); move a bool or one per point."),
    M_ARGS(control_reference, "control_reference(t=None) -> (theta_d, thetadot_d, thetaddot_d)."),
    M_ARGS(control_end_time, "control_end_time(joint=0) -> s: when joint k (0: all) is at rest on\n"
                             "its final set point."),
    M_NOARGS(control_torques, "The control torques at the current state and its rates (n; N m,\n"
                              "prismatic N), msd_control_torques."),
    M_KW(set_gravity, "set_gravity(mu=MSD_EARTH_MU, radius=MSD_EARTH_RADIUS, j2=MSD_EARTH_J2,\n"
                      "use_j2=False): central-body gravity (msd_gravity.h): point mass mu (m^3/s^2)\n"
                      "at the inertial origin, optional J2 about inertial z. Turns gravity_on."),
    {"gravity_acceleration", (PyCFunction)Sim_gravity_acceleration, METH_O,
     "gravity_acceleration(r) -> a: the acceleration (m/s^2) at an inertial point (m)."},
    M_NOARGS(gravity_torque, "(torque_base, r_cm_inertial): gravity-gradient torque on the system\n"
                             "about its centre of mass, base frame (N m), and the centre of mass."),
    M_NOARGS(gravity_loads, "dict force, moment (n+1, 3): the gravity loads of every body at the\n"
                            "state (body frames, about O_k)."),
    M_NOARGS(rates, "dict v_base, w_base (base frame), thetadot, wheel_rate and V = [v_0; w_0;\n"
                    "thetadot]: V = M^-1 p (msd_rates_get)."),
    M_KW(derivatives, "derivatives(loads=True) -> dict: the state derivative (fields as\n"
                      "get_state), with the sim's loads, controller and gravity (loads=False: none)."),
    M_NOARGS(kinetic_energy, "1/2 V^T M V, J."),
    M_NOARGS(momentum_inertial, "(p, h): total linear momentum (N s) and angular momentum about\n"
                                "the inertial origin (N m s), inertial components."),
    M_NOARGS(center_of_mass, "(r_cm, v_cm): system centre of mass from O_0 and its inertial\n"
                             "velocity, base frame (m, m/s)."),
    M_NOARGS(axial_inertias, "J^a_k (n): subtree axial inertias about each joint axis, kg m^2\n"
                             "(prismatic: subtree mass, kg)."),
    M_NOARGS(mass_matrix, "M (6+n, 6+n) at the state's joint angles, rows/columns in V's order."),
    M_NOARGS(mass_matrix_condition,
             "dict scaled, unscaled: the 1-norm condition numbers of D^-1/2 M D^-1/2 (D = diag M;\n"
             "unit-free: expect relative errors of about scaled * 1e-16 in the rates) and of M\n"
             "(SI units) at the state's joint angles (msd_mass_matrix_condition)."),
    M_NOARGS(base_position, "Inertial position of O_0 (m), in either form."),
    M_NOARGS(kinematics, "dict R (n+1, 3, 3) inertial <- body k, r (n+1, 3) O_k inertial (m), axis\n"
                         "(n+1, 3) joint axes inertial (row 0 unused)."),
    M_ARGS(point_pose, "point_pose(body, point=None) -> (r, R): inertial position of a point of\n"
                       "body k (from O_k, body frame; None = O_k) and R = inertial <- body k."),
    M_ARGS(point_velocity, "point_velocity(body, point=None) -> (v, w): inertial velocity of the\n"
                           "point and angular velocity of body k, inertial components."),
    M_ARGS(point_jacobian, "point_jacobian(body, point=None) -> (Jb (6, 6), J (6, n)):\n"
                           "[v_p; w_k] = Jb [v_0; w_0] + J thetadot, rows inertial\n"
                           "(msd_kinematics.h Eq. 1)."),
    M_ARGS(generalized_jacobian,
           "generalized_jacobian(body, point=None) -> dict Jg (6, n), drift (6), base_map (6, n),\n"
           "base_drift (6): [v_p; w_k] = Jg thetadot + drift with no external loads\n"
           "(msd_kinematics.h Eq. 2; Umetani-Yoshida)."),
    M_KW(inverse_dynamics, "inverse_dynamics(accel, loads=True) -> q (6+n): the generalised force\n"
                           "[F_0; G_0 (base frame, at/about O_0); u] giving accel = [dv_0/dt;\n"
                           "dw_0/dt; thetaddot], with the sim's loads added."),
    M_KW(inverse_dynamics_free_floating,
         "inverse_dynamics_free_floating(thetaddot, loads=True) -> (base_accel (6), u (n)): zero\n"
         "base wrench beyond the loads."),
    M_ARGS(mass_matrix_derivative, "mass_matrix_derivative(k) -> dM/dtheta_k (6+n, 6+n)."),
    M_NOARGS(coriolis_matrix, "(C, Mdot) (6+n, 6+n): msd_kinematics.h Eq. (3), C + C^T = Mdot."),
    M_KW(linearize, "linearize(loads=True, method='auto') -> (A (nx, nx), B (nx, nu), f (nx)):\n"
                    "df/dx, df/du of the state derivative (x: state_vector's order; u = [joint\n"
                    "torques (n); F_0 (3); G_0 (3); wheel torques]); the controller's feedback is\n"
                    "part of A. method: 'auto' (closed form, with a load callback's part: the\n"
                    "controller's and gravity's in closed form, both together differenced),\n"
                    "'exact' (closed form only, no callback), 'difference'."),
    M_KW(step_jacobians,
         "step_jacobians(dt, loads=True, method='auto') -> (Phi (nx, nx), Gamma (nx, nu),\n"
         "x_next (nx)): the derivatives of one step of dt with the sim's options (RK4 or\n"
         "fixed-step RK45; adaptive is refused) by the chain rule through its stages,\n"
         "dx_next/dx and dx_next/du (x, u and method as linearize), and the state vector the\n"
         "step gives, bit for bit. The sim is not stepped."),
    M_KW(second_order, "second_order(loads=True) -> dict f, omega, M, D, G, K, N (f x f), H, h0:\n"
                       "M y'' + (D + G) y' + (K + N) y = h0 + H u about the steady motion\n"
                       "(msd_second_order.h; y = [phi (3); dtheta (n)]; joint rates must be 0)."),
    {NULL, NULL, 0, NULL}};

#define SF(name, id, doc)                                                                          \
    {name, (getter)Sim_get_field, (setter)Sim_set_field, doc, (void *)(intptr_t)(id)}

static PyGetSetDef Sim_getset[] = {
    {"model", (getter)Sim_get_model, NULL, "the Model", NULL},
    {"t", (getter)Sim_get_t, (setter)Sim_set_t,
     "state time, s (setting it sets t_lo to 0)", NULL},
    {"t_lo", (getter)Sim_get_t_lo, NULL,
     "the clock's remainder, s: the time is t + t_lo exactly (msd.h, THE CLOCK)", NULL},
    {"form", (getter)Sim_get_form, (setter)Sim_set_form,
     "the state's form, 'paper' or 'orbit'; setting it converts (msd_state_convert)", NULL},
    SF("P0", F_P0, "total linear momentum, N s: base frame (PAPER), inertial (ORBIT)"),
    SF("H0", F_H0, "angular momentum, N m s: about O_0 base frame (PAPER), about the centre of\n"
                   "mass inertial (ORBIT); includes the wheels' momenta"),
    SF("Ha", F_HA, "joint momenta a_k . H_k (n; N m s, prismatic N s)"),
    SF("r_inertial", F_R, "O_0 (PAPER) or the centre of mass (ORBIT), inertial, m"),
    SF("q_base", F_Q, "attitude inertial <- base, scalar first"),
    SF("theta", F_THETA, "joint angles (n), rad (prismatic m)"),
    SF("hw", F_HW, "wheel axial momenta, N m s"),
    SF("force", L_FORCE, "constant loads: force on body k (n+1, 3), body-k frame, N"),
    SF("moment", L_MOMENT, "constant loads: moment on body k about O_k (n+1, 3), body frame, N m"),
    SF("u", L_U, "constant loads: joint motor torques (n), N m (prismatic N)"),
    SF("accel_inertial", L_ACCEL, "constant loads: uniform acceleration field, inertial, m/s^2"),
    SF("u_wheel", L_UWHEEL, "constant loads: wheel motor torques, N m"),
    {"control_on", (getter)Sim_get_flag, (setter)Sim_set_flag,
     "whether the joint controller's callback acts (set by the control_* setters)", NULL},
    {"gravity_on", (getter)Sim_get_flag, (setter)Sim_set_flag,
     "whether the gravity callback acts (set by set_gravity)", (void *)1},
    {"gravity", (getter)Sim_get_gravity, NULL, "the gravity set-up (dict)", NULL},
    {"info", (getter)Sim_get_info, NULL, "msd_step_info of the last step (dict)", NULL},
    {"control_last", (getter)Sim_get_control_last, NULL,
     "the controller's record of its last evaluation (u, theta_d, ..., flags)", NULL},
    {NULL, NULL, NULL, NULL, NULL}};

PyDoc_STRVAR(Sim_doc,
"Sim(model, r=None, q=None, theta=None, v_base=None, w_base=None, thetadot=None,\n"
"    wheel_rate=None, t=0.0)\n\n"
"One state of a model with its constant loads, joint controller (msd_control.h; off until a\n"
"control_* setter is called), gravity (msd_gravity.h; off until set_gravity), integrator\n"
"options and workspace. The initial state is set_state's (msd_state_set). State and load\n"
"fields are properties holding copies as arrays (assign arrays of the same shape).");

static PyTypeObject SimType = {
    PyVarObject_HEAD_INIT(NULL, 0).tp_name = "msd.Sim",
    .tp_basicsize = sizeof(SimObject),
    .tp_dealloc = (destructor)Sim_dealloc,
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_doc = Sim_doc,
    .tp_methods = Sim_methods,
    .tp_getset = Sim_getset,
    .tp_new = Sim_new,
};

static PyMethodDef module_methods[] = {
    {"eigenvalues", (PyCFunction)mod_eigenvalues, METH_O,
     "eigenvalues(A) -> complex array: eigenvalues of a real square matrix (msd_eigenvalues;\n"
     "order: increasing modulus, then real part; a pair with +imag first)."},
    {"singular_values", (PyCFunction)mod_singular_values, METH_O,
     "singular_values(A) -> descending singular values (msd_singular_values)."},
    {"second_order_eigenvalues", (PyCFunction)(void (*)(void))mod_second_order_eigenvalues,
     METH_VARARGS | METH_KEYWORDS,
     "second_order_eigenvalues(M, D, G, K, N) -> 2 f complex: eigenvalues of\n"
     "[0 I; -M^-1 (K + N), -M^-1 (D + G)] (msd_second_order_eigenvalues)."},
    {"status_name", (PyCFunction)mod_status_name, METH_O,
     "status_name(code) -> the msd_status enum name."},
    {NULL, NULL, 0, NULL}};

static struct PyModuleDef moduledef = {PyModuleDef_HEAD_INIT, "_msd",
                                       "C extension of the msd package (see msd).", -1,
                                       module_methods, NULL, NULL, NULL, NULL};

PyMODINIT_FUNC PyInit__msd(void)
{
    import_array();
    if (!MSD_CAPACITY_OK() || !MSD_URDF_CAPACITY_OK()) {
        PyErr_SetString(PyExc_ImportError, "msd: the library's capacities differ from the headers'");
        return NULL;
    }
    if (PyType_Ready(&ModelType) < 0 || PyType_Ready(&SimType) < 0) {
        return NULL;
    }
    PyObject *m = PyModule_Create(&moduledef);
    if (m == NULL) {
        return NULL;
    }
    MsdError = PyErr_NewExceptionWithDoc(
        "msd.Error",
        "A status other than MSD_OK from the msd library: .status (the enum name, e.g.\n"
        "'MSD_ERR_DT'), .code (int), .function, .line (URDF line or None), .body (the body a\n"
        "model build failed on, or None); str(e) is the library's one-line message.",
        NULL, NULL);
    if (MsdError == NULL || PyModule_AddObjectRef(m, "Error", MsdError) < 0 ||
        PyModule_AddObjectRef(m, "Model", (PyObject *)&ModelType) < 0 ||
        PyModule_AddObjectRef(m, "Sim", (PyObject *)&SimType) < 0 ||
        PyModule_AddIntConstant(m, "MAX_LINKS", MSD_MAX_LINKS) < 0 ||
        PyModule_AddIntConstant(m, "MAX_WHEELS", MSD_MAX_WHEELS) < 0 ||
        PyModule_AddIntConstant(m, "CONTROL_MAX_POINTS", MSD_CONTROL_MAX_POINTS) < 0 ||
        PyModule_AddIntConstant(m, "REVOLUTE", MSD_JOINT_REVOLUTE) < 0 ||
        PyModule_AddIntConstant(m, "PRISMATIC", MSD_JOINT_PRISMATIC) < 0 ||
        PyModule_AddObject(m, "EARTH_MU", PyFloat_FromDouble(MSD_EARTH_MU)) < 0 ||
        PyModule_AddObject(m, "EARTH_RADIUS", PyFloat_FromDouble(MSD_EARTH_RADIUS)) < 0 ||
        PyModule_AddObject(m, "EARTH_J2", PyFloat_FromDouble(MSD_EARTH_J2)) < 0) {
        Py_DECREF(m);
        return NULL;
    }
    return m;
}
