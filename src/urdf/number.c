/* number.c - decimal numbers as URDF files write them, [+-]digits[.digits][e[+-]digits], read
 * in the C locale's syntax whatever the program's locale (msd_urdf.h: inf, nan, hex floats,
 * overflow and underflow to zero refused; subnormals accepted). */
#include "urdf_internal.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The decimal point of the current locale ("." in C), as printf writes it. */
void msd_urdf_decimal_point(char dp[8])
{
    char t[32];
    const int n = snprintf(t, sizeof(t), "%.1f", 0.5);
    size_t k = 0;
    for (size_t i = 1; n > 0 && i < sizeof(t) && t[i] != '\0' && t[i] != '5' && k < 7; ++i) {
        dp[k++] = t[i];
    }
    if (k == 0) {
        dp[k++] = '.';
    }
    dp[k] = '\0';
}

static int is_digit(int c)
{
    return c >= '0' && c <= '9';
}

/* 1 when s[0..n) is [+-]digits[.digits][(e|E)[+-]digits] with a digit on at least one side
 * of the point; *nonzero counts the nonzero digits of the mantissa. */
static int is_decimal(const char *s, size_t n, size_t *nonzero)
{
    size_t i = 0, digits = 0;
    *nonzero = 0;
    if (i < n && (s[i] == '+' || s[i] == '-')) {
        ++i;
    }
    for (; i < n && is_digit((unsigned char)s[i]); ++i) {
        ++digits;
        *nonzero += s[i] != '0';
    }
    if (i < n && s[i] == '.') {
        for (++i; i < n && is_digit((unsigned char)s[i]); ++i) {
            ++digits;
            *nonzero += s[i] != '0';
        }
    }
    if (digits == 0) {
        return 0;
    }
    if (i < n && (s[i] == 'e' || s[i] == 'E')) {
        ++i;
        if (i < n && (s[i] == '+' || s[i] == '-')) {
            ++i;
        }
        size_t exp_digits = 0;
        for (; i < n && is_digit((unsigned char)s[i]); ++i) {
            ++exp_digits;
        }
        if (exp_digits == 0) {
            return 0;
        }
    }
    return i == n;
}

/* A decimal number, converted by strtod with '.' swapped for the locale's decimal point dp.
 * Hex floats, inf and nan are not of this form (NUM_MALFORMED). A value beyond the doubles is
 * NUM_OVERFLOW; nonzero digits that round to zero are NUM_UNDERFLOW (a subnormal result is a
 * double like any other, and the writer may need it to write a model exactly). */
int msd_urdf_parse_number(const char *dp, const char *s, size_t n, double *out)
{
    size_t nonzero = 0;
    if (!is_decimal(s, n, &nonzero)) {
        return NUM_MALFORMED;
    }
    const size_t dl = strlen(dp);
    if (n + dl > NUMBER_MAX) {
        return NUM_LONG;
    }
    char buf[NUMBER_MAX + 8];
    size_t k = 0;
    for (size_t j = 0; j < n; ++j) {
        if (s[j] == '.') {
            memcpy(buf + k, dp, dl);
            k += dl;
        } else {
            buf[k++] = s[j];
        }
    }
    buf[k] = '\0';
    char *end = NULL;
    const double v = strtod(buf, &end);
    if (end != buf + k) {
        return NUM_MALFORMED; /* a locale whose strtod reads less than the C syntax */
    }
    if (!isfinite(v)) {
        return NUM_OVERFLOW;
    }
    if (v == 0.0 && nonzero > 0) {
        return NUM_UNDERFLOW;
    }
    *out = v;
    return NUM_OK;
}
