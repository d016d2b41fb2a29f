/* An installed-library user of URDF import and export (msd::urdf, msd-urdf.pc): a base and one
 * revolute link loaded from text, written back, loaded again and written again. Exits 0 when
 * both loads give one link and both writes the same text. */
#include <msd.h>
#include <msd_urdf.h>
#include <stdio.h>
#include <string.h>

static const char xml[] =
    "<robot name=\"r\">\n"
    "  <link name=\"base\"><inertial><mass value=\"100\"/>"
    "<inertia ixx=\"10\" iyy=\"12\" izz=\"14\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>\n"
    "  <link name=\"arm\"><inertial><origin xyz=\"0.5 0 0\"/><mass value=\"5\"/>"
    "<inertia ixx=\"0.1\" iyy=\"0.4\" izz=\"0.4\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>\n"
    "  <joint name=\"shoulder\" type=\"revolute\"><parent link=\"base\"/><child link=\"arm\"/>"
    "<origin xyz=\"1 0 0\"/><axis xyz=\"0 0 1\"/></joint>\n"
    "</robot>\n";

int main(void)
{
    static msd_urdf_parser parser; /* large: static storage */
    static msd_model m1, m2;
    static char text[MSD_URDF_MAX_BYTES], again[MSD_URDF_MAX_BYTES];
    msd_urdf_error err = {0};
    size_t len = 0, len_again = 0;
    if (!MSD_URDF_CAPACITY_OK() ||
        msd_urdf_load_string(&parser, xml, strlen(xml), &m1, &err) != MSD_OK ||
        msd_urdf_write_string(&m1, "r", text, sizeof(text), &len) != MSD_OK ||
        msd_urdf_load_string(&parser, text, len, &m2, &err) != MSD_OK ||
        msd_urdf_write_string(&m2, "r", again, sizeof(again), &len_again) != MSD_OK) {
        fprintf(stderr, "urdf consumer: %s\n", err.message);
        return 1;
    }
    if (m1.n != 1 || m2.n != 1 || len_again != len || memcmp(text, again, len) != 0) {
        fprintf(stderr, "urdf consumer: the model did not load back the same (n = %d, %d)\n", m1.n,
                m2.n);
        return 1;
    }
    printf("urdf consumer ok: %d link, %zu bytes of URDF\n", m1.n, len);
    return 0;
}
