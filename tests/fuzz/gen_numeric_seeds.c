/* gen_numeric_seeds.c - writes the seed corpora of the targets of fuzz_numeric.c:
 *     gen_numeric_seeds <dir>            fuzz_numeric's (tests/fuzz/corpus_numeric/)
 *     gen_numeric_seeds <dir> <target>   a fast target's (tests/fuzz/corpus_<target>/, the
 *                                        target without its fuzz_ prefix: fuzz_step -> step)
 * The targets read their input through selector bytes (fuzz_common.h: fz_real and the mode
 * bytes of fz_quat, fz_axis, fz_inertia): bytes below 176 select physical values, bytes below
 * 90 aligned rotations and coordinate axes. The seeds are deterministic pseudo-random streams
 * with the first byte setting n:
 *   phys_n<N>     bytes in [0, 175]: physical models, states and loads, n = N;
 *   aligned_n<N>  bytes in [0, 89]: coordinate axes, 90-degree fixed rotations, n = N;
 *   wild_n<N>     any bytes: raw doubles, NaN, Inf, bad options, n = N;
 *   empty         no bytes at all: every choice takes its default (n = 0);
 *   tree_<kind>_n<N>  a phys stream followed by a topology tail (fuzz_common.h: fz_topo_split;
 *                 link bytes from the same generator): trees of each shape (star, random,
 *                 binary, three branches, chain with branches, the chain as an array and as
 *                 NULL), revolute, prismatic and mixed joints, zero-mass gimbal frames, bad
 *                 parents and joint types.
 * The fast targets (fuzz_model, fuzz_state, fuzz_diagnostics, fuzz_derivatives, fuzz_step) get
 * the same kinds, shorter (they read fewer bytes) and at small n but one, n = 16.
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

/* A topology tail (fuzz_common.h): mode byte, L pairs of link bytes, then L and 0xEB. */
typedef struct tail {
    int mode, pairs;
    int fix, p, f; /* link fix (1-based; 0: none) gets the bytes p, f */
} tail;

static int write_seed_tail(const char *dir, const char *kind, int n, unsigned top, size_t len,
                           uint64_t seed, const tail *t);

static int write_seed(const char *dir, const char *kind, int n, unsigned top, size_t len,
                      uint64_t seed)
{
    return write_seed_tail(dir, kind, n, top, len, seed, NULL);
}

/* the tree seeds: a kind per shape of fz_topo (mode bits: parents 0-2, types 3-4, gimbal
 * frames 5-6, bad types 7) */
static const struct {
    const char *kind;
    int mode, fix, p, f;
} TREES[] = {
    {"tree_star_prismatic", 1 | 1 << 3, 0, 0, 0},
    {"tree_random_mixed", 2 | 2 << 3, 0, 0, 0},
    {"tree_binary_gimbal", 3 | 2 << 3 | 1 << 5, 0, 0, 0},
    {"tree_branches_alternate", 4 | 3 << 3, 0, 0, 0},
    {"tree_chain_branches_inner_massless", 5 | 2 << 3 | 2 << 5, 0, 0, 0},
    {"tree_chain_array_prismatic", 0 | 1 << 3, 0, 0, 0},
    {"tree_chain_null", 6 | 2 << 3, 0, 0, 0},
    {"tree_bad", 7 | 2 << 3 | 3 << 5 | 0x80, 0, 0, 0},
    {"tree_bad_parent", 7 | 2 << 3, 2, 0xf1, 0},  /* link 2's parent is 2: itself */
    {"tree_bad_type", 2 | 0x80, 1, 0, 0xf2},      /* joint 1's type is 3 */
};

static int tree_seeds(const char *dir, const int *ns, uint64_t *seed, size_t len)
{
    int bad = 0;
    for (size_t i = 0; i < sizeof(TREES) / sizeof(TREES[0]); ++i) {
        const tail t = {TREES[i].mode, 16, TREES[i].fix, TREES[i].p, TREES[i].f};
        bad |= write_seed_tail(dir, TREES[i].kind, ns[i], 176, len, (*seed)++, &t);
    }
    return bad;
}

static int write_seed_tail(const char *dir, const char *kind, int n, unsigned top, size_t len,
                           uint64_t seed, const tail *t)
{
    char path[512];
    if (n >= 0) {
        snprintf(path, sizeof(path), "%s/%s_n%02d", dir, kind, n);
    } else {
        snprintf(path, sizeof(path), "%s/%s", dir, kind);
    }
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
    if (len > 0) {
        buf[0] = (unsigned char)n; /* fz_n and fz_n_small: n = byte for 0..16 */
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

int main(int argc, char **argv)
{
    if (argc != 2 && argc != 3) {
        fprintf(stderr, "usage: %s <dir> [fuzz_model|fuzz_state|fuzz_diagnostics|"
                        "fuzz_derivatives|fuzz_step]\n", argv[0]);
        return 2;
    }
    const char *dir = argv[1];
    int bad = write_seed(dir, "empty", -1, 1, 0, 0);
    if (argc == 3) { /* a fast target: the seeds differ by target (its name), n mostly small */
        uint64_t seed = 4000;
        for (const char *c = argv[2]; *c != '\0'; ++c) {
            seed = seed * 31 + (unsigned char)*c;
        }
        static const int FAST_PHYS[] = {0, 1, 2, 3, 4, 7, 16};
        for (size_t i = 0; i < sizeof(FAST_PHYS) / sizeof(FAST_PHYS[0]); ++i) {
            bad |= write_seed(dir, "phys", FAST_PHYS[i], 176, 1024, seed++);
        }
        bad |= write_seed(dir, "aligned", 2, 90, 1024, seed++);
        bad |= write_seed(dir, "aligned", 4, 90, 1024, seed++);
        bad |= write_seed(dir, "wild", 1, 256, 1024, seed++);
        bad |= write_seed(dir, "wild", 3, 256, 1024, seed++);
        static const int FAST_TREE_N[] = {4, 3, 4, 4, 3, 2, 3, 4, 3, 2};
        uint64_t tseed = seed + 100;
        return bad | tree_seeds(dir, FAST_TREE_N, &tseed, 1024);
    }
    static const int PHYS[] = {0, 1, 2, 3, 6, 7, 11, 13, 16};
    for (size_t i = 0; i < sizeof(PHYS) / sizeof(PHYS[0]); ++i) {
        bad |= write_seed(dir, "phys", PHYS[i], 176, 2048, 1000 + (uint64_t)i);
    }
    static const int ALIGNED[] = {4, 6, 12};
    for (size_t i = 0; i < sizeof(ALIGNED) / sizeof(ALIGNED[0]); ++i) {
        bad |= write_seed(dir, "aligned", ALIGNED[i], 90, 2048, 2000 + (uint64_t)i);
    }
    static const int WILD[] = {2, 5};
    for (size_t i = 0; i < sizeof(WILD) / sizeof(WILD[0]); ++i) {
        bad |= write_seed(dir, "wild", WILD[i], 256, 2048, 3000 + (uint64_t)i);
    }
    static const int TREE_N[] = {5, 7, 6, 16, 9, 3, 4, 6, 4, 3};
    uint64_t tseed = 3100;
    return bad | tree_seeds(dir, TREE_N, &tseed, 2048);
}
