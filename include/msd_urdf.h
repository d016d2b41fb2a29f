/*
 * msd_urdf.h - URDF import and export for msd (optional; include after or instead of msd.h).
 *
 * This header is the manual of the URDF part. Conventions are those of msd.h (SI units,
 * quaternions scalar first, "parent <- child").
 *
 * WHAT IS READ
 *  - <robot> with <link> and <joint> children; every other element (visual, collision,
 *    material, gazebo, transmission, limit, safety_controller, calibration, ...) is skipped,
 *    and so are unknown attributes.
 *  - <link name> with an optional <inertial>: <origin xyz rpy> (centre of mass and the
 *    orientation of the inertial frame, default 0), <mass value>, <inertia ixx ixy ixz iyy iyz
 *    izz> (about the centre of mass, inertial-frame axes). msd_body gets mass, com = xyz and
 *    the link-frame inertia R I R^T, R = R(rpy).
 *  - rpy is fixed-axis roll, pitch, yaw: R = Rz(yaw) Ry(pitch) Rx(roll).
 *  - <joint name type> with <parent link>, <child link>, <origin xyz rpy> (default 0) and
 *    <axis xyz> (default 1 0 0, in the child frame), <dynamics damping>:
 *      revolute, continuous -> one msd_link: b = xyz, q = R(rpy) as a quaternion (parent <-
 *        child), axis, damper_c = damping. Limits are ignored (msd joints are unlimited).
 *        A negative damping is MSD_ERR_PARSE: URDF's damping is a physical (dissipating)
 *        value, although msd_model_build takes any finite damper_c.
 *      fixed -> the child link is merged exactly into its parent (mass sum, combined centre
 *        of mass, combined inertia about it by the parallel-axis theorem, all in the parent's
 *        frame); its children are re-attached to the parent with composed origins. Names of
 *        fixed joints and merged links are dropped.
 *      prismatic, floating, planar -> MSD_ERR_UNSUPPORTED. <mimic> -> MSD_ERR_UNSUPPORTED.
 *  - The link that is no joint's child is the base (body 0); after merging, the moving joints
 *    must form one serial chain from it. Link names go to msd_body.name, joint names to
 *    msd_link.joint_name.
 *  - A link without <inertial> (or with mass 0, whose inertia must then be zero) is massless.
 *    A massless link is accepted only when fixed joints merge it into a body with mass
 *    (world, base_footprint, tool0, sensor frames); otherwise MSD_ERR_MISSING (no <inertial>)
 *    or MSD_ERR_MASS (mass 0). Each link's inertia is checked on its own before merging.
 *
 * MSD EXTENSIONS (attributes other URDF tools ignore; written by msd_urdf_write_*)
 *  - <origin ... msd_quat="w x y z"/> on a joint: the exact rotation parent <- child. When
 *    present it is used instead of rpy (rpy cannot carry a quaternion bit for bit); if rpy is
 *    present too, both must describe the same rotation within 1e-6 rad (MSD_ERR_PARSE
 *    otherwise, which catches an rpy edited by hand next to a stale msd_quat). It must be
 *    within 1e-6 of unit norm (MSD_ERR_QUATERNION).
 *  - <dynamics damping="c" msd_spring_k="k" msd_spring_theta0="t0"/>: joint spring
 *    (N m/rad) and its neutral angle (rad); default 0. As in msd_model_build, any finite k is
 *    accepted, a negative one too (a destabilising spring). Friction is ignored (not read).
 *  - <inertia ... msd_iyx msd_izx msd_izy/>: lower-triangle entries, only when they differ
 *    from ixy, ixz, iyz in the last bit (msd accepts a 1e-9 relative asymmetry).
 *  - <link msd_name="..."> and <joint msd_name="...">: the name msd keeps, when the URDF name
 *    had to differ (the model's name is empty, duplicated, or begins with "_msd_").
 *
 * XML: a strict subset: elements, attributes in '' or "", self-closing tags, comments, the
 * <?xml?> declaration and other processing instructions, CDATA sections (skipped), the
 * references &lt; &gt; &amp; &quot; &apos; &#N; &#xH;. A UTF-8 byte-order mark is skipped.
 * <!DOCTYPE> is MSD_ERR_UNSUPPORTED; anything malformed is MSD_ERR_PARSE.
 * Numbers are decimal ([+-]digits[.digits][e[+-]digits]); inf, nan and hex floats are
 * MSD_ERR_PARSE, and so are a number that overflows (1e999) and nonzero digits that underflow
 * to zero (1e-400); a subnormal result (1e-310) is accepted, as the writer writes one exactly.
 * Numbers are read and written in the C locale's format whatever the program's locale.
 *
 * ERRORS: every function returns an msd_status and leaves the caller's model untouched unless
 * it returns MSD_OK. The loaders also fill an msd_urdf_error (optional) with a one-line
 * message "file.urdf:12: joint 'elbow': type 'prismatic' not supported yet" (for a string:
 * "line 12: ..."; without a line, only for NULL arguments, input too large or a file that
 * cannot be read: "file.urdf: ..."). Lines end with LF, CR LF or a lone CR, each counted
 * once. The line is that of the attribute at fault (of the number at fault in a value spread
 * over lines; of the byte at fault for malformed XML); for a missing attribute or child, a
 * repeated element, or what is checked once the model is assembled (inertia, axis, topology,
 * sums that overflow), that of the element's tag; for a model without any <link>, that of
 * <robot>.
 *
 * THE LIBRARY RULES HOLD: no heap, no global mutable state, no recursion. The loaders work
 * in a caller-allocated msd_urdf_parser (about 0.3 MB with the defaults; put it in static
 * storage); msd_urdf_write_string uses about 13 KB of stack, msd_urdf_write_file about 22 KB.
 * The two *_file functions use C stdio (the writer also POSIX open/fsync/rename), and fopen
 * itself allocates inside libc (glibc: the FILE and its buffer); where no heap may be used at
 * all, read or write the file yourself and use the *_string functions, which make no heap
 * call.
 */
#ifndef MSD_URDF_H
#define MSD_URDF_H

#include "msd.h"

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Capacities of msd_urdf_parser. Override with -D when building the library AND its users
 * (MSD_URDF_CAPACITY_OK() checks that they agree). */
/* Largest input, bytes (file or string). */
#ifndef MSD_URDF_MAX_BYTES
#define MSD_URDF_MAX_BYTES (256 * 1024)
#endif
/* Largest number of <link> elements, and of <joint> elements, before fixed-joint merging. */
#ifndef MSD_URDF_MAX_ELEMENTS
#if MSD_MAX_LINKS + 1 > 64
#define MSD_URDF_MAX_ELEMENTS (MSD_MAX_LINKS + 1)
#else
#define MSD_URDF_MAX_ELEMENTS 64
#endif
#endif
/* Deepest element nesting, and most attributes on one element. */
#ifndef MSD_URDF_MAX_DEPTH
#define MSD_URDF_MAX_DEPTH 32
#endif
#ifndef MSD_URDF_MAX_ATTRS
#define MSD_URDF_MAX_ATTRS 32
#endif
#if MSD_URDF_MAX_BYTES < 1 || MSD_URDF_MAX_ELEMENTS < 1 || MSD_URDF_MAX_DEPTH < 2 ||        \
    MSD_URDF_MAX_ATTRS < 10
#error "msd_urdf.h: capacity too small"
#endif
/* Size of msd_urdf_error.message, NUL included (298 bytes): it holds the longest message
 * whole, "<path>:<line>: <text>" with the path shown in at most 63 bytes (a longer one as
 * "..." and its last bytes), a line of at most 10 digits, and a text of at most three names
 * of MSD_NAME_MAX - 1 bytes and 80 bytes more. A piece of the input quoted in a message is
 * cut to 40 bytes and then ends with "...". */
#define MSD_URDF_MESSAGE_MAX (63 + 1 + 10 + 2 + 3 * (MSD_NAME_MAX - 1) + 80 + 1)
/* Longest path accepted by msd_urdf_write_file, NUL and the ".tmp" suffix included. */
#define MSD_URDF_PATH_MAX 4096

/* What went wrong while loading. */
typedef struct msd_urdf_error {
    msd_status status;                   /* MSD_OK on success */
    int line;                            /* 1-based line of the input at fault; 0 if none */
    char message[MSD_URDF_MESSAGE_MAX];  /* one line, NUL-terminated; "" on success */
} msd_urdf_error;

/* ---- the loaders' workspace ----
 *
 * msd_urdf_parser: allocate one (about 0.3 MB with the defaults: static storage), pass it to
 * the loaders, read nothing in it; one per thread; it holds nothing between calls. Its layout
 * is in msd_urdf_storage.h (storage, not API: it may change in any release). The one field
 * of use is
 *     char text[MSD_URDF_MAX_BYTES];
 * where msd_urdf_load_file reads the file, and where you may put the text you then give to
 * msd_urdf_load_string (the only place in the parser an argument may lie). */
#include "msd_urdf_storage.h"

/* MSD_OK when parser_size is sizeof(msd_urdf_parser) as the library was compiled (same
 * capacities), MSD_ERR_CAPACITY otherwise. */
msd_status msd_urdf_check_sizes(size_t parser_size);
#define MSD_URDF_CAPACITY_OK() (msd_urdf_check_sizes(sizeof(msd_urdf_parser)) == MSD_OK)

/* ---- loading ---- */

/* Build *model from the URDF text xml[0..len) (no NUL needed; len <= MSD_URDF_MAX_BYTES,
 * else MSD_ERR_CAPACITY). err may be NULL. The model is built with msd_model_build, so its
 * checks apply; an unphysical inertia is reported at the line of its link's <inertia>.
 * The parser is the call's workspace (msd.h, ALIASING): the model, err and the text may not
 * lie in *p, except that the text may lie in p->text; else MSD_ERR_ALIAS (in err too, unless
 * err is the argument in *p). */
msd_status msd_urdf_load_string(msd_urdf_parser *p, const char *xml, size_t len,
                                msd_model *model, msd_urdf_error *err);

/* As msd_urdf_load_string, reading the file at path into p->text (path may lie in p->text,
 * nowhere else in *p). Cannot open or read: MSD_ERR_IO; larger than MSD_URDF_MAX_BYTES:
 * MSD_ERR_CAPACITY. Messages start with the path; one longer than 63 bytes is shown as "..."
 * and at most its last 60 bytes (from the start of a UTF-8 character). */
msd_status msd_urdf_load_file(msd_urdf_parser *p, const char *path, msd_model *model,
                              msd_urdf_error *err);

/* ---- writing ---- */

/* Write model as URDF text into buf (size bytes, NUL included) and set *written (may be
 * NULL) to its length without the NUL. The text loads back to a bit-identical model
 * (%.17g numbers, msd_quat, the extensions above). robot_name may be NULL ("msd"). Pass
 * buf = NULL and size = 0 to get the length only. Too small a buffer: MSD_ERR_CAPACITY, buf
 * untouched. A model not built by msd_model_build: MSD_ERR_MODEL; a negative damper_c, which
 * the reader would refuse: MSD_ERR_UNSUPPORTED. Link names: the model's;
 * an empty, duplicated or "_msd_"-prefixed name is replaced by "base", "link<k>" or
 * "joint<k>" (or "_msd_link<k>", "_msd_joint<k>" if taken) and kept in msd_name. buf may not
 * overlap the model or robot_name, which it is written from: MSD_ERR_ALIAS. */
msd_status msd_urdf_write_string(const msd_model *model, const char *robot_name, char *buf,
                                 size_t size, size_t *written);

/* As msd_urdf_write_string, to the file at path ("-" is a file named "-", not the standard
 * output). What is at path is never destroyed. On POSIX systems: symbolic links are followed
 * (at most 40; the links stay, their final target is written); a regular file, or a new one,
 * is written to "<target>.tmp" in its directory, fsync()ed and renamed over the target when
 * complete (an existing file keeps its permission bits), so it holds the old or the whole
 * new text, never a part; a character or block device or a FIFO is written in place; a
 * directory or a socket is MSD_ERR_IO. Elsewhere: always "<path>.tmp" and rename, without
 * fsync. Failure: MSD_ERR_IO (also when a write, fflush or fclose fails: a full device is an
 * error), the .tmp file removed and the target untouched; a path longer than
 * MSD_URDF_PATH_MAX - 5, before or after resolving links: MSD_ERR_CAPACITY. Uses about 22 KB
 * of stack (gcc -O2: its 9 KB frame, with out_file.h's two path buffers, above the 13 KB
 * of the exact-rotation search). */
msd_status msd_urdf_write_file(const msd_model *model, const char *robot_name, const char *path);

#ifdef __cplusplus
}
#endif
#endif /* MSD_URDF_H */
