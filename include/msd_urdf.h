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
 *      revolute, continuous -> one msd_link (type MSD_JOINT_REVOLUTE): b = xyz, q = R(rpy) as
 *        a quaternion (parent <- child), axis, damper_c = damping (N m s/rad).
 *      prismatic -> one msd_link of type MSD_JOINT_PRISMATIC, read as a revolute joint is:
 *        b, q, axis (the slide direction, child frame), damper_c = damping (N s/m).
 *        For both: <limit> is ignored (msd joints are unlimited), and so is friction. A
 *        negative damping is MSD_ERR_PARSE: URDF's damping is a physical (dissipating)
 *        value, although msd_model_build takes any finite damper_c.
 *      fixed -> the child link is merged exactly into its parent (mass sum, combined centre
 *        of mass, combined inertia about it by the parallel-axis theorem, all in the parent's
 *        frame); its children are re-attached to the parent with composed origins. Names of
 *        fixed joints and merged links are dropped.
 *      floating, planar -> MSD_ERR_UNSUPPORTED.
 *  - <mimic joint="..."> (multiplier and offset are not read): on a fixed joint it is
 *    ignored (it moves nothing); on a moving joint (a gripper's second finger) the joint loads
 *    as an independent joint, as MuJoCo's and Pinocchio's importers treat it, and the load
 *    gives a warning naming both joints (msd_urdf_warning below), or MSD_ERR_UNSUPPORTED with
 *    msd_urdf_options.mimic_error. The joint it names must exist (MSD_ERR_MISSING) and not be
 *    itself (MSD_ERR_PARSE).
 *  - The links and joints must form one tree (MSD_ERR_TOPOLOGY otherwise: a cycle, a link
 *    that is the child of two joints, a parent or child link that does not exist, two root
 *    links): the link that is no joint's child is the root, the free-flying base (body 0).
 *    After merging, every moving joint is one msd_link, and the model is built with
 *    msd_model_build_tree, its parent body being the body of the joint's parent link.
 *  - LINK ORDER: links 1..n are the moving joints in the order of their <joint> elements in
 *    the file when that order lists every joint after the joint that moves its parent body
 *    (so a file written by msd_urdf_write_* loads in its model's order, and a serial chain in
 *    its only order); otherwise the same order with every joint moved after the joint of its
 *    parent body: repeatedly, the first joint of the file not yet taken whose parent body is
 *    in place. Deterministic; model->parent gives the tree.
 *    Link names go to msd_body.name, joint names to msd_link.joint_name.
 *  - Mass: a link without <inertial>, or with mass 0 (whose inertia must then be zero), is
 *    massless. Each body (a link and the links fixed to it) is checked as merged: a point mass
 *    or a small body on a fixed sensor frame is fine when the merged body is physical
 *    (MSD_ERR_INERTIA at its <inertia> otherwise). A massless body is
 *      the root: refused (MSD_ERR_MISSING without any <inertial>, MSD_ERR_MASS with mass 0),
 *        with a message that says why: msd's base is free-flying, and a massless "world" or
 *        "base_link" root is the convention of fixed-base URDFs; give the root link mass
 *        properties (the spacecraft's or the mount's), or remove the massless root and its
 *        joint;
 *      a moving link: allowed when links beyond it carry mass (the inner frames of a gimbal
 *        or a universal joint: a zero body, com kept, msd.h); one whose subtree has no mass
 *        (a gripper finger without <inertial>) is refused, as MuJoCo refuses it, naming the
 *        link and its joint. A mass matrix then singular at zero joint angles (joints on one
 *        line through massless frames) is MSD_ERR_SINGULAR at the joint of the smallest
 *        prefix of the links that is singular.
 *
 * MSD EXTENSIONS (attributes other URDF tools ignore; written by msd_urdf_write_*)
 *  - <origin ... msd_quat="w x y z"/> on a joint: the exact rotation parent <- child. When
 *    present it is used instead of rpy (rpy cannot carry a quaternion bit for bit); if rpy is
 *    present too, both must describe the same rotation within 1e-6 rad (MSD_ERR_PARSE
 *    otherwise, which catches an rpy edited by hand next to a stale msd_quat). It must be
 *    within 1e-6 of unit norm (MSD_ERR_QUATERNION).
 *  - <dynamics damping="c" msd_spring_k="k" msd_spring_theta0="t0"/>: joint spring
 *    (N m/rad; prismatic N/m) and its neutral angle (rad; prismatic: displacement, m);
 *    default 0. As in msd_model_build, any finite k is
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
 * message "file.urdf:12: joint 'elbow': type 'floating' not supported yet" (for a string:
 * "line 12: ..."; without a line, only for NULL arguments, an option out of range, input too
 * large or a file that cannot be read: "file.urdf: ..."). Lines end with LF, CR LF or a lone CR, each counted
 * once. The line is that of the attribute at fault (of the number at fault in a value spread
 * over lines; of the byte at fault for malformed XML); for a missing attribute or child, a
 * repeated element, or what is checked once the model is assembled (inertia, axis, topology,
 * sums that overflow), that of the element's tag; for a model without any <link>, that of
 * <robot>.
 *
 * WARNINGS: what loads but is not what the file says (a <mimic> on a moving joint) is a
 * warning: a one-line message of the same form, kept in the parser with the load's options
 * until its next load (msd_urdf_warning_count, msd_urdf_warning).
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

/* Most warnings a load keeps (later ones are counted, not kept). */
#define MSD_URDF_MAX_WARNINGS 8

/* Options of a load (msd_urdf_load_string_opt, _file_opt). Zero-initialise, then set: all
 * zeros are the defaults, which msd_urdf_load_string and _file use. */
typedef struct msd_urdf_options {
    int mimic_error; /* 0: a <mimic> on a moving joint is a warning, the joint independent;
                        1: it is MSD_ERR_UNSUPPORTED at the <mimic>; other values MSD_ERR_OPTION */
} msd_urdf_options;

/* What went wrong while loading. */
typedef struct msd_urdf_error {
    msd_status status;                   /* MSD_OK on success */
    int line;                            /* 1-based line of the input at fault; 0 if none */
    char message[MSD_URDF_MESSAGE_MAX];  /* one line, NUL-terminated; "" on success */
} msd_urdf_error;

/* ---- the loaders' workspace ----
 *
 * msd_urdf_parser: allocate one (about 0.3 MB with the defaults: static storage), pass it to
 * the loaders, read nothing in it; one per thread; between calls it holds only the warnings of
 * the last load (msd_urdf_warning). Its layout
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
 * else MSD_ERR_CAPACITY). err may be NULL. The model is built with msd_model_build_tree, so
 * its checks apply; an unphysical inertia is reported at the line of its link's <inertia>.
 * Loads with the default msd_urdf_options (msd_urdf_load_string_opt chooses them); the
 * warnings of the load: msd_urdf_warning_count(p), msd_urdf_warning(p, i).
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

/* As msd_urdf_load_string and msd_urdf_load_file with options (opt may be NULL: the defaults;
 * it may not lie in *p: MSD_ERR_ALIAS). An option out of range: MSD_ERR_OPTION, reported in
 * err without a line. */
msd_status msd_urdf_load_string_opt(msd_urdf_parser *p, const char *xml, size_t len,
                                    const msd_urdf_options *opt, msd_model *model,
                                    msd_urdf_error *err);
msd_status msd_urdf_load_file_opt(msd_urdf_parser *p, const char *path,
                                  const msd_urdf_options *opt, msd_model *model,
                                  msd_urdf_error *err);

/* ---- warnings of the last load ---- */

/* The number of warnings of the last load made with p (also of a failed one, up to its
 * error; also those beyond MSD_URDF_MAX_WARNINGS, which are not kept); 0 for p NULL. A load
 * refused for its arguments (MSD_ERR_NULL, MSD_ERR_ALIAS) leaves those of the load before.
 * Cannot fail. */
int msd_urdf_warning_count(const msd_urdf_parser *p);
/* Warning i (0-based, in the order of the file) of the last load, a one-line NUL-terminated
 * message as the errors' ("file.urdf:57: joint 'right_finger_joint' mimics joint
 * 'left_finger_joint': loaded as an independent joint"), inside *p and valid until its next
 * load; NULL when p is NULL or i is not below both the count and MSD_URDF_MAX_WARNINGS.
 * Cannot fail. */
const char *msd_urdf_warning(const msd_urdf_parser *p, int i);

/* ---- writing ---- */

/* Write model as URDF text into buf (size bytes, NUL included) and set *written (may be
 * NULL) to its length without the NUL. The text loads back to a bit-identical model
 * (%.17g numbers, msd_quat, the extensions above): base, links, joint types and the tree.
 * Joints are written in the model's order, each before its child link, with its parent
 * link the body model->parent[k] (so the reader's LINK ORDER is the model's); a revolute
 * joint as "continuous", a prismatic one as "prismatic" with a <limit> of +-1e9 for tools
 * that require one (the reader ignores it); a zero body (a gimbal's inner frame) as an
 * <inertial> of mass 0, its com kept. robot_name may be NULL ("msd"). Pass
 * buf = NULL and size = 0 to get the length only. Too small a buffer: MSD_ERR_CAPACITY, buf
 * untouched. A model not built by msd_model_build(_tree): MSD_ERR_MODEL; a negative
 * damper_c, which the reader would refuse: MSD_ERR_UNSUPPORTED. Link names: the model's;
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
