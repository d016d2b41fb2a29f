/* gen_robotics_seeds.c - writes the seed corpora of the targets of fuzz_robotics.c:
 *     gen_robotics_seeds <dir>            fuzz_robotics's (tests/fuzz/corpus_robotics/)
 *     gen_robotics_seeds <dir> <target>   a fast target's (tests/fuzz/corpus_<target>/, the
 *                                         target without its fuzz_ prefix)
 * fuzz_robotics reads a header of four bytes, then data through selector bytes (fuzz_common.h):
 *   model path  (byte 0 & 3 != 3): n, wheels (+ 0x80: friction), flags (bit 0 ORBIT form,
 *               bits 1-2 rates method, bits 3-4 state kind: rest, spin, near steady, moving;
 *               bit 5 loads, bit 6 msd_linearize, bit 7 the second-order form);
 *   matrix path (byte 0 & 3 == 3, target (byte 0 >> 2) % 3: eigenvalues, singular values, the
 *               second-order eigenvalues): n or rows, ld or cols, structure mode.
 * The fast targets read the same header: the model-path ones (byte 0 unused, flag bits 6, 7
 * too) get every state kind and flag at n 0..4 and one at n = 16; fuzz_matrix gets the matrix
 * path's seeds at sizes up to 8 and one at the largest size of each function.
 * The data are deterministic pseudo-random streams: bytes in [0, 175] (physical values), in
 * [0, 89] (coordinate axes, 90-degree rotations) or any (raw doubles, NaN, Inf):
 *   rest_n<N>, spin_n<N>_orbit_w2, near_n<N>, moving_n<N>_loads, friction_n<N>, all_n16,
 *   aligned_n<N>, wild_n<N>   the model path;
 *   eig_m<M>_n<N>, svd_m<M>_<R>x<C>, soeig_m<M>_f<F>, eig_wild_n<N>   the matrix path;
 *   empty                     no bytes (the model path with every choice at its default);
 *   tree_<kind>_n<N>          the model path followed by a topology tail (fuzz_common.h:
 *                             fz_topo_split): trees of each shape, revolute, prismatic and
 *                             mixed joints, zero-mass gimbal frames, bad parents and types.
 * Test code only. */
#include <stdint.h>
#include <stdio.h>
#include <string.h>

static uint64_t next(uint64_t *s)
{
    uint64_t z = (*s += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

/* A topology tail (fuzz_common.h): L pairs of link bytes, the mode byte, L and 0xEB. */
typedef struct tail {
    int mode, pairs;
    int fix, p, f; /* link fix (1-based; 0: none) gets the bytes p, f */
} tail;

static int write_seed_tail(const char *dir, const char *name, const unsigned char hdr[4],
                           unsigned top, size_t len, uint64_t seed, const tail *t);

static int write_seed(const char *dir, const char *name, const unsigned char hdr[4], unsigned top,
                      size_t len, uint64_t seed)
{
    return write_seed_tail(dir, name, hdr, top, len, seed, NULL);
}

static int write_seed_tail(const char *dir, const char *name, const unsigned char hdr[4],
                           unsigned top, size_t len, uint64_t seed, const tail *t)
{
    char path[512];
    snprintf(path, sizeof(path), "%s/%s", dir, name);
    FILE *f = fopen(path, "wb");
    if (f == NULL) {
        perror(path);
        return 1;
    }
    unsigned char buf[4096 + 64];
    if (len > 4096) {
        len = 4096;
    }
    for (size_t i = 0; i < len; ++i) {
        buf[i] = (unsigned char)(next(&seed) % top);
    }
    if (len >= 4) {
        memcpy(buf, hdr, 4);
    }
    if (t != NULL) { /* p_1 f_1 .. p_L f_L, mode, L, 0xEB */
        for (int k = 0; k < 2 * t->pairs; ++k) {
            buf[len++] = (unsigned char)(next(&seed) % 256);
        }
        if (t->fix > 0) {
            buf[len - 2 * (size_t)t->pairs + 2 * (size_t)(t->fix - 1)] = (unsigned char)t->p;
            buf[len - 2 * (size_t)t->pairs + 2 * (size_t)(t->fix - 1) + 1] = (unsigned char)t->f;
        }
        buf[len++] = (unsigned char)t->mode;
        buf[len++] = (unsigned char)t->pairs;
        buf[len++] = 0xEB;
    }
    const int bad = fwrite(buf, 1, len, f) != len;
    return fclose(f) != 0 || bad;
}

enum { REST = 0 << 3, SPIN = 1 << 3, NEAR = 2 << 3, MOVING = 3 << 3 };
enum { ORBIT = 1, ARTICULATED = 1 << 1, AUTO = 2 << 1, LOADS = 0x20, LIN = 0x40, SO = 0x80 };
enum { MSD_EIG_LARGEST = 38 }; /* MSD_EIG_MAX at MSD_MAX_LINKS = 16 */

/* the tree seeds of the model path: a kind per shape of fz_topo (mode bits: parents 0-2,
 * types 3-4, gimbal frames 5-6, bad types 7), n for fuzz_robotics and for the fast targets */
static const struct {
    const char *kind;
    int mode;
    unsigned char n, n_fast, wheels, flags;
    int fix, p, f;
} TREES[] = {
    {"tree_star_prismatic", 1 | 1 << 3, 5, 3, 0, MOVING | LOADS | SO, 0, 0, 0},
    {"tree_random_mixed", 2 | 2 << 3, 7, 4, 1, MOVING | LOADS | LIN, 0, 0, 0},
    {"tree_binary_gimbal", 3 | 2 << 3 | 1 << 5, 6, 4, 0, SPIN | SO, 0, 0, 0},
    {"tree_branches_alternate", 4 | 3 << 3, 9, 4, 2, MOVING | ORBIT | AUTO | LIN, 0, 0, 0},
    {"tree_chain_branches_inner_massless", 5 | 2 << 3 | 2 << 5, 6, 3, 0, MOVING | ARTICULATED, 0,
     0, 0},
    {"tree_chain_array_prismatic", 0 | 1 << 3, 3, 2, 1, NEAR | LOADS | SO, 0, 0, 0},
    {"tree_chain_null", 6 | 2 << 3, 4, 3, 0, REST | LIN | SO, 0, 0, 0},
    {"tree_bad", 7 | 2 << 3 | 3 << 5 | 0x80, 6, 4, 0, MOVING, 0, 0, 0},
    {"tree_bad_parent", 7 | 2 << 3, 4, 3, 0, MOVING, 2, 0xf1, 0}, /* link 2's parent: itself */
    {"tree_bad_type", 2 | 0x80, 3, 2, 0, MOVING, 1, 0, 0xf2},     /* joint 1's type is 3 */
};

static int tree_seeds(const char *dir, uint64_t *seed, int fast)
{
    char name[96];
    int bad = 0;
    for (size_t i = 0; i < sizeof(TREES) / sizeof(TREES[0]); ++i) {
        const unsigned char n = fast ? TREES[i].n_fast : TREES[i].n;
        const unsigned char h[4] = {0, n, TREES[i].wheels, TREES[i].flags};
        const tail t = {TREES[i].mode, 16, TREES[i].fix, TREES[i].p, TREES[i].f};
        snprintf(name, sizeof(name), "%s_n%02d", TREES[i].kind, n);
        bad |= write_seed_tail(dir, name, h, 176, n > 4 ? 2048 : 1024, (*seed)++, &t);
    }
    return bad;
}

/* The matrix path's seeds: msd_eigenvalues in each structure mode (of size eig_n[mode]),
 * msd_singular_values (mode, rows, cols), msd_second_order_eigenvalues (mode, f), and dense
 * eigenvalue problems from any bytes (size wild[i]); each small_len bytes long up to size 8,
 * 2048 beyond. A size is written as the byte size - 1, or (largest != 0: fuzz_matrix, whose
 * sizes beyond 8 are the largest, 3/4, 1/2 or 1/3 of it) beyond 8 as the byte 246 (the
 * largest). */
typedef struct matrix_set {
    int eig_n[10];
    int svd[5][3];
    int so[3][2];
    int wild[2];
    size_t small_len;
    int largest;
} matrix_set;

static unsigned char size_byte(const matrix_set *ms, int size)
{
    return (unsigned char)(ms->largest && size > 8 ? 246 : size - 1);
}

static int matrix_seeds(const char *dir, uint64_t *seed, const matrix_set *ms)
{
    char name[64];
    int bad = 0;
    for (int mode = 0; mode < 10; ++mode) {
        const int n = ms->eig_n[mode];
        const unsigned char h[4] = {3, size_byte(ms, n), (unsigned char)(mode % 4),
                                    (unsigned char)mode};
        snprintf(name, sizeof(name), "eig_m%d_n%02d", mode, n);
        bad |= write_seed(dir, name, h, 176, n > 8 ? 2048 : ms->small_len, (*seed)++);
    }
    for (int i = 0; i < 5; ++i) {
        const int *v = ms->svd[i];
        const unsigned char h[4] = {3 | 4, size_byte(ms, v[1]), size_byte(ms, v[2]),
                                    (unsigned char)v[0]};
        snprintf(name, sizeof(name), "svd_m%d_%dx%d", v[0], v[1], v[2]);
        bad |= write_seed(dir, name, h, 176, v[1] > 8 || v[2] > 8 ? 2048 : ms->small_len,
                          (*seed)++);
    }
    for (int i = 0; i < 3; ++i) {
        const int *v = ms->so[i];
        const unsigned char h[4] = {3 | 8, size_byte(ms, v[1]), 0, (unsigned char)v[0]};
        snprintf(name, sizeof(name), "soeig_m%d_f%02d", v[0], v[1]);
        bad |= write_seed(dir, name, h, 176, v[1] > 8 ? 2048 : ms->small_len, (*seed)++);
    }
    for (int i = 0; i < 2; ++i) {
        const unsigned char h[4] = {3, size_byte(ms, ms->wild[i]), 1, 0};
        snprintf(name, sizeof(name), "eig_wild_n%02d", ms->wild[i]);
        bad |= write_seed(dir, name, h, 256, ms->wild[i] > 8 ? 2048 : ms->small_len, (*seed)++);
    }
    return bad;
}

/* fuzz_robotics's seeds */
static int robotics_seeds(const char *dir)
{
    char name[64];
    uint64_t seed = 5000;
    const unsigned char none[4] = {0, 0, 0, 0};
    int bad = write_seed(dir, "empty", none, 1, 0, 0);

    static const int REST_N[] = {0, 1, 3, 6};
    for (size_t i = 0; i < sizeof(REST_N) / sizeof(REST_N[0]); ++i) {
        const unsigned char h[4] = {0, (unsigned char)REST_N[i], 0, REST | LIN | SO};
        snprintf(name, sizeof(name), "rest_n%02d", REST_N[i]);
        bad |= write_seed(dir, name, h, 176, 1536, seed++);
    }
    static const int SPIN_N[] = {0, 2, 4, 7};
    for (size_t i = 0; i < sizeof(SPIN_N) / sizeof(SPIN_N[0]); ++i) {
        const unsigned char h[4] = {1, (unsigned char)SPIN_N[i], 2, SPIN | ORBIT | SO};
        snprintf(name, sizeof(name), "spin_n%02d_orbit_w2", SPIN_N[i]);
        bad |= write_seed(dir, name, h, 176, 1536, seed++);
    }
    static const int NEAR_N[] = {1, 5};
    for (size_t i = 0; i < sizeof(NEAR_N) / sizeof(NEAR_N[0]); ++i) {
        const unsigned char h[4] = {2, (unsigned char)NEAR_N[i], 1, NEAR | SO | LOADS};
        snprintf(name, sizeof(name), "near_n%02d", NEAR_N[i]);
        bad |= write_seed(dir, name, h, 176, 1536, seed++);
    }
    static const int MOVING_N[] = {1, 2, 3, 6, 11};
    for (size_t i = 0; i < sizeof(MOVING_N) / sizeof(MOVING_N[0]); ++i) {
        const int fl = MOVING | LOADS | LIN | (i & 1 ? ARTICULATED : 0);
        const unsigned char h[4] = {0, (unsigned char)MOVING_N[i], (unsigned char)(i % 3),
                                    (unsigned char)fl};
        snprintf(name, sizeof(name), "moving_n%02d_loads", MOVING_N[i]);
        bad |= write_seed(dir, name, h, 176, 1536, seed++);
    }
    {
        const unsigned char h[4] = {0, 4, 0x80 | 3, SPIN | SO | LIN};
        bad |= write_seed(dir, "friction_n04", h, 176, 1536, seed++);
        const unsigned char h16[4] = {0, 16, 4, MOVING | AUTO | LOADS | LIN | SO | ORBIT};
        bad |= write_seed(dir, "all_n16", h16, 176, 3072, seed++);
        const unsigned char hs[4] = {0, 16, 0, SPIN | SO};
        bad |= write_seed(dir, "spin_n16", hs, 176, 3072, seed++);
    }
    static const int ALIGNED_N[] = {3, 5, 9};
    for (size_t i = 0; i < sizeof(ALIGNED_N) / sizeof(ALIGNED_N[0]); ++i) {
        const unsigned char h[4] = {0, (unsigned char)ALIGNED_N[i], 1, SPIN | SO | LIN};
        snprintf(name, sizeof(name), "aligned_n%02d", ALIGNED_N[i]);
        bad |= write_seed(dir, name, h, 90, 1536, seed++);
    }
    static const int WILD_N[] = {2, 8};
    for (size_t i = 0; i < sizeof(WILD_N) / sizeof(WILD_N[0]); ++i) {
        const unsigned char h[4] = {0, (unsigned char)WILD_N[i], 3, 0xff};
        snprintf(name, sizeof(name), "wild_n%02d", WILD_N[i]);
        bad |= write_seed(dir, name, h, 256, 1536, seed++);
    }
    /* matrix path: every structure mode for msd_eigenvalues, a few for the others */
    static const matrix_set ALL = {{1, 2, 3, 4, 6, 9, 14, 20, 30, 38},
                                   {{0, 6, 7}, {1, 22, 22}, {4, 5, 12}, {8, 9, 3}, {6, 6, 6}},
                                   {{0, 3}, {2, 7}, {8, 19}},
                                   {5, 17},
                                   2048,
                                   0};
    bad |= matrix_seeds(dir, &seed, &ALL);
    uint64_t tseed = 5900;
    return bad | tree_seeds(dir, &tseed, 0);
}

/* a fast model-path target's seeds (the flags' bits 6, 7 are unused there) */
static int model_seeds(const char *dir, uint64_t seed)
{
    static const struct {
        const char *name;
        unsigned char n, wheels, flags;
        unsigned top;
    } SEEDS[] = {
        {"rest_n00", 0, 0, REST, 176},
        {"rest_n02", 2, 0, REST | LOADS, 176},
        {"spin_n01_orbit_w2", 1, 2, SPIN | ORBIT, 176},
        {"spin_n03", 3, 0, SPIN | ARTICULATED, 176},
        {"near_n02", 2, 1, NEAR | LOADS, 176},
        {"moving_n01_loads", 1, 0, MOVING | LOADS, 176},
        {"moving_n03_loads", 3, 1, MOVING | LOADS | ARTICULATED, 176},
        {"moving_n04_orbit", 4, 0, MOVING | ORBIT | AUTO, 176},
        {"friction_n02", 2, 0x80 | 3, SPIN | LOADS, 176},
        {"aligned_n03", 3, 1, SPIN, 90},
        {"wild_n02", 2, 3, 0xff, 256},
        {"all_n16", 16, 4, MOVING | AUTO | LOADS | ORBIT, 176},
    };
    const unsigned char none[4] = {0, 0, 0, 0};
    int bad = write_seed(dir, "empty", none, 1, 0, 0);
    for (size_t i = 0; i < sizeof(SEEDS) / sizeof(SEEDS[0]); ++i) {
        const unsigned char h[4] = {0, SEEDS[i].n, SEEDS[i].wheels, SEEDS[i].flags};
        bad |= write_seed(dir, SEEDS[i].name, h, SEEDS[i].top, SEEDS[i].n > 4 ? 3072 : 1024,
                          seed++);
    }
    uint64_t tseed = seed + 100;
    return bad | tree_seeds(dir, &tseed, 1);
}

int main(int argc, char **argv)
{
    if (argc != 2 && argc != 3) {
        fprintf(stderr, "usage: %s <dir> [fuzz_<target>]\n", argv[0]);
        return 2;
    }
    if (argc == 2) {
        return robotics_seeds(argv[1]);
    }
    uint64_t seed = 7000; /* the seeds differ by target (its name) */
    for (const char *c = argv[2]; *c != '\0'; ++c) {
        seed = seed * 31 + (unsigned char)*c;
    }
    if (strcmp(argv[2], "fuzz_matrix") != 0) {
        return model_seeds(argv[1], seed);
    }
    /* fuzz_matrix: sizes up to 8, and the largest of each function */
    static const matrix_set FAST = {{1, 2, 3, 4, 5, 6, 7, 8, 8, MSD_EIG_LARGEST},
                                    {{0, 6, 7}, {1, 22, 22}, {4, 5, 8}, {8, 8, 3}, {6, 6, 6}},
                                    {{0, 3}, {2, 5}, {8, 19}},
                                    {3, 7},
                                    512,
                                    1};
    const unsigned char none[4] = {0, 0, 0, 0};
    return write_seed(argv[1], "empty", none, 1, 0, 0) | matrix_seeds(argv[1], &seed, &FAST);
}
