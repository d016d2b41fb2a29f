/*
 * msd_urdf_storage.h - STORAGE, NOT API: the layout of msd_urdf_parser, so that it can be
 * allocated statically. Allocate it; read nothing in it (its one field of use, text, is
 * described in msd_urdf.h). Everything here is the URDF loaders' private workspace and may
 * change in any release; include msd_urdf.h, which includes this file.
 */
#ifndef MSD_URDF_STORAGE_H
#define MSD_URDF_STORAGE_H

#ifndef MSD_URDF_H
#error "include msd_urdf.h (msd_urdf_storage.h is its storage part, not a header of its own)"
#endif

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* One <link> as read. */
typedef struct msd_urdf_link_rec {
    char name[MSD_NAME_MAX];      /* URDF name */
    char body_name[MSD_NAME_MAX]; /* name for msd_body.name (msd_name, else name) */
    int line, inertial_line, origin_line, mass_line, inertia_line; /* 0 = element absent */
    double mass;                  /* kg */
    double com[3];                /* inertial origin xyz, link frame, m */
    double rpy[3];                /* inertial origin rpy, rad */
    double inertia[3][3];         /* about the centre of mass, inertial frame, kg m^2 */
} msd_urdf_link_rec;

/* One <joint> as read. */
typedef struct msd_urdf_joint_rec {
    char name[MSD_NAME_MAX];      /* URDF name */
    char joint_name[MSD_NAME_MAX];/* name for msd_link.joint_name (msd_name, else name) */
    char parent[MSD_NAME_MAX], child[MSD_NAME_MAX]; /* link names */
    char mimic[MSD_NAME_MAX];     /* <mimic joint>: the joint it mimics ("" if none) */
    int type;                     /* JOINT_REVOLUTE, JOINT_PRISMATIC or JOINT_FIXED (src/urdf) */
    int line, parent_line, child_line, origin_line, axis_line, dynamics_line, mimic_line;
    int parent_link, child_link;  /* indices into the link records */
    int has_quat;                 /* msd_quat given */
    double xyz[3], rpy[3], quat[4], axis[3];
    double damping, spring_k, spring_theta0;
} msd_urdf_joint_rec;

/* One attribute of the current tag. */
typedef struct msd_urdf_attr_rec {
    size_t name, name_len, value, value_len; /* offsets into the input */
    int line;
} msd_urdf_attr_rec;

/* One element not yet closed. */
typedef struct msd_urdf_open_rec {
    size_t name, name_len;        /* offsets into the input */
    int kind, line;
} msd_urdf_open_rec;

/* The loaders' workspace, grouped by the room of src/urdf/ that writes each part. */
typedef struct msd_urdf_parser {
    char text[MSD_URDF_MAX_BYTES]; /* the file read by msd_urdf_load_file (msd_urdf.h) */
    /* the input and the lexer's place in it (xml.c) */
    const char *src;
    size_t len, pos, doc_start;
    int line;
    /* the current tag and its attributes (xml.c) */
    size_t tag_name, tag_name_len;
    int tag_line, tag_empty, n_attr;
    msd_urdf_attr_rec attr[MSD_URDF_MAX_ATTRS];
    /* the open elements and the records as read (reader.c) */
    int depth, root_done, n_links, n_joints;
    msd_urdf_open_rec open[MSD_URDF_MAX_DEPTH];
    msd_urdf_link_rec link[MSD_URDF_MAX_ELEMENTS];
    msd_urdf_joint_rec joint[MSD_URDF_MAX_ELEMENTS];
    /* the tree, the links' poses in their bodies, the model's parts (chain.c, merge.c) */
    int parent_joint[MSD_URDF_MAX_ELEMENTS], order[MSD_URDF_MAX_ELEMENTS];
    int head[MSD_URDF_MAX_ELEMENTS], body_of[MSD_URDF_MAX_ELEMENTS];
    double pose_pos[MSD_URDF_MAX_ELEMENTS][3], pose_quat[MSD_URDF_MAX_ELEMENTS][4];
    int moving[MSD_MAX_LINKS], parent_body[MSD_MAX_LINKS]; /* joint and parent of link k-1 */
    msd_body base;
    msd_link links[MSD_MAX_LINKS];
    msd_model scratch;
    /* the locale's decimal point (number.c), the element being read (reader.c), the path as
     * messages show it and the first error (message.c) */
    char decimal_point[8], context[64 + 2 * MSD_NAME_MAX], label[72];
    msd_urdf_error err;
    /* the options of the load (load.c) and its warnings (message.c), kept after it */
    msd_urdf_options options;
    int n_warnings;
    char warning[MSD_URDF_MAX_WARNINGS][MSD_URDF_MESSAGE_MAX];
} msd_urdf_parser;

#ifdef __cplusplus
}
#endif
#endif /* MSD_URDF_STORAGE_H */
