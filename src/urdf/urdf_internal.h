/* urdf_internal.h - what the rooms of the URDF part (src/urdf/) share. Not installed.
 *
 * The rooms, in the order a load runs through them:
 *   load.c       the loaders (msd_urdf_load_string / _file): arguments, file, workspace
 *   xml.c        the XML lexer: tags, attributes as byte ranges, references, line counting
 *   attribute.c  typed attribute values of the current tag: names, numbers, once-only elements
 *   number.c     decimal numbers in the C locale's syntax whatever the program's locale
 *   reader.c     URDF elements -> link and joint records (msd_urdf_link_rec, _joint_rec)
 *   chain.c      records -> tree -> links in parents-first order -> msd_model_build_tree
 *   merge.c      fixed-joint merging: link poses in their body's frame, merged mass properties
 *   rpy.c        URDF rpy <-> quaternions, inertia rotation
 *   message.c    the error record and the warnings: one-line messages "<file>:<line>: <text>"
 *   writer.c     msd_model -> URDF text (msd_urdf_write_string / _file, via src/out_file.c)
 * Every load works in the caller's msd_urdf_parser (include/msd_urdf_storage.h): no heap, no
 * recursion, no state between calls. The names below are private to src/urdf/. */
#ifndef MSD_URDF_INTERNAL_H
#define MSD_URDF_INTERNAL_H

#include "msd_urdf.h"
#include "msd_internal.h"

#include <stddef.h>

#define QUAT_UNIT_TOL 1e-6 /* msd_quat within this of unit norm (as msd_model_build requires) */
#define QUAT_RPY_TOL 1e-6  /* largest rotation between msd_quat and rpy, rad */
#define NUMBER_MAX 128     /* longest number token, bytes */
#define VALUE_MAX 512      /* longest decoded numeric attribute value, bytes */
#define SHOWN_MAX 40       /* longest piece of input quoted in a message, bytes */
#define LABEL_MAX 63       /* longest path in a message; a longer one: "..." and its end */
/* The longest text after "<label>:<line>: " (three names, 80 bytes of words and numbers:
 * "link ... is the child of two joints ..."); every message must fit MSD_URDF_MESSAGE_MAX whole. */
#define TEXT_MAX (3 * (MSD_NAME_MAX - 1) + 80)

/* msd_urdf_joint_rec.type */
enum { JOINT_REVOLUTE = 1, JOINT_FIXED = 2, JOINT_PRISMATIC = 3 };
/* What an open element is (msd_urdf_open_rec.kind): it decides how its children are read. */
enum { EL_NONE = 0, EL_ROBOT, EL_LINK, EL_INERTIAL, EL_JOINT, EL_LEAF, EL_SKIP };
/* What msd_urdf_next_token found. */
enum { TOKEN_OPEN, TOKEN_CLOSE, TOKEN_END };
/* What msd_urdf_parse_number found. */
enum { NUM_OK, NUM_MALFORMED, NUM_LONG, NUM_OVERFLOW, NUM_UNDERFLOW };

#if defined(__GNUC__) || defined(__clang__)
#define MSD_PRINTF(f, a) __attribute__((format(printf, f, a)))
#else
#define MSD_PRINTF(f, a)
#endif

/* ---- message.c ---- */

/* Record the first error of a load in p->err (later ones are ignored); returns s. line 0: no
 * line in the message. */
msd_status msd_urdf_fail(msd_urdf_parser *p, msd_status s, int line, const char *fmt, ...)
    MSD_PRINTF(4, 5);
/* Record a warning of the load as "<label>:<line>: <text>" (the first MSD_URDF_MAX_WARNINGS
 * kept, every one counted). */
void msd_urdf_warn(msd_urdf_parser *p, int line, const char *fmt, ...) MSD_PRINTF(3, 4);
/* p->label: path as shown in messages (NULL: none, "line N: ..." messages). */
void msd_urdf_set_label(msd_urdf_parser *p, const char *path);
/* Quoting a piece of the input: "'%.*s%s'" with QUOTE(n, s) shows at most SHOWN_MAX bytes of
 * it (cut at a UTF-8 character boundary) and "..." when it is longer. */
int msd_urdf_shown(const char *s, size_t n);
const char *msd_urdf_cut_mark(size_t n);
#define QUOTE(n, s) msd_urdf_shown((s), (n)), (s), msd_urdf_cut_mark(n)

/* ---- number.c ---- */

/* The decimal point of the current locale ("." in C), as printf writes it. */
void msd_urdf_decimal_point(char dp[8]);
/* One decimal number s[0..n) into *out (NUM_OK), read with dp (msd_urdf_decimal_point) as
 * the locale's decimal point; otherwise the NUM_* reason and *out untouched. */
int msd_urdf_parse_number(const char *dp, const char *s, size_t n, double *out);

/* ---- xml.c ---- */

/* Before the first token: skip a UTF-8 byte-order mark. */
void msd_urdf_xml_start(msd_urdf_parser *p);
/* The next opening or closing tag into p->tag_* and p->attr (comments, processing
 * instructions, CDATA and text are skipped and checked), or TOKEN_END. */
msd_status msd_urdf_next_token(msd_urdf_parser *p, int *token);
/* The current tag's name is name. */
int msd_urdf_tag_is(const msd_urdf_parser *p, const char *name);
/* Index of the current tag's attribute name, -1 if absent. */
int msd_urdf_find_attr(const msd_urdf_parser *p, const char *name);
/* The value of attribute i, references decoded and white space normalised, into out (cap
 * bytes with the NUL); 0 if it does not fit. */
int msd_urdf_decode_attr(const msd_urdf_parser *p, int i, char *out, size_t cap);
/* The line of byte `at` of attribute i's decoded value (a value may span lines). */
int msd_urdf_value_line(const msd_urdf_parser *p, int i, size_t at);

/* ---- attribute.c (errors name p->context, the element being read) ---- */

/* Attribute key as a name into out. Absent: MSD_ERR_MISSING when required (and then empty is
 * missing too); longer than MSD_NAME_MAX - 1 bytes: MSD_ERR_CAPACITY. *found may be NULL. */
msd_status msd_urdf_read_name(msd_urdf_parser *p, const char *key, int required,
                              char out[MSD_NAME_MAX], int *found);
/* Exactly count (<= 4) numbers from attribute key; absent: out untouched and *found = 0
 * (found may be NULL). A bad number is reported at its own line. */
msd_status msd_urdf_read_numbers(msd_urdf_parser *p, const char *key, int count, double *out,
                                 int *found);
/* A required single number. */
msd_status msd_urdf_read_required(msd_urdf_parser *p, const char *key, double *out);
/* The line of attribute key of the current tag (the tag's line if it is absent). */
int msd_urdf_attr_line(const msd_urdf_parser *p, const char *key);
/* An element that may appear once: *seen is 0 or the line of its first occurrence. */
msd_status msd_urdf_once(msd_urdf_parser *p, int *seen);

/* ---- rpy.c ---- */

/* URDF rpy (fixed-axis roll, pitch, yaw): R = Rz(yaw) Ry(pitch) Rx(roll), q = qz qy qx. */
void msd_urdf_quat_from_rpy(const double rpy[3], double q[4]);
/* rpy of a unit quaternion, reproducing R to rounding even at pitch = +-90 deg. */
void msd_urdf_rpy_from_quat(const double q[4], double rpy[3]);
/* out = R I R^T, exactly symmetric */
void msd_urdf_rotate_inertia(const msd_mat3 *R, const double I[3][3], double out[3][3]);

/* ---- reader.c ---- */

/* The whole document p->src[0..p->len) into p->link and p->joint records. */
msd_status msd_urdf_parse_document(msd_urdf_parser *p);

/* ---- merge.c ---- */

/* For every link: its head (the first link of its rigid body) and its pose in the head's
 * frame (p->head, p->pose_pos, p->pose_quat); needs p->order. */
void msd_urdf_place_links(msd_urdf_parser *p);
/* The rigid body of head h and every link fixed to it, in h's frame, checked as merged; a
 * massless one is a zero body (mass and inertia 0), for chain.c to accept or refuse. */
msd_status msd_urdf_group_body(msd_urdf_parser *p, int h, msd_body *out);
/* The first link of head h's body (in p->order) with an <inertial>, -1 if none. */
int msd_urdf_first_inertial(const msd_urdf_parser *p, int h);

/* ---- chain.c ---- */

/* Records -> base, links and their parents -> msd_model_build_tree into *model (untouched on
 * failure); warnings for <mimic> on moving joints. */
msd_status msd_urdf_build_model(msd_urdf_parser *p, msd_model *model);

#endif /* MSD_URDF_INTERNAL_H */
