/* gen_robotics_seeds.c - writes the seed corpus of fuzz_robotics (tests/fuzz/corpus_robotics/):
 *     gen_robotics_seeds <dir>
 * fuzz_robotics reads a header of four bytes, then data through selector bytes (fuzz_common.h):
 *   model path  (byte 0 & 3 != 3): n, wheels (+ 0x80: friction), flags (bit 0 ORBIT form,
 *               bits 1-2 rates method, bits 3-4 state kind: rest, spin, near steady, moving;
 *               bit 5 loads, bit 6 msd_linearize, bit 7 the second-order form);
 *   matrix path (byte 0 & 3 == 3, target (byte 0 >> 2) % 3: eigenvalues, singular values, the
 *               second-order eigenvalues): n or rows, ld or cols, structure mode.
 * The data are deterministic pseudo-random streams: bytes in [0, 175] (physical values), in
 * [0, 89] (coordinate axes, 90-degree rotations) or any (raw doubles, NaN, Inf):
 *   rest_n<N>, spin_n<N>_orbit_w2, near_n<N>, moving_n<N>_loads, friction_n<N>, all_n16,
 *   aligned_n<N>, wild_n<N>   the model path;
 *   eig_m<M>_n<N>, svd_m<M>_<R>x<C>, soeig_m<M>_f<F>, eig_wild_n<N>   the matrix path;
 *   empty                     no bytes (the model path with every choice at its default).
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

static int write_seed(const char *dir, const char *name, const unsigned char hdr[4], unsigned top,
                      size_t len, uint64_t seed)
{
    char path[512];
    snprintf(path, sizeof(path), "%s/%s", dir, name);
    FILE *f = fopen(path, "wb");
    if (f == NULL) {
        perror(path);
        return 1;
    }
    unsigned char buf[4096];
    if (len > sizeof(buf)) {
        len = sizeof(buf);
    }
    for (size_t i = 0; i < len; ++i) {
        buf[i] = (unsigned char)(next(&seed) % top);
    }
    if (len >= 4) {
        memcpy(buf, hdr, 4);
    }
    const int bad = fwrite(buf, 1, len, f) != len;
    return fclose(f) != 0 || bad;
}

enum { REST = 0 << 3, SPIN = 1 << 3, NEAR = 2 << 3, MOVING = 3 << 3 };
enum { ORBIT = 1, ARTICULATED = 1 << 1, AUTO = 2 << 1, LOADS = 0x20, LIN = 0x40, SO = 0x80 };

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: %s <dir>\n", argv[0]);
        return 2;
    }
    const char *dir = argv[1];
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
    static const int EIG_N[] = {1, 2, 3, 4, 6, 9, 14, 20, 30, 38};
    for (int mode = 0; mode < 10; ++mode) {
        const int n = EIG_N[mode];
        const unsigned char h[4] = {3, (unsigned char)(n - 1), (unsigned char)(mode % 4),
                                    (unsigned char)mode};
        snprintf(name, sizeof(name), "eig_m%d_n%02d", mode, n);
        bad |= write_seed(dir, name, h, 176, 2048, seed++);
    }
    static const int SVD[][3] = {{0, 6, 7}, {1, 22, 22}, {4, 5, 12}, {8, 9, 3}, {6, 6, 6}};
    for (size_t i = 0; i < sizeof(SVD) / sizeof(SVD[0]); ++i) {
        const unsigned char h[4] = {3 | 4, (unsigned char)(SVD[i][1] - 1),
                                    (unsigned char)(SVD[i][2] - 1), (unsigned char)SVD[i][0]};
        snprintf(name, sizeof(name), "svd_m%d_%dx%d", SVD[i][0], SVD[i][1], SVD[i][2]);
        bad |= write_seed(dir, name, h, 176, 2048, seed++);
    }
    static const int SO_F[][2] = {{0, 3}, {2, 7}, {8, 19}};
    for (size_t i = 0; i < sizeof(SO_F) / sizeof(SO_F[0]); ++i) {
        const unsigned char h[4] = {3 | 8, (unsigned char)(SO_F[i][1] - 1), 0,
                                    (unsigned char)SO_F[i][0]};
        snprintf(name, sizeof(name), "soeig_m%d_f%02d", SO_F[i][0], SO_F[i][1]);
        bad |= write_seed(dir, name, h, 176, 2048, seed++);
    }
    static const int WILD_EIG[] = {5, 17};
    for (size_t i = 0; i < sizeof(WILD_EIG) / sizeof(WILD_EIG[0]); ++i) {
        const unsigned char h[4] = {3, (unsigned char)(WILD_EIG[i] - 1), 1, 0};
        snprintf(name, sizeof(name), "eig_wild_n%02d", WILD_EIG[i]);
        bad |= write_seed(dir, name, h, 256, 2048, seed++);
    }
    return bad;
}
